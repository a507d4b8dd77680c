#pragma once
/// What every layer that drives or plans for a vehicle shares: vehicle sizes, the ego's speed
/// envelope, the path family it plans over, and the capacities that keep states small.

#include <cmath>
#include <span>

#include "ctp/common/enum_names.h"

namespace ctp::scene {

/// Most other vehicles a planner state holds (fixed capacity: states stay small value types).
inline constexpr int kMaxOthers = 8;
/// The intentions of another vehicle: left, straight, right (the order of intersection::kIntentions).
inline constexpr int kNumIntentions = 3;

/// Which path family the ego plans over: the CTP candidate paths, or the road-geometry baseline
/// (one quarter circle from the stop line).
enum class PathFamily { ctp, baseline };
inline constexpr NamedValue<PathFamily> kPathFamilyNames[] = {{PathFamily::ctp, "ctp"}, {PathFamily::baseline, "baseline"}};
constexpr std::span<const NamedValue<PathFamily>> enum_names(PathFamily) { return kPathFamilyNames; }

struct VehicleSize {
  double length_m = 4.6;
  double width_m = 1.85;
  /// Half the diagonal: the radius of the circle around the footprint (Footprint::bounding_radius_m).
  double radius_m() const { return 0.5 * std::hypot(length_m, width_m); }
};

/// The ego's speed envelope: the curve speed sqrt(a_lat / kappa) on the arcs, reached from behind
/// with a comfortable deceleration, and a top speed. Both the planner's model and the simulated
/// ego's low-level controller respect it (a controller does not take a curve faster than it can).
struct SpeedLimits {
  double lateral_accel_max_mps2 = 3.5;
  double brake_mps2 = 3.0;
  double max_speed_mps = 14.0;
};

}  // namespace ctp::scene
