#include "ctp/leftturn/model.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>

#include "ctp/common/error.h"
#include "ctp/leftturn/policies.h"
#include "ctp/scene/kinematics.h"

namespace ctp::leftturn {

using scene::speed_after;
using scene::travel;

namespace {

std::uint64_t mix(std::uint64_t h, std::uint64_t v) {
  h ^= v + 0x9e3779b97f4a7c15ULL + (h << 6U) + (h >> 2U);
  h *= 0xff51afd7ed558ccdULL;
  return h ^ (h >> 33U);
}

std::uint64_t cell(double v, double size) { return static_cast<std::uint64_t>(static_cast<std::int64_t>(std::floor(v / size))); }

int sample_index(const std::array<double, scene::kNumIntentions>& p, pomdp::Rng& rng) {
  const double u = rng.uniform() * (p[0] + p[1] + p[2]);
  if (u < p[0]) return 0;
  if (u < p[0] + p[1]) return 1;
  return 2;
}

}  // namespace

void ModelParams::check_relations(const std::string& where) const {
  for (std::size_t i = 1; i < accelerations_mps2.size(); ++i) {
    if (!(accelerations_mps2[i] > accelerations_mps2[i - 1])) {
      throw FieldError(where + ".accelerations_mps2[" + std::to_string(i) + "]", params::format_number(accelerations_mps2[i]),
                       "expected increasing values");
    }
  }
  if (accelerations_mps2.front() >= 0.0) {
    throw FieldError(where + ".accelerations_mps2[0]", params::format_number(accelerations_mps2.front()), "expected a braking (negative) value");
  }
}

Model::Model(const scene::Scene& scene, ModelParams params, const RootBelief* belief)
    : scene_(&scene), params_(std::move(params)), belief_(belief) {
  params_.validate();
}

ActionParts Model::decode(pomdp::Action a) const {
  const auto na = static_cast<pomdp::Action>(params_.num_accels());
  if (a == 2 * na) return {-params_.emergency_brake_mps2, false, true};
  return {params_.accelerations_mps2[a % na], a >= na, false};
}

pomdp::Action Model::emergency_action() const {
  return params_.emergency_brake_mps2 > 0.0 ? static_cast<pomdp::Action>(2 * params_.num_accels()) : pomdp::kNoAction;
}

pomdp::Action Model::encode(int accel_index, bool turn) const {
  return static_cast<pomdp::Action>(accel_index + (turn ? params_.num_accels() : 0));
}

int Model::accel_index(double accel_mps2) const {
  int best = 0;
  for (int i = 1; i < params_.num_accels(); ++i) {
    if (std::abs(params_.accelerations_mps2[static_cast<std::size_t>(i)] - accel_mps2) <
        std::abs(params_.accelerations_mps2[static_cast<std::size_t>(best)] - accel_mps2)) {
      best = i;
    }
  }
  return best;
}

int Model::commit_path(double s_m) const {
  const auto& paths = scene_->ego_paths();
  for (std::size_t i = 0; i < paths.size(); ++i) {
    if (paths[i].turn_s_m >= s_m - 1e-9) return static_cast<int>(i);
  }
  return scene_->num_paths() - 1;
}

OtherState Model::vehicle_at(const State& s, int i, double t_steps) const {
  if (i < s.n_others) return s.others[static_cast<std::size_t>(i)];
  const scene::OtherVehicle& v = scene_->other(i);
  // The intention of an implicit vehicle: a fixed function of the particle id and the vehicle.
  std::uint64_t h = mix(mix(0x9e3779b97f4a7c15ULL, s.id), static_cast<std::uint64_t>(i));
  const double u = static_cast<double>(h >> 11U) * 0x1.0p-53 * (v.prior[0] + v.prior[1] + v.prior[2]);
  const std::uint8_t k = u < v.prior[0] ? 0 : (u < v.prior[0] + v.prior[1] ? 1 : 2);
  return {static_cast<float>(v.appear_s_m + v.appear_v_mps * params_.step_s * (t_steps - v.appear_step)),
          static_cast<float>(v.appear_v_mps), k};
}

OtherState Model::vehicle(const State& s, int i) const { return vehicle_at(s, i, s.step); }

pomdp::ChangeMask Model::change_for_new_vehicle(const State& s, int i) const {
  if (i < s.n_others) return pomdp::kChangeNone;
  const scene::OtherVehicle& v = scene_->other(i);
  const OtherState o = vehicle(s, i);
  // Nearest approach of any of its routes to any ego path, in its own s.
  double first_conflict = std::numeric_limits<double>::infinity();
  for (const auto& per_path : v.conflicts) {
    for (const auto& regions : per_path) {
      for (const auto& c : regions) first_conflict = std::min(first_conflict, c.other_s.begin_m);
    }
  }
  pomdp::ChangeMask m = pomdp::kChangeNone;
  const double reach_step = o.s_m + o.v_mps * params_.step_s;  // where it is at the end of the next step
  if (reach_step >= -1.0 || reach_step >= first_conflict - 10.0) m |= pomdp::kChangeReward | pomdp::kChangeObservation;
  const double reach_leaf = o.s_m + o.v_mps * params_.step_s * params_.heuristic_steps;
  if (reach_leaf >= first_conflict - 10.0) m |= pomdp::kChangeHeuristic;
  return m;
}

State Model::sample_initial(pomdp::Rng& rng) const {
  State s;
  const RootBelief& b = *belief_;
  s.ego_s_m = b.ego_s_m;
  s.ego_v_mps = b.ego_v_mps;
  s.path = scene_->num_paths() == 1 ? std::int8_t{0} : b.path;
  s.n_others = b.n_others;
  s.step = static_cast<std::uint16_t>(b.step);
  s.ego_a_mps2 = static_cast<float>(b.ego_a_mps2);
  s.id = static_cast<std::uint32_t>(rng() >> 32U);
  for (int i = 0; i < b.n_others; ++i) {
    const auto& v = b.others[static_cast<std::size_t>(i)];
    const int k = sample_index(v.p, rng);
    s.others[static_cast<std::size_t>(i)] = {static_cast<float>(v.s_m[static_cast<std::size_t>(k)]), static_cast<float>(v.v_mps),
                                             static_cast<std::uint8_t>(k)};
  }
  return s;
}

void Model::generate_particles(std::span<const State> /*parent*/, pomdp::Action /*a*/, const Observation& /*o*/,
                               std::size_t count, pomdp::Rng& rng, std::vector<State>& out) const {
  // The planner's intention filter has already folded the real observation into the root belief.
  for (std::size_t i = 0; i < count; ++i) out.push_back(sample_initial(rng));
}

double Model::ego_command(const State& s, const ActionParts& act, int path) const {
  // The envelope caps a command over the whole step (an emergency stop is not held back by it).
  return act.emergency ? act.accel_mps2
                       : scene_->effective_accel(path, s.ego_s_m, s.ego_v_mps, act.accel_mps2, params_.step_s,
                                                 params_.accelerations_mps2.front(), s.ego_a_mps2);
}

scene::LonMotion Model::ego_ramp_from(const State& s, const ActionParts& act, double command_mps2, double tau_s) const {
  const double jerk = act.emergency ? params_.emergency_jerk_mps3 : params_.jerk_mps3;
  return scene::ramp_motion({s.ego_v_mps, s.ego_a_mps2}, command_mps2, jerk, tau_s, params_.max_speed_mps);
}

scene::LonMotion Model::ego_ramp(const State& s, const ActionParts& act, int path, double tau_s) const {
  return ego_ramp_from(s, act, ego_command(s, act, path), tau_s);
}

Model::EgoMotion Model::ego_motion(const State& s, pomdp::Action a) const {
  const ActionParts act = decode(a);
  const int path = s.path < 0 && act.turn ? commit_path(s.ego_s_m) : s.path;
  const scene::LonMotion m = ego_ramp(s, act, path, params_.step_s);
  return {m.ds_m, m.end.v_mps, m.end.a_mps2};
}

pomdp::Action Model::canonical_action(const State& s, pomdp::Action a) const {
  const int na = params_.num_accels();
  const ActionParts parts = decode(a);
  if (parts.emergency) return a;
  const bool turn = parts.turn && s.path < 0 && scene_->num_paths() > 1;
  const EgoMotion m = ego_motion(s, a);
  const double achieved = (m.v_mps - s.ego_v_mps) / params_.step_s;
  int best = accel_index(parts.accel_mps2);
  double best_gap = std::abs(parts.accel_mps2 - achieved);
  for (int i = 0; i < na; ++i) {
    const pomdp::Action b = encode(i, turn);
    if (ego_motion(s, b) != m) continue;
    const double ai = params_.accelerations_mps2[static_cast<std::size_t>(i)];
    const double gap = std::abs(ai - achieved);
    // Nearest the acceleration achieved; of two as near, the gentler command.
    if (gap < best_gap - 1e-12 || (std::abs(gap - best_gap) <= 1e-12 && std::abs(ai) < std::abs(params_.accelerations_mps2[static_cast<std::size_t>(best)]))) {
      best = i;
      best_gap = gap;
    }
  }
  return encode(best, turn);
}

void Model::legal_actions(const State& s, pomdp::ActionList& out) const {
  // Every command, even those that move the ego alike (canonical_action): with the visit-weighted
  // mean estimator a node's value depends on which actions it mixes, and offering only one of
  // each motion changed where the ego waits (measured: docs/planner.md), so the search keeps them.
  out.clear();
  const int na = params_.num_accels();
  for (int i = 0; i < na; ++i) out.push_back(static_cast<pomdp::Action>(i));
  if (s.path < 0 && scene_->num_paths() > 1) {
    for (int i = 0; i < na; ++i) out.push_back(static_cast<pomdp::Action>(na + i));
  }
}

namespace {

/// A SampledPath's point moves at most as far as its arc length does (its chords are no longer
/// than the arcs, its extensions are unit tangents; a path's joins may add up to a micrometre):
/// a centre distance `d` computed earlier is now at least d - kLipschitz (|ds_ego| + |ds_other|)
/// - kSlack_m. Both are generous, so that a check skipped by this bound is one that computing
/// would also have passed.
constexpr double kLipschitz = 1.001;
constexpr double kSlack_m = 1e-3;

}  // namespace

bool Model::too_close(const State& s, double t_steps, double margin_m, const IntentionMask* mask, Proximity& near) const {
  // The ego's heading only once some vehicle is within the bounding circles (most checks end
  // before: the footprint's tangent was a seventh of a sweep's time). A vehicle that was far in
  // an earlier check of `near` and cannot have come within them since is not looked up at all.
  if (near.ego_path != s.path) near = Proximity{.ego_path = s.path};
  const geometry::Vec2 centre = scene_->ego_point(s.path, s.ego_s_m);
  std::optional<geometry::Footprint> ego;
  const double re = scene_->ego_radius_m();
  for (int i = 0; i < scene_->num_others(); ++i) {
    const OtherState o = vehicle_at(s, i, t_steps);
    const scene::OtherVehicle& ov = scene_->other(i);
    const double ro = ov.radius_m;
    const double reach_m = re + ro + margin_m;
    for (int k = 0; k < scene::kNumIntentions; ++k) {
      if (mask != nullptr ? ((*mask)[static_cast<std::size_t>(i)] & (1U << k)) == 0 : k != o.intention) continue;
      Proximity::Seen& seen = near.seen[static_cast<std::size_t>(i * scene::kNumIntentions + k)];
      const double moved_m = std::abs(s.ego_s_m - seen.ego_s_m) + std::abs(o.s_m - seen.other_s_m);
      if (seen.distance_m - kLipschitz * moved_m - kSlack_m > reach_m) continue;
      const auto& table = ov.tables[static_cast<std::size_t>(k)];
      const geometry::Vec2 c = table.point_at(o.s_m);
      const double d2 = (c - centre).squared_norm();
      seen = {std::sqrt(d2), s.ego_s_m, o.s_m};
      if (d2 > reach_m * reach_m) continue;
      if (!ego) ego = scene_->ego_footprint(s.path, s.ego_s_m);
      const geometry::Footprint f{c, table.tangent_at(o.s_m), ov.size.length_m, ov.size.width_m};
      if (geometry::distance(*ego, f) < margin_m) return true;
    }
  }
  return false;
}

double Model::clearance_m(const State& s) const {
  const geometry::Footprint ego = scene_->ego_footprint(s.path, s.ego_s_m);
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i < scene_->num_others(); ++i) {
    const OtherState o = vehicle(s, i);
    best = std::min(best, geometry::distance(ego, scene_->other_footprint(i, o.intention, o.s_m)));
  }
  return best;
}

