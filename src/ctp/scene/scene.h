#pragma once
/// The geometry the left-turn planner reasons over, built once from an intersection: the ego's
/// candidate paths (or the baseline) with their CTP, exit and goal positions, and for each other
/// vehicle its three possible routes (one per intention) with their conflict regions against every
/// ego path. Immutable once built, except that vehicles can be added (a new vehicle appearing).

#include <array>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "ctp/geometry/footprint.h"
#include "ctp/geometry/sampled_path.h"
#include "ctp/intersection/conflict.h"
#include "ctp/intersection/intersection.h"
#include "ctp/scene/vehicle.h"

namespace ctp::scene {

/// Regions where a vehicle of `size_a` on path `a` and one of `size_b` on path `b` can come closer
/// than `clearance_m` (footprint to the other's swept lane), as s intervals on both paths, from
/// s = 0 to each path's end; sampled every `spacing_m`.
std::vector<intersection::ConflictRegion> footprint_conflicts(const geometry::Path& a, const VehicleSize& size_a, const geometry::Path& b,
                                                    const VehicleSize& size_b, double clearance_m,
                                                    double spacing_m = 0.1);

/// One ego path.
struct EgoPath {
  std::string name;          ///< ctp1..ctpN or baseline
  geometry::Path path;
  geometry::SampledPath table;
  double turn_s_m = 0.0;     ///< where the arc starts (the CTP; 0 for the baseline)
  double exit_s_m = 0.0;     ///< where the path crosses the target arm's stop-line distance (point E)
  double goal_s_m = 0.0;     ///< the path's end
};

/// One other vehicle's possible routes.
struct OtherVehicle {
  intersection::Arm approach = intersection::Arm::north;
  int lane = 0;
  VehicleSize size{};
  double radius_m = 0.0;                               ///< size.radius_m(), kept for the collision checks
  std::array<bool, kNumIntentions> possible{};            ///< intentions whose exit arm has a lane
  std::array<geometry::Path, kNumIntentions> routes;
  std::array<geometry::SampledPath, kNumIntentions> tables;
  /// conflicts[p][i]: regions of ego path p with route i where the two footprints can come closer
  /// than the scene's conflict clearance (empty: they never do). Footprint-aware, unlike the
  /// centreline regions of intersection::conflict_regions: a stop before `ego_s.begin_m` keeps the ego's
  /// corners clear of the other vehicle's swept lane.
  std::vector<std::array<std::vector<intersection::ConflictRegion>, kNumIntentions>> conflicts;
  /// Where the vehicle was first seen, for states stored before it appeared (see Model): at
  /// decision step `appear_step`, at `appear_s_m` (on its approach, where all its routes agree)
  /// with speed `appear_v_mps`, and the prior over its intentions.
  int appear_step = 0;
  double appear_s_m = 0.0;
  double appear_v_mps = 0.0;
  std::array<double, kNumIntentions> prior{1.0, 1.0, 1.0};
};

class Scene {
 public:
  /// Throws GeometryError/InvalidInputError from the path construction.
  /// `conflict_clearance_m`: footprint clearance that defines the conflict regions.
  Scene(const intersection::Intersection& intersection, PathFamily family, VehicleSize ego_size = {}, EgoLimits limits = {},
        double conflict_clearance_m = 1.3);

  /// Adds a vehicle arriving on `approach` in inbound lane `lane`; returns its index.
  /// Throws InvalidInputError when the scene is full (kMaxOthers) or the lane does not exist.
  int add_vehicle(intersection::Arm approach, int lane, VehicleSize size = {});
  /// Puts a vehicle arriving on `approach` in inbound lane `lane` in slot `i` in place of the one
  /// there (a vehicle forgotten: see Planner). Throws InvalidInputError as add_vehicle.
  void replace_vehicle(int i, intersection::Arm approach, int lane, VehicleSize size = {});
  /// The routes and conflict regions a vehicle of `size` on that lane would have (built and kept
  /// on first use; the template add_vehicle copies).
  const OtherVehicle& lane_template(intersection::Arm approach, int lane, const VehicleSize& size);
  /// Computes, ahead of time, the routes and conflict regions of a vehicle of `size` on every
  /// inbound lane of every other arm, so that add_vehicle() for such a vehicle only copies them
  /// (building them is the costly part of a vehicle's appearance). Returns how many lanes it built.
  int precompute_lanes(const VehicleSize& size = {});
  /// Records where vehicle `i` appeared (a model change: see Model and Planner).
  void set_appearance(int i, int step, double s_m, double v_mps, std::array<double, kNumIntentions> prior);

