#include "ctp/baselines/rules.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "ctp/common/error.h"
#include "ctp/scene/kinematics.h"

namespace ctp::baselines {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
}

GoProfile::GoProfile(const scene::Scene& scene, int path, double s_m, double v_mps, double v_ref_mps, double accel_mps2,
                     double horizon_s) {
  const double dt = 0.05;
  double t = 0.0;
  double s = s_m;
  double v = v_mps;
  t_.push_back(t);
  s_.push_back(s);
  while (t < horizon_s && s < scene.ego_path(path).goal_s_m + 5.0) {
    const double target = std::min(v_ref_mps, scene.speed_limit(path, s));
    const double v1 = v < target ? std::min(target, v + accel_mps2 * dt) : std::max(target, v - accel_mps2 * dt);
    s += 0.5 * (v + v1) * dt;
    v = std::max(v1, 0.0);
    t += dt;
    t_.push_back(t);
    s_.push_back(s);
    if (v <= 0.0 && accel_mps2 <= 0.0) break;
  }
}

double GoProfile::time_to(double s_m) const {
  if (s_m <= s_.front()) return 0.0;
  const auto it = std::lower_bound(s_.begin(), s_.end(), s_m);
  if (it == s_.end()) return kInf;
  const auto k = static_cast<std::size_t>(it - s_.begin());
  const double f = (s_m - s_[k - 1]) / std::max(1e-12, s_[k] - s_[k - 1]);
  return t_[k - 1] + f * (t_[k] - t_[k - 1]);
}

double earliest_arrival_s(double distance_m, double v_mps, double accel_mps2, double vmax_mps) {
  if (distance_m <= 0.0) return 0.0;
  v_mps = std::max(0.0, v_mps);
  if (accel_mps2 <= 0.0 || v_mps >= vmax_mps) return v_mps > 0.0 ? distance_m / v_mps : kInf;
  const double d_acc = (vmax_mps * vmax_mps - v_mps * v_mps) / (2.0 * accel_mps2);
  if (distance_m <= d_acc) return (std::sqrt(v_mps * v_mps + 2.0 * accel_mps2 * distance_m) - v_mps) / accel_mps2;
  return (vmax_mps - v_mps) / accel_mps2 + (distance_m - d_acc) / vmax_mps;
}

RuleAgent::RuleAgent(const intersection::Intersection& x, const RuleEgo& ego, RuleParams rule, std::string name)
    : scene_(x, scene::PathFamily::ctp, ego.size, ego.limits, ego.conflict_clearance_m),
      rule_(rule),
      ego_(ego),
      name_(std::move(name)) {
  rule_.validate(name_);
  if (rule_.path > scene_.num_paths()) {
    throw FieldError(name_ + ".path", std::to_string(rule_.path),
                     "the intersection has " + std::to_string(scene_.num_paths()) + " candidate paths");
  }
  path_ = rule_.path - 1;
}

void RuleAgent::collect_threats(const scene::Perception& in, double s) {
  threats_.clear();
  for (const scene::PerceivedVehicle& pv : in.others) {
    // The routes and conflict regions of its lane (no capacity: a rule keeps no state per vehicle).
    const scene::OtherVehicle& o = scene_.lane_template(pv.approach, pv.lane, pv.size);
    std::array<geometry::FrenetPoint, scene::kNumIntentions> f{};
    std::array<bool, scene::kNumIntentions> plausible{};
    bool any = false;
    for (int i = 0; i < scene::kNumIntentions; ++i) {
      if (!o.possible[static_cast<std::size_t>(i)]) continue;
      f[static_cast<std::size_t>(i)] = o.routes[static_cast<std::size_t>(i)].to_frenet(pv.position);
      plausible[static_cast<std::size_t>(i)] = std::abs(f[static_cast<std::size_t>(i)].d_m) <= rule_.lateral_gate_m;
      any = any || plausible[static_cast<std::size_t>(i)];
    }
    for (int i = 0; i < scene::kNumIntentions; ++i) {
      const auto k = static_cast<std::size_t>(i);
      if (!o.possible[k] || (any && !plausible[k])) continue;
      for (const intersection::ConflictRegion& c : o.conflicts[static_cast<std::size_t>(path_)][k]) {
        if (f[k].s_m > c.other_s.end_m) continue;  // the vehicle has passed it
        if (s > c.ego_s.end_m) continue;           // the ego has
        threats_.push_back({pv.id, i, f[k].s_m, pv.speed_mps, c});
      }
    }
  }
}