State Model::next_state(const State& s, pomdp::Action a, pomdp::Rng& /*rng*/) const { return move(s, a, nullptr); }

namespace {

/// Distance covered in `tau` by a vehicle at speed v changing speed at `a` until `limit`.
double moved_travel(double v, double tau, double a, double limit) {
  if (a == 0.0 || (a < 0.0 ? v <= limit : v >= limit)) return v * tau;
  const double t_b = (limit - v) / a;
  if (tau <= t_b) return v * tau + 0.5 * a * tau * tau;
  return (limit * limit - v * v) / (2.0 * a) + limit * (tau - t_b);
}

}  // namespace

OtherMotion OtherMotion::slowing(const State& s, double decel_mps2, double floor_mps) {
  OtherMotion m;
  for (std::size_t i = 0; i < static_cast<std::size_t>(s.n_others); ++i) {
    m.accel_mps2[i] = -decel_mps2;
    m.limit_mps[i] = std::min<double>(s.others[i].v_mps, floor_mps);
  }
  return m;
}

OtherMotion OtherMotion::speeding(const State& s, double accel_mps2, double gain_mps) {
  OtherMotion m;
  for (std::size_t i = 0; i < static_cast<std::size_t>(s.n_others); ++i) {
    m.accel_mps2[i] = accel_mps2;
    m.limit_mps[i] = s.others[i].v_mps + gain_mps;
  }
  return m;
}

