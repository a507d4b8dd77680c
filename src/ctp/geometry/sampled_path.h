#pragma once
/// A path tabulated at a fixed spacing for fast queries in the planner's inner loop: position and
/// heading by linear interpolation, no trigonometry. Outside [0, length] it continues along the end
/// tangents, like Path.

#include <vector>

#include "ctp/geometry/path.h"

namespace ctp::geometry {

class SampledPath {
 public:
  SampledPath() = default;
  /// Tabulates `path` every `spacing_m` (> 0). With 0.25 m on a 5 m radius the chord error is
  /// spacing^2 / (8 R) = 1.6 mm.
  SampledPath(const Path& path, double spacing_m = 0.25);

  double length_m() const { return length_m_; }
  Vec2 point_at(double s_m) const;
  /// Unit tangent at s (interpolated and renormalised).
  Vec2 tangent_at(double s_m) const;
  double curvature_at(double s_m) const;

 private:
  struct Sample {
    Vec2 p;
    Vec2 t;
    double k;
  };
  std::vector<Sample> samples_;
  double spacing_m_ = 1.0;
  double inv_spacing_ = 1.0;
  double length_m_ = 0.0;
};

}  // namespace ctp::geometry
