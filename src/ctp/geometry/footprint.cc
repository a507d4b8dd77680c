#include "ctp/geometry/footprint.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ctp::geometry {

std::array<Vec2, 4> Footprint::corners() const {
  const Vec2 l = axis * (0.5 * length_m);
  const Vec2 w = axis.left() * (0.5 * width_m);
  return {centre + l + w, centre - l + w, centre - l - w, centre + l - w};
}

double Footprint::bounding_radius_m() const { return 0.5 * std::hypot(length_m, width_m); }

namespace {

// Half-extent of rectangle r projected on unit axis n.
double half_extent(const Footprint& r, Vec2 n) {
  return 0.5 * r.length_m * std::abs(r.axis.dot(n)) + 0.5 * r.width_m * std::abs(r.axis.left().dot(n));
}

// Squared: the caller takes one square root of the smallest (the planner's collision checks call
// distance() millions of times per episode, and a hypot per candidate pair was 40 % of a sweep).
double point_segment_squared_distance(Vec2 p, Vec2 a, Vec2 b) {
  const Vec2 ab = b - a;
  const double len2 = ab.squared_norm();
  const double t = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (p - (a + ab * t)).squared_norm();
}

}  // namespace

bool overlaps(const Footprint& a, const Footprint& b) {
  const Vec2 d = b.centre - a.centre;
  for (const Vec2 n : {a.axis, a.axis.left(), b.axis, b.axis.left()}) {
    if (std::abs(d.dot(n)) > half_extent(a, n) + half_extent(b, n)) return false;
  }
  return true;
}

double distance(const Footprint& a, const Footprint& b) {
  if (overlaps(a, b)) return 0.0;
  // Disjoint convex polygons: the distance is attained between a vertex of one and an edge of the other.
  const auto ca = a.corners();
  const auto cb = b.corners();
  double best2 = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 4; ++i) {
    const int j = (i + 1) % 4;
    for (int k = 0; k < 4; ++k) {
      best2 = std::min(best2, point_segment_squared_distance(ca[k], cb[i], cb[j]));
      best2 = std::min(best2, point_segment_squared_distance(cb[k], ca[i], ca[j]));
    }
  }
  return std::sqrt(best2);
}

}  // namespace ctp::geometry
