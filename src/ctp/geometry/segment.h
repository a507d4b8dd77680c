#pragma once
/// Path segments of constant curvature: a straight line (curvature 0) or a circular arc.

#include "ctp/geometry/vec2.h"

namespace ctp::geometry {

/// The foot of a point's projection onto a segment or path.
struct Projection {
  double s_m = 0.0;       ///< arc length of the foot, from the start of the segment or path
  double d_m = 0.0;       ///< signed lateral offset, positive to the left of the direction of travel
  double distance_m = 0.0;  ///< |point - foot|; equals |d_m| when the foot is a true perpendicular foot
};

/// A segment of constant signed curvature (positive turns left). Lines have curvature 0.
/// A value type: start pose, length and curvature define it completely.
class Segment {
 public:
  /// A straight segment of `length_m` from `start` along its heading.
  static Segment line(const Pose2& start, double length_m);
  /// A circular arc from `start` with radius `radius_m` > 0 and signed sweep `sweep_rad`
  /// (positive turns left, counter-clockwise).
  static Segment arc(const Pose2& start, double radius_m, double sweep_rad);

  const Pose2& start() const { return start_; }
  double length_m() const { return length_m_; }
  double curvature_1pm() const { return curvature_1pm_; }
  bool is_line() const { return curvature_1pm_ == 0.0; }
  double radius_m() const;           ///< 1 / |curvature|; infinity for a line
  double sweep_rad() const { return curvature_1pm_ * length_m_; }

  /// Point, heading and pose at arc length `s_m` in [0, length]; outside that range the
  /// segment's own curve is continued (use Path for tangent extension beyond a path's ends).
  Vec2 point_at(double s_m) const;
  double heading_at(double s_m) const { return wrap_angle(start_.heading_rad + curvature_1pm_ * s_m); }
  Pose2 pose_at(double s_m) const { return {point_at(s_m), heading_at(s_m)}; }
  Pose2 end() const { return end_; }
  /// Centre of the arc (undefined for a line).
  Vec2 centre() const { return centre_; }

  /// Projection onto the segment, with s clamped to [lo_m, hi_m] (which may extend past the ends
  /// for a line, to model tangent extension). For an arc, s stays within [0, length].
  Projection project(Vec2 p, double lo_m, double hi_m) const;

 private:
  Segment(const Pose2& start, double length_m, double curvature_1pm);

  // Derived once at construction so that queries in the planner's inner loop need no trigonometry
  // beyond one atan2 for an arc.
  Pose2 start_;
  double length_m_ = 0.0;
  double curvature_1pm_ = 0.0;
  Vec2 dir0_;    // unit vector of the start heading
  Vec2 centre_;  // arc centre (the start point for a line)
  Pose2 end_;
};

}  // namespace ctp::geometry
