#include "ctp/geometry/segment.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "ctp/common/error.h"

namespace ctp::geometry {

Segment Segment::line(const Pose2& start, double length_m) {
  if (!(length_m >= 0.0) || !std::isfinite(length_m)) {
    throw GeometryError("line segment: length_m must be finite and >= 0, got " + std::to_string(length_m));
  }
  return Segment(start, length_m, 0.0);
}

Segment Segment::arc(const Pose2& start, double radius_m, double sweep_rad) {
  if (!(radius_m > 0.0) || !std::isfinite(radius_m)) {
    throw GeometryError("arc segment: radius_m must be finite and > 0, got " + std::to_string(radius_m));
  }
  if (!std::isfinite(sweep_rad) || std::abs(sweep_rad) > 2.0 * std::numbers::pi) {
    throw GeometryError("arc segment: |sweep_rad| must be at most 2 pi, got " + std::to_string(sweep_rad));
  }
  const double k = (sweep_rad >= 0.0 ? 1.0 : -1.0) / radius_m;
  return Segment(start, radius_m * std::abs(sweep_rad), k);
}

Segment::Segment(const Pose2& start, double length_m, double curvature_1pm)
    : start_(start), length_m_(length_m), curvature_1pm_(curvature_1pm), dir0_(start.direction()) {
  centre_ = curvature_1pm_ == 0.0 ? start_.position : start_.position + dir0_.left() * (1.0 / curvature_1pm_);
  end_ = {point_at(length_m_), heading_at(length_m_)};
}

double Segment::radius_m() const {
  return is_line() ? std::numeric_limits<double>::infinity() : 1.0 / std::abs(curvature_1pm_);
}

Vec2 Segment::point_at(double s_m) const {
  const Vec2 t = dir0_;
  if (is_line()) return start_.position + t * s_m;
  // Exact chord form: stable for small curvature * s.
  const double phi = curvature_1pm_ * s_m;
  const double r = 1.0 / curvature_1pm_;
  return start_.position + t * (r * std::sin(phi)) + t.left() * (r * (1.0 - std::cos(phi)));
}

Projection Segment::project(Vec2 p, double lo_m, double hi_m) const {
  if (is_line()) {
    const Vec2 rel = p - start_.position;
    const double s = std::clamp(rel.dot(dir0_), lo_m, hi_m);
    const Vec2 off = rel - dir0_ * s;
    const double dist = off.norm();
    return {s, dir0_.cross(off) >= 0.0 ? dist : -dist, dist};
  }
  const Vec2 rel = p - centre_;
  const double r = 1.0 / std::abs(curvature_1pm_);
  const double sign = curvature_1pm_ > 0.0 ? 1.0 : -1.0;
  const double rho = rel.norm();
  const double sweep = std::abs(curvature_1pm_) * length_m_;
  const double lo = std::max(lo_m, 0.0);
  const double hi = std::min(hi_m, length_m_);
  // Angle travelled from the start, measured in the direction of travel, in [0, 2 pi).
  const Vec2 rel0 = start_.position - centre_;
  double delta = sign * std::atan2(rel0.cross(rel), rel0.dot(rel));
  if (delta < 0.0) delta += 2.0 * std::numbers::pi;
  if (rho > 0.0 && delta <= sweep && delta * r >= lo && delta * r <= hi) {
    // A true perpendicular foot on the circle: no trigonometry needed for it.
    // The centre lies to the left of a left-turning arc, so points inside the circle are left of it.
    return {delta * r, sign * (r - rho), std::abs(r - rho)};
  }
  // Outside the arc's angular span (or at its centre): the nearer admissible end point.
  const Vec2 a = lo == 0.0 ? start_.position : point_at(lo);
  const Vec2 b = hi == length_m_ ? end_.position : point_at(hi);
  const double da = (p - a).squared_norm();
  const double db = (p - b).squared_norm();
  const double s = da <= db ? lo : hi;
  const Vec2 off = p - (da <= db ? a : b);
  const double dist = off.norm();
  const double side = unit(heading_at(s)).cross(off);
  return {s, side >= 0.0 ? dist : -dist, dist};
}

}  // namespace ctp::geometry