  const intersection::Intersection& intersection() const { return intersection_; }
  const intersection::TurnPaths& turn() const { return turn_; }
  PathFamily family() const { return family_; }
  const std::vector<EgoPath>& ego_paths() const { return ego_; }
  const EgoPath& ego_path(int i) const { return ego_[static_cast<std::size_t>(i)]; }
  int num_paths() const { return static_cast<int>(ego_.size()); }
  const VehicleSize& ego_size() const { return ego_size_; }
  /// ego_size().radius_m(), kept: the collision checks need it at every substep.
  double ego_radius_m() const { return ego_radius_m_; }
  int num_others() const { return static_cast<int>(others_.size()); }
  const OtherVehicle& other(int i) const { return others_[static_cast<std::size_t>(i)]; }

  /// The ego's position for arc length s on path `path` (-1: not committed, on the approach line).
  geometry::Vec2 ego_point(int path, double s_m) const;
  geometry::Vec2 ego_tangent(int path, double s_m) const;
  double ego_curvature(int path, double s_m) const;
  geometry::Footprint ego_footprint(int path, double s_m) const;
  geometry::Footprint other_footprint(int vehicle, int intention, double s_m) const;

  /// The speed envelope at arc length s on `path` (-1: uncommitted, the tightest of the paths the
  /// ego can still take from s).
  double speed_limit(int path, double s_m) const;
  /// A full stop owed at `stop_at_s_m` (StopLine::constraint; nullopt: none): until it is lifted
  /// the envelope also brings the ego to rest there at the envelope's braking (speed_limit(s) <=
  /// sqrt(2 brake_mps2 (stop_at - s)), 0 from the stop point on), so that neither the planner's
  /// model nor the ego's controller can pass the line before stopping.
  void set_stop_at(std::optional<double> stop_at_s_m) { stop_at_s_m_ = stop_at_s_m ? *stop_at_s_m : kNoStop; }
  std::optional<double> stop_at() const { return stop_at_s_m_ < kNoStop ? std::optional(stop_at_s_m_) : std::nullopt; }
  /// The acceleration the ego's controller applies for a commanded `accel_mps2` over `dt_s`: no
  /// more than what keeps the speed within the envelope ahead, and never below `min_accel_mps2`.
  /// With a jerk limit, "ahead" is also as far as the ego runs while its acceleration, now
  /// `a_mps2`, ramps down to the envelope's braking: it must start braking that much earlier.
  double effective_accel(int path, double s_m, double v_mps, double accel_mps2, double dt_s, double min_accel_mps2,
                         double a_mps2 = 0.0) const;
  const EgoLimits& limits() const { return limits_; }

  /// The marching frame of the paper's reward R_m = 300 y - 10 x: origin at A, +y along the approach,
  /// -x towards the turn (whatever the real heading or traffic side).
  geometry::Vec2 marching_xy(geometry::Vec2 world) const;

 private:
  intersection::Intersection intersection_;
  intersection::TurnPaths turn_;
  PathFamily family_;
  VehicleSize ego_size_;
  double ego_radius_m_ = 0.0;
  geometry::Vec2 approach_dir_;  ///< the ego's approach heading (the marching frame's +y), kept for the reward
  EgoLimits limits_;
  double conflict_clearance_m_ = 1.3;
  std::vector<EgoPath> ego_;
  // Speed envelopes tabulated every kLimitStep_m from kLimitFrom_m: one per path, and the uncommitted one.
  static constexpr double kLimitStep_m = 0.25;
  static constexpr double kLimitFrom_m = -150.0;
  std::vector<std::vector<float>> limit_table_;
  std::vector<float> approach_limit_;
  static constexpr double kNoStop = 1e300;
  double stop_at_s_m_ = kNoStop;
  std::vector<OtherVehicle> others_;
  std::vector<OtherVehicle> lanes_;  ///< known lane geometries (templates for add_vehicle)

  /// The envelope's speed at s on a path: the curve speed, and where EgoLimits sets them the yaw
  /// rate, yaw acceleration and lateral jerk limits.
  double comfortable_speed(const geometry::SampledPath& p, double s_m) const;
  const OtherVehicle* find_lane(intersection::Arm approach, int lane, const VehicleSize& size) const;
  OtherVehicle lane_geometry(intersection::Arm approach, int lane, const VehicleSize& size) const;
};

}  // namespace ctp::scene