bool OtherMotion::moves_any(int n_others) const {
  for (std::size_t i = 0; i < static_cast<std::size_t>(n_others); ++i) {
    if (accel_mps2[i] != 0.0) return true;
  }
  return false;
}

State Model::move(const State& s, pomdp::Action a, const IntentionMask* mask, const OtherMotion* motion) const {
  Proximity near;
  return move(s, a, mask, motion, near);
}

State Model::move(const State& s, pomdp::Action a, const IntentionMask* mask, const OtherMotion* motion, Proximity& near) const {
  State n = s;
  if (s.status != Status::running) return n;
  const ActionParts act = decode(a);
  if (n.path < 0 && act.turn) n.path = static_cast<std::int8_t>(commit_path(s.ego_s_m));
  const double dt = params_.step_s;
  const int ramp_path = n.path;
  const int last = scene_->num_paths() - 1;
  const int k_sub = params_.collision_substeps;
  // The command is the same over the step; the motion over the whole step serves every use of it.
  const double command = ego_command(s, act, ramp_path);
  const scene::LonMotion end = ego_ramp_from(s, act, command, dt);
  for (int k = 1; k <= k_sub; ++k) {
    const double tau = dt * k / k_sub;
    n.ego_s_m = s.ego_s_m + (tau == dt ? end : ego_ramp_from(s, act, command, tau)).ds_m;
    if (n.path < 0 && n.ego_s_m > scene_->ego_path(last).turn_s_m) n.path = static_cast<std::int8_t>(last);
    for (int i = 0; i < s.n_others; ++i) {
      const OtherState& o = s.others[static_cast<std::size_t>(i)];
      const double d = motion != nullptr ? moved_travel(o.v_mps, tau, motion->accel_mps2[static_cast<std::size_t>(i)], motion->limit_mps[static_cast<std::size_t>(i)]) : o.v_mps * tau;
      n.others[static_cast<std::size_t>(i)].s_m = static_cast<float>(o.s_m + d);
    }
    if (too_close(n, s.step + static_cast<double>(k) / k_sub, params_.safe_distance_m, mask, near)) {
      n.status = Status::collision;
      break;
    }
  }
  if (n.status == Status::collision) {
    // Finish the step's motion so that the state is the one at the end of the step.
    n.ego_s_m = s.ego_s_m + end.ds_m;
    for (int i = 0; i < s.n_others; ++i) {
      const OtherState& o = s.others[static_cast<std::size_t>(i)];
      const double d = motion != nullptr ? moved_travel(o.v_mps, dt, motion->accel_mps2[static_cast<std::size_t>(i)], motion->limit_mps[static_cast<std::size_t>(i)]) : o.v_mps * dt;
      n.others[static_cast<std::size_t>(i)].s_m = static_cast<float>(o.s_m + d);
    }
  }
  if (motion != nullptr) {
    for (int i = 0; i < s.n_others; ++i) {
      const double v = s.others[static_cast<std::size_t>(i)].v_mps;
      const double limit = motion->limit_mps[static_cast<std::size_t>(i)];
      const double acc = motion->accel_mps2[static_cast<std::size_t>(i)];
      if (acc == 0.0 || (acc < 0.0 ? v <= limit : v >= limit)) continue;
      n.others[static_cast<std::size_t>(i)].v_mps =
          static_cast<float>(acc < 0.0 ? std::max(limit, v + acc * dt) : std::min(limit, v + acc * dt));
    }
  }
  n.ego_v_mps = end.end.v_mps;
  n.ego_a_mps2 = static_cast<float>(end.end.a_mps2);
  n.step = static_cast<std::uint16_t>(s.step + 1);
  if (n.path < 0 && n.ego_s_m > scene_->ego_path(last).turn_s_m) n.path = static_cast<std::int8_t>(last);
  if (n.status == Status::running && n.path >= 0 && n.ego_s_m >= scene_->ego_path(n.path).goal_s_m) {
    n.status = Status::goal;
  }
  return n;
}

