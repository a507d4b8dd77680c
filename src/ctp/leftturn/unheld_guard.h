#pragma once
/// The safety rule for the vehicles a POMDP planner perceives but does not hold (beyond its
/// capacity, scene::kMaxOthers: Planner's capacity rule). The shield checks only the held ones;
/// this conservative check covers the rest: a vehicle not held that could reach a conflict region
/// of one of its routes with the ego's path before the ego, going at once, has cleared it (the
/// vehicle at its speed or speeding up at `move_off_mps2` towards `move_off_to_mps`, every route
/// its position lies on, whatever its intention) makes the ego stop before that region, if it
/// still can at its envelope's braking. The stop is a point the ego's speed envelope is held to
/// (Scene::set_stop_at), so the search, its policies and the shield all respect it.

#include <optional>
#include <span>
#include <vector>

#include "ctp/common/params.h"
#include "ctp/scene/perception.h"
#include "ctp/scene/scene.h"

namespace ctp::leftturn {

struct UnheldParams {
  bool enabled = true;
  double move_off_mps2 = 1.5;
  double move_off_to_mps = 6.0;
  double margin_s = 1.0;
  double ego_accel_mps2 = 2.0;

  template <typename V>
  void describe(V& v) {
    using params::between;
    v.field(enabled, {.name = "unheld_guard",
                      .doc = "vehicles perceived but beyond the planner's capacity: the ego stops before a conflict region that one of them could reach before the ego, going now, has cleared it"});
    v.field(move_off_mps2, {.name = "unheld_move_off_mps2", .unit = "m/s^2",
                            .doc = "...each such vehicle checked as speeding up at this rate", .range = between(0.0, 10.0)});
    v.field(move_off_to_mps, {.name = "unheld_move_off_to_mps", .unit = "m/s",
                              .doc = "...up to this speed (or its own, if faster)", .range = between(0.0, 40.0)});
    v.field(margin_s, {.name = "unheld_margin_s", .unit = "s",
                       .doc = "...the ego must have cleared the region this long before the vehicle can reach it", .range = between(0.0, 10.0)});
    v.field(ego_accel_mps2, {.name = "unheld_ego_accel_mps2", .unit = "m/s^2",
                             .doc = "...the ego going at this acceleration (up to its envelope's top speed)", .range = params::above_to(0.0, 10.0)});
  }
};

/// The time a body at `v_mps` speeding up at `a_mps2` up to `v_max_mps` (or its own speed, if
/// faster) needs to cover `d_m` (0 for d <= 0; infinity if it cannot).
double time_to_cover_s(double d_m, double v_mps, double a_mps2, double v_max_mps);

/// The arc length on the ego's path the ego must stop at (its centre) for the perceived vehicles
/// not in `held_ids`, or nullopt when none of them requires it. `path` -1: uncommitted (every
/// candidate path's regions count). The vehicles' routes and conflict regions are the scene's lane
/// templates (built on first use). `stop_margin_m`: how far before a region the ego stops.
std::optional<double> unheld_stop_at_s_m(scene::Scene& scene, const scene::Perception& in, std::span<const int> held_ids,
                                         const UnheldParams& p, double stop_margin_m);

}  // namespace ctp::leftturn
