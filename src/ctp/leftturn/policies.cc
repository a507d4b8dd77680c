#include "ctp/leftturn/policies.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "ctp/scene/kinematics.h"

namespace ctp::leftturn {

pomdp::Action go_action(const Model& m, const State& s) {
  const ModelParams& mp = m.params();
  const scene::Scene& sc = m.scene();
  const int path = s.path >= 0 ? s.path : m.commit_path(s.ego_s_m);
  double target = std::min({mp.v_ref_mps, mp.max_speed_mps, m.lateral_limit_speed(path, s.ego_s_m)});
  // Brake early enough for the arc ahead.
  const scene::EgoPath& p = sc.ego_path(path);
  if (s.ego_s_m < p.turn_s_m) {
    const double v_arc = std::min(target, m.lateral_limit_speed(path, p.turn_s_m));
    const double dist = p.turn_s_m - s.ego_s_m;
    target = std::min(std::max(target, 0.0), std::sqrt(v_arc * v_arc + 2.0 * 2.0 * dist));
  }
  const double a = std::clamp((target - s.ego_v_mps) / mp.step_s, mp.accelerations_mps2.front(), 2.0);
  // Round towards the gentler action so that the target is not overshot.
  int idx = m.accel_index(a);
  if (mp.accelerations_mps2[static_cast<std::size_t>(idx)] > a && idx > 0) --idx;
  return m.encode(idx, s.path < 0 && sc.num_paths() > 1);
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

/// True if the checks consider route k of vehicle i: every route `mask` allows, else its own.
bool considered(const IntentionMask* mask, int i, int k, const OtherState& o) {
  return mask != nullptr ? ((*mask)[static_cast<std::size_t>(i)] & (1U << k)) != 0 : k == o.intention;
}

/// Calls f(o, c) for every conflict region c of the ego's waiting path with a considered route of
/// a vehicle (o: that vehicle in `s`), vehicle by vehicle, route by route.
template <typename F>
void for_each_region(const Model& m, const State& s, const IntentionMask* mask, F&& f) {
  const scene::Scene& sc = m.scene();
  const auto path = static_cast<std::size_t>(m.wait_path(s));
  for (int i = 0; i < sc.num_others(); ++i) {
    const OtherState o = m.vehicle(s, i);
    for (int k = 0; k < scene::kNumIntentions; ++k) {
      if (!considered(mask, i, k, o)) continue;
      for (const intersection::ConflictRegion& c : sc.other(i).conflicts[path][static_cast<std::size_t>(k)]) f(o, c);
    }
  }
}

/// Time for the ego to get from its position in `s` to `s_target` going (accelerating at 2 m/s^2
/// up to v_ref).
double ego_time_to(const Model& m, const State& s, double s_target) {
  const double v = s.ego_v_mps;
  const double d = std::max(0.0, s_target - s.ego_s_m);
  const double vr = std::max(m.params().v_ref_mps, v);
  const double t_acc = (vr - v) / 2.0;
  const double d_acc = v * t_acc + t_acc * t_acc;
  if (d <= d_acc) return (-v + std::sqrt(v * v + 4.0 * d)) / 2.0;
  return t_acc + (d - d_acc) / vr;
}

/// Where the yielding policy would stop: before the first region that a vehicle still threatens
/// (one the ego does not clear well before it arrives); infinity if none does.
double first_stop(const Model& m, const State& s, const IntentionMask* mask) {
  const ModelParams& mp = m.params();
  constexpr double kGap_s = 1.5;
  const double v = s.ego_v_mps;
  double stop_at = std::numeric_limits<double>::infinity();
  for_each_region(m, s, mask, [&](const OtherState& o, const intersection::ConflictRegion& c) {
    if (s.ego_s_m >= c.ego_s.end_m) return;          // the ego is past this region
    if (o.s_m >= c.other_s.end_m) return;            // the other vehicle has cleared it
    const double t_other = o.s_m >= c.other_s.begin_m ? 0.0
                           : o.v_mps > 1e-6          ? (c.other_s.begin_m - o.s_m) / o.v_mps
                                                     : std::numeric_limits<double>::infinity();
    const double t_ego_clear = ego_time_to(m, s, c.ego_s.end_m + 0.5 * m.scene().ego_size().length_m);
    if (t_other > t_ego_clear + kGap_s) return;      // the ego clears the region well before
    double target = c.ego_s.begin_m - mp.stop_margin_m;
    if (s.ego_s_m > target) {
      // Past the comfortable stop point: stop at the region's edge if hard braking still can
      // (an ego already standing at the edge can: it stays), else the ego is committed and the
      // best it can do is clear the region.
      const double brake = -mp.accelerations_mps2.front();
      const double edge = c.ego_s.begin_m - kEdgeGap_m;
      const double stop_s = s.ego_s_m + scene::stopping_distance({v, s.ego_a_mps2}, brake, mp.jerk_mps3);
      if (stop_s > edge + kEdgeTol_m) return;
      target = std::max(edge, stop_s);
    }
    stop_at = std::min(stop_at, target);
  });
  return stop_at;
}

/// `stop_at` moved back before every region it lies in that some vehicle has still to cross
/// (never wait inside another vehicle's path).
double out_of_regions(const Model& m, const State& s, const IntentionMask* mask, double stop_at) {
  for (bool moved = true; moved;) {
    moved = false;
    for_each_region(m, s, mask, [&](const OtherState& o, const intersection::ConflictRegion& c) {
      if (o.s_m >= c.other_s.end_m) return;
      if (stop_at > c.ego_s.begin_m - kEdgeGap_m + kEdgeTol_m && stop_at < c.ego_s.end_m) {
        stop_at = c.ego_s.begin_m - kEdgeGap_m;
        moved = true;
      }
    });
  }
  return stop_at;
}

/// The largest acceleration (up to a creep) after which the ego can still stop before `stop_at`:
/// comfortably (2 m/s^2) if it can, else with the hardest braking; the hardest braking if neither.
pomdp::Action stop_before(const Model& m, const State& s, double stop_at) {
  const ModelParams& mp = m.params();
  const double brake = -mp.accelerations_mps2.front();
  const double comfort = std::min(2.0, brake);
  for (double b : {comfort, brake}) {
    for (int i = mp.num_accels() - 1; i >= 0; --i) {
      if (mp.accelerations_mps2[static_cast<std::size_t>(i)] > 1.0) continue;  // creeping, not launching
      const Model::EgoMotion e = m.ego_motion(s, m.encode(i, false));
      if (s.ego_s_m + e.ds_m + scene::stopping_distance({e.v_mps, e.a_mps2}, b, mp.jerk_mps3) <= stop_at + 1e-6) {
        return m.encode(i, false);
      }
    }
  }
  return m.encode(0, false);
}

}  // namespace

pomdp::Action yield_action(const Model& m, const State& s, const IntentionMask* mask) {
  double stop_at = first_stop(m, s, mask);
  if (!std::isfinite(stop_at)) return go_action(m, s);
  // Not inside another region either: moved back before it if braking allows, else the ego keeps
  // going and clears the regions.
  stop_at = out_of_regions(m, s, mask, stop_at);
  const double brake = -m.params().accelerations_mps2.front();
  const double reach = s.ego_s_m + scene::stopping_distance({s.ego_v_mps, s.ego_a_mps2}, brake, m.params().jerk_mps3);
  if (reach > stop_at + kEdgeTol_m && s.ego_s_m > stop_at - kEdgeGap_m) return go_action(m, s);
  return stop_before(m, s, stop_at);
}

}  // namespace ctp::leftturn