double Model::march_reward(int path, double s_m) const {
  const geometry::Vec2 m = scene_->marching_xy(scene_->ego_point(path, s_m));
  return params_.reward.march_y * m.y + params_.reward.march_x * m.x;
}

double Model::reward(const State& s, pomdp::Action a, const State& next) const {
  if (s.status != Status::running) return 0.0;
  const RewardParams& w = params_.reward;
  const ActionParts act = decode(a);
  double r = 0.0;
  if (next.status == Status::collision) r += w.collision;
  if (next.status == Status::goal) r += w.goal;
  const double dv = next.ego_v_mps - params_.v_ref_mps;
  r -= w.speed_weight * dv * dv;
  r += march_reward(next.path, next.ego_s_m);
  if (s.ego_v_mps + act.accel_mps2 * params_.step_s < -1e-9) r += w.backwards;
  const double lat = next.ego_v_mps * next.ego_v_mps * std::abs(scene_->ego_curvature(next.path, next.ego_s_m));
  if (lat > params_.lateral_accel_max_mps2) {
    const double e = lat - params_.lateral_accel_max_mps2;
    r -= w.lateral_weight * e * e;
  }
  return r;
}

Observation Model::observe(const State& s) const {
  Observation o;
  o.ego_path = s.path;
  o.n_others = static_cast<std::uint8_t>(scene_->num_others());
  for (int i = 0; i < scene_->num_others(); ++i) {
    const OtherState v = vehicle(s, i);
    const geometry::Vec2 p = scene_->other(i).tables[v.intention].point_at(v.s_m);
    o.others[static_cast<std::size_t>(i)] = {p.x, p.y, v.v_mps, v.s_m >= 0.0};
  }
  return o;
}

