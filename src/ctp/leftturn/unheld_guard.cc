#include "ctp/leftturn/unheld_guard.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ctp::leftturn {

double time_to_cover_s(double d_m, double v_mps, double a_mps2, double v_max_mps) {
  if (d_m <= 0.0) return 0.0;
  const double v = std::max(0.0, v_mps);
  const double top = std::max(v, v_max_mps);
  if (!(a_mps2 > 0.0) || top <= v) return v > 0.0 ? d_m / v : std::numeric_limits<double>::infinity();
  const double ramp_m = (top * top - v * v) / (2.0 * a_mps2);
  if (d_m <= ramp_m) return (std::sqrt(v * v + 2.0 * a_mps2 * d_m) - v) / a_mps2;
  return (top - v) / a_mps2 + (d_m - ramp_m) / top;
}

namespace {

/// A route is one the vehicle may be on when its position lies within this of it.
constexpr double kOnRouteM = 3.0;
/// An ego this close past the stop point (a stop made a little late) is still held at it.
constexpr double kAtPointM = 0.5;

/// The stop point for one vehicle not held: before the first region it could reach before the
/// ego going now has cleared it, where the ego can still stop before it.
std::optional<double> stop_for(const scene::Scene& scene, const scene::Perception& in, const scene::PerceivedVehicle& pv,
                               const scene::OtherVehicle& lane, const UnheldParams& p, double stop_margin_m) {
  const double s = in.ego_s_m, v = std::max(0.0, in.ego_v_mps);
  const double brake = scene.limits().brake_mps2;
  std::optional<double> out;
  for (std::size_t k = 0; k < static_cast<std::size_t>(scene::kNumIntentions); ++k) {
    if (!lane.possible[k]) continue;
    const geometry::FrenetPoint f = lane.routes[k].to_frenet(pv.position);
    if (std::abs(f.d_m) > kOnRouteM) continue;
    for (int path = 0; path < scene.num_paths(); ++path) {
      if (in.ego_path >= 0 && path != in.ego_path) continue;
      for (const intersection::ConflictRegion& r : lane.conflicts[static_cast<std::size_t>(path)][k]) {
        if (f.s_m > r.other_s.end_m || s > r.ego_s.end_m) continue;  // one of the two is past it
        const double hold = r.ego_s.begin_m - stop_margin_m;
        if (out && hold >= *out) continue;
        // Past the stop point already, or too fast to stop before it: it clears the region instead.
        if (s > hold + kAtPointM || v * v > 2.0 * brake * std::max(0.0, hold - s) + 1e-6) continue;
        const double t_other = time_to_cover_s(r.other_s.begin_m - f.s_m, pv.speed_mps, p.move_off_mps2, p.move_off_to_mps);
        const double t_ego = time_to_cover_s(r.ego_s.end_m - s, v, p.ego_accel_mps2, scene.limits().max_speed_mps);
        if (t_other < t_ego + p.margin_s) out = hold;
      }
    }
  }
  return out;
}

}  // namespace

std::optional<double> unheld_stop_at_s_m(scene::Scene& scene, const scene::Perception& in, std::span<const int> held_ids,
                                         const UnheldParams& p, double stop_margin_m) {
  if (!p.enabled) return std::nullopt;
  std::optional<double> out;
  for (const scene::PerceivedVehicle& pv : in.others) {
    if (std::find(held_ids.begin(), held_ids.end(), pv.id) != held_ids.end()) continue;
    const scene::OtherVehicle& lane = scene.lane_template(pv.approach, pv.lane, pv.size);
    const std::optional<double> at = stop_for(scene, in, pv, lane, p, stop_margin_m);
    if (at && (!out || *at < *out)) out = at;
  }
  return out;
}

}  // namespace ctp::leftturn
