#pragma once
/// What a planner perceives at a decision: the ego's own state along its path and the other
/// vehicles it sees. The simulator, a replay of recorded traffic or a user's own simulator fill it
/// in; every planner (POMDP or rule-based) reads it.

#include <optional>
#include <vector>

#include "ctp/geometry/vec2.h"
#include "ctp/intersection/intersection.h"
#include "ctp/scene/vehicle.h"

namespace ctp::scene {

/// One other vehicle as perceived this step.
struct PerceivedVehicle {
  int id = 0;                  ///< a stable track id chosen by the caller
  intersection::Arm approach = intersection::Arm::north;
  int lane = 0;                ///< inbound lane it arrives in
  geometry::Vec2 position;         ///< centre, world frame
  double speed_mps = 0.0;
  VehicleSize size{};
  /// The true intention, known only to a simulator; used only by an oracle planner.
  std::optional<intersection::Intention> true_intention;
};

struct Perception {
  double ego_s_m = 0.0;        ///< on the ego's path (s = 0 at its stop line)
  double ego_v_mps = 0.0;
  double ego_a_mps2 = 0.0;     ///< the ego's acceleration now (its controller moves it at a bounded jerk)
  int ego_path = -1;           ///< committed path (-1: still on the approach)
  /// A full stop the ego still owes (a stop sign, an all-way stop): its centre must come to rest
  /// at or before this arc length before it may go on (scene::StopLine; nullopt: none owed).
  /// Every planner holds its model to it (Scene::set_stop_at), as the world holds the controller.
  std::optional<double> stop_at_s_m;
  std::vector<PerceivedVehicle> others;
};

}  // namespace ctp::scene
