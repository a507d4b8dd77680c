#pragma once
/// A full stop the ego owes at a line before it may go on (a stop sign, an all-way stop): the world
/// that drives the ego keeps one, tells the planner of it while it is owed
/// (Perception::stop_at_s_m) and holds its controller to it (Scene::set_stop_at), and the metrics
/// read how the stop was made. The same rule scores a recorded driver (replay).

#include <cmath>
#include <optional>

namespace ctp::scene {

/// The stop owed before arc length `stop_at_s_m` (where the vehicle's centre is when its front
/// reaches the line). It is made when the vehicle is slower than `stop_speed_mps` with its centre
/// within `zone_m` of that point (before or, having braked late, past it); passing more than
/// `zone_m` beyond it without stopping misses it (the obligation then ends unmet).
struct StopLine {
  double stop_at_s_m = 0.0;
  bool pending = false;                 ///< owed and neither made nor missed yet
  bool made = false;                    ///< the stop was made
  std::optional<double> made_at_t_s;    ///< when
  double offset_m = 0.0;                ///< the centre's arc length minus stop_at_s_m then (> 0: past the line)
  double stopped_s = 0.0;               ///< time spent slower than stop_speed_mps within the zone

  /// An obligation to stop at `stop_at_s_m`.
  static StopLine owed(double stop_at_s_m) {
    StopLine s;
    s.stop_at_s_m = stop_at_s_m;
    s.pending = true;
    return s;
  }
  /// What the planner and the controller are held to: the stop point while the stop is owed.
  std::optional<double> constraint() const { return pending ? std::optional(stop_at_s_m) : std::nullopt; }

  /// The vehicle at arc length `s_m` and speed `v_mps` at time `t_s`, after a step of `dt_s`.
  void update(double t_s, double s_m, double v_mps, double dt_s, double stop_speed_mps, double zone_m) {
    const double off = s_m - stop_at_s_m;
    const bool in_zone = std::abs(off) <= zone_m;
    if (in_zone && v_mps < stop_speed_mps) {
      stopped_s += dt_s;
      if (pending) {
        pending = false;
        made = true;
        made_at_t_s = t_s;
        offset_m = off;
      }
    }
    if (pending && off > zone_m) pending = false;  // missed
  }
};

}  // namespace ctp::scene