scene::Decision RuleAgent::decide(const scene::Perception& in) {
  const auto t0 = std::chrono::steady_clock::now();
  const double s = in.ego_s_m;
  const double v = in.ego_v_mps;
  scene_.set_stop_at(in.stop_at_s_m);  // an owed stop caps the envelope every target below reads
  collect_threats(in, s);
  // Stop point: before the first threatened region the ego has not entered.
  double stop_s = kInf;
  bool inside = false;
  for (const Threat& t : threats_) {
    if (s >= t.region.ego_s.begin_m) {
      inside = true;
    } else {
      stop_s = std::min(stop_s, t.region.ego_s.begin_m - rule_.stop_margin_m);
    }
  }
  const GoProfile go(scene_, path_, s, v, ego_.v_ref_mps, rule_.go_accel_mps2);
  // Committed once it can no longer stop before the stop point, or once inside a region.
  // With a jerk-limited controller (the comfort profile's car) braking builds up over time: the
  // stopping distances count it (without one, the closed form v^2 / 2b).
  const double hard_brake = 4.0;
  const double jerk = ego_.limits.jerk_mps3;
  const scene::LonState now{v, in.ego_a_mps2};
  const bool cannot_stop = s + scene::stopping_distance(now, hard_brake, jerk) > stop_s + 0.5 * rule_.stop_margin_m;
  const bool go_now = threats_.empty() || inside || cannot_stop || clear(threats_, stop_s, go);
  const double dt = ego_.step_s;
  double target = 0.0;
  if (go_now) {
    target = std::min(ego_.v_ref_mps, scene_.speed_limit(path_, s + v * dt));
  } else {
    // Towards the stop point: no faster than stopping there at brake_mps2 allows, looking one
    // decision ahead; at least creep_mps while more than 2 m away; stopped within 0.3 m of it.
    const double room = stop_s - s - v * dt;
    if (room > 0.3) {
      target = std::min({ego_.v_ref_mps, scene_.speed_limit(path_, s + v * dt), std::sqrt(2.0 * rule_.brake_mps2 * room)});
      if (room > 2.0) target = std::max(target, std::min(rule_.creep_mps, ego_.v_ref_mps));
    }
  }
  scene::Decision d;
  d.accel_mps2 = std::clamp((target - v) / dt, -hard_brake, rule_.go_accel_mps2);
  if (!go_now && std::isfinite(stop_s) && std::isfinite(jerk) && jerk > 0.0) {
    // The command is carried out at the jerk limit: no more than what lets the ego still stop
    // at the stop point braking at brake_mps2 after this decision (else its braking would come
    // too late and it would roll past the stop point into the conflict).
    d.accel_mps2 = scene::stoppable_command(now, d.accel_mps2, -hard_brake, stop_s - s, rule_.brake_mps2, jerk, dt, ego_.limits.max_speed_mps);
  }
  // The driven path is straight up to its CTP like the approach: commit when reaching it.
  const double turn_s = scene_.ego_path(path_).turn_s_m;
  if (in.ego_path >= 0 || s + std::max(v, 0.0) * dt + 0.5 * std::max(d.accel_mps2, 0.0) * dt * dt >= turn_s - 1e-6) {
    d.turn = in.ego_path < 0;
    d.path = path_;
  }
  d.search_accel_mps2 = d.accel_mps2;  // a rule has no search: its action is its recommendation
  d.search_turn = d.turn;
  d.planning_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return d;
}

bool GapAcceptanceAgent::clear(const std::vector<Threat>& threats, double stop_s_m, const GoProfile& go) const {
  const double at_stop = std::isfinite(stop_s_m) ? go.time_to(stop_s_m) : 0.0;
  for (const Threat& t : threats) {
    const double d = t.region.other_s.begin_m - t.other_s_m;
    if (d <= 0.0) return false;  // in the region now
    const double arrival = t.other_v_mps > 0.05 ? d / t.other_v_mps : kInf;
    if (arrival - at_stop < rule().gap_s) return false;
  }
  return true;
}

bool CautiousAgent::clear(const std::vector<Threat>& threats, double /*stop_s_m*/, const GoProfile& go) const {
  for (const Threat& t : threats) {
    const double d = t.region.other_s.begin_m - t.other_s_m;
    const double arrival = earliest_arrival_s(d, t.other_v_mps, rule().other_accel_mps2, rule().other_max_mps);
    if (arrival <= go.time_to(t.region.ego_s.end_m) + rule().margin_s) return false;
  }
  return true;
}

}  // namespace ctp::baselines
