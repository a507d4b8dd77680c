#include "ctp/geometry/segment.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "ctp/common/error.h"

namespace ctp::geom {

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

double Segment::radius_m() const {
  return is_line() ? std::numeric_limits<double>::infinity() : 1.0 / std::abs(curvature_1pm_);
}

Vec2 Segment::centre() const { return start_.position + start_.direction().left() * (1.0 / curvature_1pm_); }

Vec2 Segment::point_at(double s_m) const {
  const Vec2 t = start_.direction();
  if (is_line()) return start_.position + t * s_m;
  // Exact chord form: stable for small curvature * s.
  const double phi = curvature_1pm_ * s_m;
  const double r = 1.0 / curvature_1pm_;
  return start_.position + t * (r * std::sin(phi)) + t.left() * (r * (1.0 - std::cos(phi)));
}

Projection Segment::project(Vec2 p, double lo_m, double hi_m) const {
  if (is_line()) {
    const Vec2 t = start_.direction();
    const Vec2 rel = p - start_.position;
    const double s = std::clamp(rel.dot(t), lo_m, hi_m);
    const Vec2 foot = start_.position + t * s;
    const Vec2 off = p - foot;
    const double dist = off.norm();
    const double side = t.cross(off);
    return {s, side >= 0.0 ? dist : -dist, dist};
  }
  const Vec2 c = centre();
  const Vec2 rel = p - c;
  const double r = 1.0 / std::abs(curvature_1pm_);
  const double sign = curvature_1pm_ > 0.0 ? 1.0 : -1.0;
  const double rho = rel.norm();
  const double sweep = std::abs(curvature_1pm_) * length_m_;
  // Angle travelled from the start, measured in the direction of travel, in [0, 2 pi).
  const Vec2 rel0 = start_.position - c;
  double delta = sign * std::atan2(rel0.cross(rel), rel0.dot(rel));
  if (delta < 0.0) delta += 2.0 * std::numbers::pi;
  double s = 0.0;
  if (rho > 0.0 && delta <= sweep) {
    s = delta * r;
  } else {
    // Outside the arc's angular span (or at its centre): the nearer end point.
    const double d0 = (p - start_.position).squared_norm();
    const double d1 = (p - point_at(length_m_)).squared_norm();
    s = d0 <= d1 ? 0.0 : length_m_;
  }
  s = std::clamp(s, std::max(lo_m, 0.0), std::min(hi_m, length_m_));
  const Vec2 foot = point_at(s);
  const Vec2 off = p - foot;
  const double dist = off.norm();
  const double side = unit(heading_at(s)).cross(off);
  return {s, side >= 0.0 ? dist : -dist, dist};
}

}  // namespace ctp::geom
