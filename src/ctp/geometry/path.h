#pragma once
/// A path made of line and arc segments that join with continuous position and heading, with
/// its Frenet frame: s along the path (metres from its start), d across it (metres, left positive).
/// The frame is extended before the start and past the end along the end tangents, so s may be
/// negative (a vehicle behind the stop line) or beyond the length.

#include <cstddef>
#include <limits>
#include <vector>

#include "ctp/geometry/segment.h"
#include "ctp/geometry/vec2.h"

namespace ctp::geometry {

/// Frenet coordinates on a path: arc length and signed lateral offset (left positive), metres.
struct FrenetPoint {
  double s_m = 0.0;
  double d_m = 0.0;
};

/// One sample of a path, as written to paths.csv.
struct PathSample {
  double s_m = 0.0;
  Vec2 point;
  double heading_rad = 0.0;
  double curvature_1pm = 0.0;
};

class Path {
 public:
  /// Largest position gap (metres) and heading jump (radians) accepted between consecutive segments.
  static constexpr double kJoinTolerance_m = 1e-6;
  static constexpr double kJoinTolerance_rad = 1e-6;

  Path() = default;
  /// Throws GeometryError if `segments` is empty or two consecutive segments do not join with
  /// continuous position and heading.
  explicit Path(std::vector<Segment> segments);

  const std::vector<Segment>& segments() const { return segments_; }
  double length_m() const { return length_m_; }
  /// Arc length at which segment `i` starts.
  double segment_start_s(std::size_t i) const { return starts_s_[i]; }
  bool empty() const { return segments_.empty(); }

  Pose2 start_pose() const { return segments_.front().start(); }
  Pose2 end_pose() const { return segments_.back().end(); }

  /// Queries by arc length; outside [0, length] the path continues along its end tangents
  /// (straight, curvature 0). At a join, the segment that starts there answers.
  Vec2 point_at(double s_m) const;
  double heading_at(double s_m) const;
  double curvature_at(double s_m) const;
  Pose2 pose_at(double s_m) const;

  /// Samples at s = 0, spacing, 2 spacing, ... and at the end (spacing_m > 0).
  std::vector<PathSample> sample(double spacing_m) const;

  /// Projection onto the nearest point of the (extended) path: the global minimum of distance.
  FrenetPoint to_frenet(Vec2 p) const;
  /// Projection restricted to the part of the path within `window_m` of `seed_s_m` (for tracking a
  /// vehicle from step to step: cheaper, and it cannot jump to a distant branch of a path that
  /// comes back near itself). Falls back to the global projection if the window holds no segment.
  FrenetPoint to_frenet(Vec2 p, double seed_s_m, double window_m) const;
  /// Inverse of to_frenet: the point at distance d to the left of the path point at s.
  Vec2 to_cartesian(FrenetPoint f) const;

  /// Distance from p to the path between s = 0 and s = length (not extended), and the foot's s.
  Projection project_within(Vec2 p) const;

 private:
  std::size_t segment_index(double s_m) const;
  Projection project_range(Vec2 p, std::size_t first, std::size_t last, bool extend_front,
                           bool extend_back) const;

  std::vector<Segment> segments_;
  std::vector<double> starts_s_;
  double length_m_ = 0.0;
};

/// Builds a path segment by segment from a start pose, each segment starting where the last ended.
class PathBuilder {
 public:
  explicit PathBuilder(const Pose2& start) : current_(start) {}
  PathBuilder& line(double length_m);
  /// Signed sweep: positive turns left.
  PathBuilder& arc(double radius_m, double sweep_rad);
  /// A transition whose signed curvature goes from `from_1pm` to `to_1pm` over `length_m` (a
  /// clothoid, as roads join lines and arcs), made of `pieces` arcs of equal length whose
  /// curvatures step evenly between the two (each the clothoid's at the middle of its piece).
  PathBuilder& spiral(double length_m, double from_1pm, double to_1pm, int pieces = 8);
  const Pose2& current() const { return current_; }
  /// Throws GeometryError if no segment was added.
  Path build() const;

 private:
  Pose2 current_;
  std::vector<Segment> segments_;
};

}  // namespace ctp::geometry
