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

/// Which path family the ego plans over: the CTP candidate paths, the road-geometry baseline
/// (one quarter circle from the stop line), or the paper's baseline: the same quarter circle, its
/// ego waiting at its stop line while the way is blocked (every conflict region of the ego's path
/// reaches back to where its front is on the line; Scene::lane_geometry).
enum class PathFamily { ctp, baseline, stop_line };
inline constexpr NamedValue<PathFamily> kPathFamilyNames[] = {
    {PathFamily::ctp, "ctp"}, {PathFamily::baseline, "baseline"}, {PathFamily::stop_line, "stop_line"}};
/// True for the families of the one road-geometry quarter circle (baseline, stop_line).
constexpr bool is_single_path(PathFamily f) { return f != PathFamily::ctp; }
constexpr std::span<const NamedValue<PathFamily>> enum_names(PathFamily) { return kPathFamilyNames; }

struct VehicleSize {
  double length_m = 4.6;
  double width_m = 1.85;
  /// Half the diagonal: the radius of the circle around the footprint (Footprint::bounding_radius_m).
  double radius_m() const { return 0.5 * std::hypot(length_m, width_m); }
};

/// How the ego can move, as both the planner's model and the simulated ego's low-level controller
/// know it: the speed envelope (the curve speed sqrt(a_lat / kappa) on the arcs, reached from
/// behind with a comfortable deceleration, and a top speed: a controller does not take a curve
/// faster than it can); the jerk at which the controller moves the acceleration towards a command
/// (a comfortable driver's; infinity: at once); and the physical braking limit, for emergencies.
struct EgoLimits {
  double lateral_accel_max_mps2 = 3.5;
  double brake_mps2 = 3.0;                 ///< the envelope's deceleration before an arc
  double max_speed_mps = 14.0;
  double jerk_mps3 = 4.0;                  ///< the controller's jerk limit in normal driving
  /// The envelope also keeps the turn comfortable where these are set (0: not): the yaw rate
  /// v kappa, the yaw acceleration v^2 dkappa/ds and the lateral jerk v^3 dkappa/ds in a
  /// curvature transition (nuPlan's bounds are 0.95 rad/s, 1.93 rad/s^2 and 8.37 m/s^3).
  double yaw_rate_max_rps = 0.85;
  double yaw_accel_max_rps2 = 1.6;
  double lateral_jerk_max_mps3 = 7.0;
  double emergency_brake_mps2 = 8.0;       ///< the physical limit (a dry road's friction)
  double emergency_jerk_mps3 = 40.0;       ///< how fast full braking builds up
};

}  // namespace ctp::scene
