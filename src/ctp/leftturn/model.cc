#include "ctp/leftturn/model.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>

#include "ctp/common/error.h"
#include "ctp/leftturn/kinematics.h"

namespace ctp::lt {

namespace {

std::string num(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

std::uint64_t mix(std::uint64_t h, std::uint64_t v) {
  h ^= v + 0x9e3779b97f4a7c15ULL + (h << 6U) + (h >> 2U);
  h *= 0xff51afd7ed558ccdULL;
  return h ^ (h >> 33U);
}

std::uint64_t cell(double v, double size) { return static_cast<std::uint64_t>(static_cast<std::int64_t>(std::floor(v / size))); }

int sample_index(const std::array<double, kIntentions>& p, pomdp::Rng& rng) {
  const double u = rng.uniform() * (p[0] + p[1] + p[2]);
  if (u < p[0]) return 0;
  if (u < p[0] + p[1]) return 1;
  return 2;
}

}  // namespace

void ModelParams::validate(const std::string& where) const {
  // Each value within what a road vehicle and its sensors can mean: beyond these bounds a value is
  // a mistake (a decision step of 1e6 s, a top speed of 1e-9 m/s, a sensor cell of 1e-300 m).
  auto within = [&](double v, double lo, double hi, const char* name, const char* unit) {
    if (!(v >= lo && v <= hi)) {
      throw InvalidInputError(where + "." + name + " = " + num(v) + ": expected " + num(lo) + " to " + num(hi) + " " + unit);
    }
  };
  within(step_s, 0.01, 5.0, "step_s", "s");
  if (!(discount > 0.0 && discount <= 1.0)) {
    throw InvalidInputError(where + ".discount = " + num(discount) + ": expected a value in (0, 1]");
  }
  if (accelerations_mps2.empty() || accelerations_mps2.size() > 32) {
    throw InvalidInputError(where + ".accelerations_mps2: expected 1 to 32 values");
  }
  for (std::size_t i = 1; i < accelerations_mps2.size(); ++i) {
    if (!(accelerations_mps2[i] > accelerations_mps2[i - 1])) {
      throw InvalidInputError(where + ".accelerations_mps2[" + std::to_string(i) + "]: expected increasing values");
    }
  }
  if (accelerations_mps2.front() >= 0.0) throw InvalidInputError(where + ".accelerations_mps2: expected a braking (negative) value");
  if (!(accelerations_mps2.front() >= -20.0 && accelerations_mps2.back() <= 20.0)) {
    throw InvalidInputError(where + ".accelerations_mps2: expected values from -20 to 20 m/s^2");
  }
  within(v_ref_mps, 0.1, 40.0, "v_ref_mps", "m/s");
  within(max_speed_mps, 0.5, 40.0, "max_speed_mps", "m/s");
  within(lateral_accel_max_mps2, 0.1, 15.0, "lateral_accel_max_mps2", "m/s^2");
  within(safe_distance_m, 0.0, 20.0, "safe_distance_m", "m");
  if (collision_substeps < 1 || collision_substeps > 50) {
    throw InvalidInputError(where + ".collision_substeps = " + std::to_string(collision_substeps) + ": expected 1 to 50");
  }
  within(obs_cell_m, 0.001, 100.0, "obs_cell_m", "m");
  within(obs_cell_mps, 0.001, 100.0, "obs_cell_mps", "m/s");
  within(obs_noise_m, 0.0, 10.0, "obs_noise_m", "m");
  within(obs_noise_mps, 0.0, 10.0, "obs_noise_mps", "m/s");
  if (heuristic_steps < 0 || heuristic_steps > 400) {
    throw InvalidInputError(where + ".heuristic_steps = " + std::to_string(heuristic_steps) + ": expected 0 to 400");
  }
  within(stop_margin_m, 0.0, 20.0, "stop_margin_m", "m");
  // Rewards up to 1e12 in size: returns summed over a tree stay far from overflow and precision loss.
  within(reward.collision, -1e12, 0.0, "reward.collision", "(reward units)");
  within(reward.goal, 0.0, 1e12, "reward.goal", "(reward units)");
  within(reward.speed_weight, 0.0, 1e12, "reward.speed_weight", "(reward units)");
  within(reward.backwards, -1e12, 0.0, "reward.backwards", "(reward units)");
  within(reward.lateral_weight, 0.0, 1e12, "reward.lateral_weight", "(reward units)");
  within(reward.march_y, -1e12, 1e12, "reward.march_y", "(reward units)");
  within(reward.march_x, -1e12, 1e12, "reward.march_x", "(reward units)");
}

Model::Model(const Scene& scene, ModelParams params, const RootBelief* belief)
    : scene_(&scene), params_(std::move(params)), belief_(belief) {
  params_.validate();
}

ActionParts Model::decode(pomdp::Action a) const {
  const auto na = static_cast<pomdp::Action>(params_.num_accels());
  return {params_.accelerations_mps2[a % na], a >= na};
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
  const OtherVehicle& v = scene_->other(i);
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
  const OtherVehicle& v = scene_->other(i);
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

Model::EgoMotion Model::ego_motion(const State& s, pomdp::Action a) const {
  const ActionParts act = decode(a);
  const int path = s.path < 0 && act.turn ? commit_path(s.ego_s_m) : s.path;
  const double dt = params_.step_s;
  const double acc = scene_->effective_accel(path, s.ego_s_m, s.ego_v_mps, act.accel_mps2, dt,
                                             params_.accelerations_mps2.front());
  return {travel(s.ego_v_mps, acc, dt, params_.max_speed_mps), speed_after(s.ego_v_mps, acc, dt, params_.max_speed_mps)};
}

pomdp::Action Model::canonical_action(const State& s, pomdp::Action a) const {
  const int na = params_.num_accels();
  const ActionParts parts = decode(a);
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

bool Model::too_close(const State& s, double t_steps, double margin_m, const IntentionMask* mask) const {
  // The ego's heading only once some vehicle is within the bounding circles (most checks end
  // before: the footprint's tangent was a seventh of a sweep's time).
  const geom::Vec2 centre = scene_->ego_point(s.path, s.ego_s_m);
  std::optional<geom::Footprint> ego;
  const double re = scene_->ego_radius_m();
  for (int i = 0; i < scene_->num_others(); ++i) {
    const OtherState o = vehicle_at(s, i, t_steps);
    const OtherVehicle& ov = scene_->other(i);
    const double ro = ov.radius_m;
    for (int k = 0; k < kIntentions; ++k) {
      if (mask != nullptr ? ((*mask)[static_cast<std::size_t>(i)] & (1U << k)) == 0 : k != o.intention) continue;
      const auto& table = ov.tables[static_cast<std::size_t>(k)];
      const geom::Vec2 c = table.point_at(o.s_m);
      if ((c - centre).squared_norm() > (re + ro + margin_m) * (re + ro + margin_m)) continue;
      if (!ego) ego = scene_->ego_footprint(s.path, s.ego_s_m);
      const geom::Footprint f{c, table.tangent_at(o.s_m), ov.size.length_m, ov.size.width_m};
      if (geom::distance(*ego, f) < margin_m) return true;
    }
  }
  return false;
}

double Model::clearance_m(const State& s) const {
  const geom::Footprint ego = scene_->ego_footprint(s.path, s.ego_s_m);
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i < scene_->num_others(); ++i) {
    const OtherState o = vehicle(s, i);
    best = std::min(best, geom::distance(ego, scene_->other_footprint(i, o.intention, o.s_m)));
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
  m.accel_mps2 = -decel_mps2;
  for (int i = 0; i < s.n_others; ++i) m.limit_mps[static_cast<std::size_t>(i)] = std::min<double>(s.others[static_cast<std::size_t>(i)].v_mps, floor_mps);
  return m;
}

OtherMotion OtherMotion::speeding(const State& s, double accel_mps2, double gain_mps) {
  OtherMotion m;
  m.accel_mps2 = accel_mps2;
  for (int i = 0; i < s.n_others; ++i) m.limit_mps[static_cast<std::size_t>(i)] = s.others[static_cast<std::size_t>(i)].v_mps + gain_mps;
  return m;
}

State Model::move(const State& s, pomdp::Action a, const IntentionMask* mask, const OtherMotion* motion) const {
  State n = s;
  if (s.status != Status::running) return n;
  ActionParts act = decode(a);
  if (n.path < 0 && act.turn) n.path = static_cast<std::int8_t>(commit_path(s.ego_s_m));
  const double dt = params_.step_s;
  act.accel_mps2 = scene_->effective_accel(n.path, s.ego_s_m, s.ego_v_mps, act.accel_mps2, dt,
                                           params_.accelerations_mps2.front());
  const double vmax = params_.max_speed_mps;
  const int last = scene_->num_paths() - 1;
  const int k_sub = params_.collision_substeps;
  for (int k = 1; k <= k_sub; ++k) {
    const double tau = dt * k / k_sub;
    n.ego_s_m = s.ego_s_m + travel(s.ego_v_mps, act.accel_mps2, tau, vmax);
    if (n.path < 0 && n.ego_s_m > scene_->ego_path(last).turn_s_m) n.path = static_cast<std::int8_t>(last);
    for (int i = 0; i < s.n_others; ++i) {
      const OtherState& o = s.others[static_cast<std::size_t>(i)];
      const double d = motion != nullptr ? moved_travel(o.v_mps, tau, motion->accel_mps2, motion->limit_mps[static_cast<std::size_t>(i)]) : o.v_mps * tau;
      n.others[static_cast<std::size_t>(i)].s_m = static_cast<float>(o.s_m + d);
    }
    if (too_close(n, s.step + static_cast<double>(k) / k_sub, params_.safe_distance_m, mask)) {
      n.status = Status::collision;
      break;
    }
  }
  if (n.status == Status::collision) {
    // Finish the step's motion so that the state is the one at the end of the step.
    n.ego_s_m = s.ego_s_m + travel(s.ego_v_mps, act.accel_mps2, dt, vmax);
    for (int i = 0; i < s.n_others; ++i) {
      const OtherState& o = s.others[static_cast<std::size_t>(i)];
      const double d = motion != nullptr ? moved_travel(o.v_mps, dt, motion->accel_mps2, motion->limit_mps[static_cast<std::size_t>(i)]) : o.v_mps * dt;
      n.others[static_cast<std::size_t>(i)].s_m = static_cast<float>(o.s_m + d);
    }
  }
  if (motion != nullptr) {
    for (int i = 0; i < s.n_others; ++i) {
      const double v = s.others[static_cast<std::size_t>(i)].v_mps;
      const double limit = motion->limit_mps[static_cast<std::size_t>(i)];
      const double acc = motion->accel_mps2;
      if (acc == 0.0 || (acc < 0.0 ? v <= limit : v >= limit)) continue;
      n.others[static_cast<std::size_t>(i)].v_mps =
          static_cast<float>(acc < 0.0 ? std::max(limit, v + acc * dt) : std::min(limit, v + acc * dt));
    }
  }
  n.ego_v_mps = speed_after(s.ego_v_mps, act.accel_mps2, dt, vmax);
  n.step = static_cast<std::uint16_t>(s.step + 1);
  if (n.path < 0 && n.ego_s_m > scene_->ego_path(last).turn_s_m) n.path = static_cast<std::int8_t>(last);
  if (n.status == Status::running && n.path >= 0 && n.ego_s_m >= scene_->ego_path(n.path).goal_s_m) {
    n.status = Status::goal;
  }
  return n;
}

double Model::march_reward(int path, double s_m) const {
  const geom::Vec2 m = scene_->marching_xy(scene_->ego_point(path, s_m));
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
    const geom::Vec2 p = scene_->other(i).tables[v.intention].point_at(v.s_m);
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

pomdp::Action Model::go_action(const State& s) const {
  const int path = s.path >= 0 ? s.path : commit_path(s.ego_s_m);
  double target = std::min({params_.v_ref_mps, params_.max_speed_mps, lateral_limit_speed(path, s.ego_s_m)});
  // Brake early enough for the arc ahead.
  const EgoPath& p = scene_->ego_path(path);
  if (s.ego_s_m < p.turn_s_m) {
    const double v_arc = std::min(target, lateral_limit_speed(path, p.turn_s_m));
    const double dist = p.turn_s_m - s.ego_s_m;
    target = std::min(std::max(target, 0.0), std::sqrt(v_arc * v_arc + 2.0 * 2.0 * dist));
  }
  const double a = std::clamp((target - s.ego_v_mps) / params_.step_s, params_.accelerations_mps2.front(), 2.0);
  // Round towards the gentler action so that the target is not overshot.
  int idx = accel_index(a);
  if (params_.accelerations_mps2[static_cast<std::size_t>(idx)] > a && idx > 0) --idx;
  return encode(idx, s.path < 0 && scene_->num_paths() > 1);
}

namespace {
/// Where the yielding policy stops when it is already past its comfortable stop point: this far
/// before a conflict region; positions within kEdgeTol_m of a stop point count as at it (an ego
/// that stopped there must not be taken as unable to stop, which sent it on into the region). The
/// tolerance is for the centimetre a real stop (or another integrator) may differ from the
/// model's: at 1 mm, an ego the world's trapezoid integration had stopped 2 mm past the point was
/// sent on in front of a left-turner. It stays well inside the gap, so a stop within it is still
/// short of the region.
constexpr double kEdgeGap_m = 0.05;
constexpr double kEdgeTol_m = 0.01;
}  // namespace

pomdp::Action Model::yield_action(const State& s, const IntentionMask* mask) const {
  const int path = wait_path(s);
  const double v = s.ego_v_mps;
  // Time for the ego to get from s to s_target going (accelerating at 2 m/s^2 up to v_ref).
  auto ego_time_to = [&](double s_target) {
    const double d = std::max(0.0, s_target - s.ego_s_m);
    const double vr = std::max(params_.v_ref_mps, v);
    const double t_acc = (vr - v) / 2.0;
    const double d_acc = v * t_acc + t_acc * t_acc;
    if (d <= d_acc) return (-v + std::sqrt(v * v + 4.0 * d)) / 2.0;
    return t_acc + (d - d_acc) / vr;
  };
  constexpr double kGap_s = 1.5;
  double stop_at = std::numeric_limits<double>::infinity();
  for (int i = 0; i < scene_->num_others(); ++i) {
    const OtherState o = vehicle(s, i);
    for (int k = 0; k < kIntentions; ++k) {
    if (mask != nullptr ? ((*mask)[static_cast<std::size_t>(i)] & (1U << k)) == 0 : k != o.intention) continue;
    for (const ix::ConflictRegion& c : scene_->other(i).conflicts[static_cast<std::size_t>(path)][static_cast<std::size_t>(k)]) {
      if (s.ego_s_m >= c.ego_s.end_m) continue;          // the ego is past this region
      if (o.s_m >= c.other_s.end_m) continue;            // the other vehicle has cleared it
      const double t_other = o.s_m >= c.other_s.begin_m ? 0.0
                             : o.v_mps > 1e-6          ? (c.other_s.begin_m - o.s_m) / o.v_mps
                                                       : std::numeric_limits<double>::infinity();
      const double t_ego_clear = ego_time_to(c.ego_s.end_m + 0.5 * scene_->ego_size().length_m);
      if (t_other > t_ego_clear + kGap_s) continue;      // the ego clears the region well before
      double target = c.ego_s.begin_m - params_.stop_margin_m;
      if (s.ego_s_m > target) {
        // Past the comfortable stop point: stop at the region's edge if hard braking still can
        // (an ego already standing at the edge can: it stays), else the ego is committed and the
        // best it can do is clear the region.
        const double brake = -params_.accelerations_mps2.front();
        const double edge = c.ego_s.begin_m - kEdgeGap_m;
        const double stop_s = s.ego_s_m + v * v / (2.0 * brake);
        if (stop_s > edge + kEdgeTol_m) continue;
        target = std::max(edge, stop_s);
      }
      stop_at = std::min(stop_at, target);
    }
    }
  }
  if (!std::isfinite(stop_at)) return go_action(s);
  // Never wait inside another region that some vehicle has still to cross: move the stop point
  // back before it if braking allows, else keep going and clear the regions.
  const double brake = -params_.accelerations_mps2.front();
  const double reach = s.ego_s_m + v * v / (2.0 * brake);
  for (bool moved = true; moved;) {
    moved = false;
    for (int i = 0; i < scene_->num_others(); ++i) {
      const OtherState o = vehicle(s, i);
      for (int k = 0; k < kIntentions; ++k) {
        if (mask != nullptr ? ((*mask)[static_cast<std::size_t>(i)] & (1U << k)) == 0 : k != o.intention) continue;
        for (const ix::ConflictRegion& c : scene_->other(i).conflicts[static_cast<std::size_t>(path)][static_cast<std::size_t>(k)]) {
          if (o.s_m >= c.other_s.end_m) continue;
          if (stop_at > c.ego_s.begin_m - kEdgeGap_m + kEdgeTol_m && stop_at < c.ego_s.end_m) {
            stop_at = c.ego_s.begin_m - kEdgeGap_m;
            moved = true;
          }
        }
      }
    }
  }
  if (reach > stop_at + kEdgeTol_m && s.ego_s_m > stop_at - kEdgeGap_m) return go_action(s);
  // The largest acceleration after which the ego can still stop before stop_at: comfortably
  // (2 m/s^2) if it can, else with the hardest braking.
  const double comfort = std::min(2.0, brake);
  const double dt = params_.step_s;
  const int path_now = s.path;
  for (double b : {comfort, brake}) {
    for (int i = params_.num_accels() - 1; i >= 0; --i) {
      const double a_cmd = params_.accelerations_mps2[static_cast<std::size_t>(i)];
      if (a_cmd > 1.0) continue;  // creeping, not launching
      const double a = scene_->effective_accel(path_now, s.ego_s_m, v, a_cmd, dt, params_.accelerations_mps2.front());
      const double s1 = s.ego_s_m + travel(v, a, dt, params_.max_speed_mps);
      const double v1 = speed_after(v, a, dt, params_.max_speed_mps);
      if (s1 + v1 * v1 / (2.0 * b) <= stop_at + 1e-6) return encode(i, false);
    }
  }
  return encode(0, false);
}

bool Model::avoidable(const State& s, pomdp::Action a, const IntentionMask& mask, int steps,
                      const OtherMotion* motion) const {
  State x = move(s, a, &mask, motion);
  for (int k = 0; k < steps && x.status == Status::running; ++k) x = move(x, yield_action(x, &mask), &mask, motion);
  return x.status != Status::collision;
}

int Model::continuation(const State& s, pomdp::Action a, const IntentionMask& mask, int steps, bool go,
                        pomdp::Action* plan, const OtherMotion* motion) const {
  int n = 0;
  plan[n++] = a;
  State x = move(s, a, &mask, motion);
  for (int k = 0; k < steps && x.status == Status::running; ++k) {
    const pomdp::Action next = go ? go_action(x) : yield_action(x, &mask);
    plan[n++] = next;
    x = move(x, next, &mask, motion);
  }
  return n;
}

bool Model::survives(const State& s, const pomdp::Action* plan, int n, const IntentionMask& mask,
                     const OtherMotion* motion) const {
  State x = s;
  for (int k = 0; k < n && x.status == Status::running; ++k) x = move(x, plan[k], &mask, motion);
  return x.status != Status::collision;
}

bool Model::clear_to_go(const State& s, pomdp::Action a, const IntentionMask& mask, int steps,
                        const OtherMotion* motion) const {
  State x = move(s, a, &mask, motion);
  for (int k = 0; k < steps && x.status == Status::running; ++k) x = move(x, go_action(x), &mask, motion);
  return x.status != Status::collision;
}

double Model::heuristic(const State& s) const {
  if (s.status != Status::running) return 0.0;
  pomdp::Rng unused(0);
  double best = -std::numeric_limits<double>::infinity();
  for (int policy = 0; policy < 2; ++policy) {
    State x = s;
    double value = 0.0;
    double g = 1.0;
    for (int k = 0; k < params_.heuristic_steps && x.status == Status::running; ++k) {
      const pomdp::Action a = policy == 0 ? go_action(x) : yield_action(x);
      const State n = next_state(x, a, unused);
      value += g * reward(x, a, n);
      g *= params_.discount;
      x = n;
    }
    best = std::max(best, value);
  }
  return best;
}

}  // namespace ctp::lt