Observation Model::observation(const State& /*s*/, pomdp::Action /*a*/, const State& next, pomdp::Rng& rng) const {
  Observation o = observe(next);
  if (params_.obs_noise_m > 0.0 || params_.obs_noise_mps > 0.0) {
    auto gauss = [&rng] {
      // Box-Muller from the solver's generator (same numbers on every standard library).
      const double u1 = std::max(rng.uniform(), 1e-300);
      const double u2 = rng.uniform();
      return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * 3.141592653589793 * u2);
    };
    for (int i = 0; i < o.n_others; ++i) {
      auto& v = o.others[static_cast<std::size_t>(i)];
      v.x_m += params_.obs_noise_m * gauss();
      v.y_m += params_.obs_noise_m * gauss();
      v.v_mps += params_.obs_noise_mps * gauss();
    }
  }
  return o;
}

pomdp::StepResult<State, Observation> Model::step(const State& s, pomdp::Action a, pomdp::Rng& rng) const {
  State n = next_state(s, a, rng);
  Observation o = observation(s, a, n, rng);
  const double r = reward(s, a, n);
  return {n, o, r, is_terminal(n)};
}

std::uint64_t Model::obs_key(const Observation& o) const {
  // Vehicles still behind their stop line are left out: every route of a vehicle runs along the same
  // line there, so its position carries no information about its intention, and a vehicle that
  // appears far away does not change the branches of the tree.
  std::uint64_t h = mix(0x243f6a8885a308d3ULL, static_cast<std::uint64_t>(o.ego_path + 1));
  for (int i = 0; i < o.n_others; ++i) {
    const ObservedVehicle& v = o.others[static_cast<std::size_t>(i)];
    if (!v.informative) continue;
    h = mix(h, static_cast<std::uint64_t>(i) + 1);
    h = mix(h, cell(v.x_m, params_.obs_cell_m));
    h = mix(h, cell(v.y_m, params_.obs_cell_m));
    h = mix(h, cell(v.v_mps, params_.obs_cell_mps));
  }
  return h;
}

