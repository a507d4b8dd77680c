#pragma once
/// The geometry the left-turn planner reasons over, built once from an intersection: the ego's
/// candidate paths (or the baseline) with their CTP, exit and goal positions, and for each other
/// vehicle its three possible routes (one per intention) with their conflict regions against every
/// ego path. Immutable once built, except that vehicles can be added (a new vehicle appearing).

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "ctp/geometry/footprint.h"
#include "ctp/geometry/sampled_path.h"
#include "ctp/intersection/conflict.h"
#include "ctp/intersection/intersection.h"

namespace ctp::lt {

/// Most other vehicles a state holds (fixed capacity: states stay small value types).
inline constexpr int kMaxOthers = 8;
inline constexpr int kIntentions = 3;  ///< left, straight, right (ix::Intention order)

/// Which path family the ego plans over.
enum class PathFamily { ctp, baseline };

struct VehicleSize {
  double length_m = 4.6;
  double width_m = 1.85;
};

/// One ego path.
struct EgoPath {
  std::string name;          ///< ctp1..ctpN or baseline
  geom::Path path;
  geom::SampledPath table;
  double turn_s_m = 0.0;     ///< where the arc starts (the CTP; 0 for the baseline)
  double exit_s_m = 0.0;     ///< where the path crosses the target arm's stop-line distance (point E)
  double goal_s_m = 0.0;     ///< the path's end
};

/// One other vehicle's possible routes.
struct OtherVehicle {
  ix::Arm approach = ix::Arm::north;
  int lane = 0;
  VehicleSize size{};
  std::array<bool, kIntentions> possible{};            ///< intentions whose exit arm has a lane
  std::array<geom::Path, kIntentions> routes;
  std::array<geom::SampledPath, kIntentions> tables;
  /// conflicts[p][i]: regions of ego path p with route i (empty: they never come close).
  std::vector<std::array<std::vector<ix::ConflictRegion>, kIntentions>> conflicts;
  /// Where the vehicle was first seen, for states stored before it appeared (see Model): at
  /// decision step `appear_step`, at `appear_s_m` (on its approach, where all its routes agree)
  /// with speed `appear_v_mps`, and the prior over its intentions.
  int appear_step = 0;
  double appear_s_m = 0.0;
  double appear_v_mps = 0.0;
  std::array<double, kIntentions> prior{1.0, 1.0, 1.0};
};

class Scene {
 public:
  /// Throws GeometryError/InvalidInputError from the path construction.
  Scene(const ix::Intersection& intersection, PathFamily family, VehicleSize ego_size = {});

  /// Adds a vehicle arriving on `approach` in inbound lane `lane`; returns its index.
  /// Throws InvalidInputError when the scene is full (kMaxOthers) or the lane does not exist.
  int add_vehicle(ix::Arm approach, int lane, VehicleSize size = {});
  /// Records where vehicle `i` appeared (a model change: see Model and Planner).
  void set_appearance(int i, int step, double s_m, double v_mps, std::array<double, kIntentions> prior);

  const ix::Intersection& intersection() const { return intersection_; }
  const ix::TurnPaths& turn() const { return turn_; }
  PathFamily family() const { return family_; }
  const std::vector<EgoPath>& ego_paths() const { return ego_; }
  const EgoPath& ego_path(int i) const { return ego_[static_cast<std::size_t>(i)]; }
  int num_paths() const { return static_cast<int>(ego_.size()); }
  const VehicleSize& ego_size() const { return ego_size_; }
  int num_others() const { return static_cast<int>(others_.size()); }
  const OtherVehicle& other(int i) const { return others_[static_cast<std::size_t>(i)]; }

  /// The ego's position for arc length s on path `path` (-1: not committed, on the approach line).
  geom::Vec2 ego_point(int path, double s_m) const;
  geom::Vec2 ego_tangent(int path, double s_m) const;
  double ego_curvature(int path, double s_m) const;
  geom::Footprint ego_footprint(int path, double s_m) const;
  geom::Footprint other_footprint(int vehicle, int intention, double s_m) const;

  /// The marching frame of the paper's reward R_m = 300 y - 10 x: origin at A, +y along the approach,
  /// -x towards the turn (whatever the real heading or traffic side).
  geom::Vec2 marching_xy(geom::Vec2 world) const;

 private:
  ix::Intersection intersection_;
  ix::TurnPaths turn_;
  PathFamily family_;
  VehicleSize ego_size_;
  std::vector<EgoPath> ego_;
  std::vector<OtherVehicle> others_;
};

}  // namespace ctp::lt
