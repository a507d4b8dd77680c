#pragma once
/// Vehicle footprints as oriented rectangles: overlap and distance.

#include <array>

#include "ctp/geometry/vec2.h"

namespace ctp::geometry {

/// An oriented rectangle: centre, unit direction of its length, full length and width (metres).
struct Footprint {
  Vec2 centre;
  Vec2 axis{1.0, 0.0};  ///< unit vector along the length
  double length_m = 4.5;
  double width_m = 1.8;

  std::array<Vec2, 4> corners() const;
  /// Radius of the circumscribed circle.
  double bounding_radius_m() const;
};

/// True when the rectangles overlap (touching counts), by the separating-axis test.
bool overlaps(const Footprint& a, const Footprint& b);
/// Distance between the rectangles: 0 when they overlap.
double distance(const Footprint& a, const Footprint& b);

}  // namespace ctp::geometry