double Model::lateral_limit_speed(int path, double s_m) const {
  double k = 0.0;
  for (double ds = 0.0; ds <= 6.0; ds += 1.0) k = std::max(k, std::abs(scene_->ego_curvature(path, s_m + ds)));
  return k > 0.0 ? std::sqrt(params_.lateral_accel_max_mps2 / k) : std::numeric_limits<double>::infinity();
}

void Model::heuristic_rollout(Lookahead policy, Rollout& r) const {
  for (; r.k < params_.heuristic_steps && r.x.status == Status::running; ++r.k) {
    const pomdp::Action a = policy == Lookahead::yield ? yield_action(*this, r.x) : go_action(*this, r.x);
    if (policy == Lookahead::shared && yield_action(*this, r.x) != a) break;
    const State n = move(r.x, a, nullptr, nullptr, r.near);
    r.value += r.g * reward(r.x, a, n);
    r.g *= params_.discount;
    r.x = n;
  }
}

double Model::heuristic(const State& s) const {
  // The better of two look-aheads: going (go_action) and yielding (yield_action). While the two
  // policies take the same action they are in the same state with the same value so far (the
  // yielding policy goes while nothing threatens): that part is simulated once.
  if (s.status != Status::running) return 0.0;
  Rollout shared;
  shared.x = s;
  heuristic_rollout(Lookahead::shared, shared);
  Rollout go = shared, yield = shared;
  heuristic_rollout(Lookahead::go, go);
  heuristic_rollout(Lookahead::yield, yield);
  return std::max(go.value, yield.value);
}

}  // namespace ctp::leftturn
