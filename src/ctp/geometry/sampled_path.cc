#include "ctp/geometry/sampled_path.h"

#include <cmath>

#include "ctp/common/error.h"

namespace ctp::geometry {

SampledPath::SampledPath(const Path& path, double spacing_m) : length_m_(path.length_m()) {
  if (!(spacing_m > 0.0)) throw InvalidInputError("sampled path: spacing_m must be > 0");
  const auto n = static_cast<std::size_t>(std::ceil(length_m_ / spacing_m));
  spacing_m_ = n > 0 ? length_m_ / static_cast<double>(n) : spacing_m;
  inv_spacing_ = 1.0 / spacing_m_;
  samples_.reserve(n + 1);
  for (std::size_t i = 0; i <= n; ++i) {
    const double s = std::min(length_m_, static_cast<double>(i) * spacing_m_);
    samples_.push_back({path.point_at(s), unit(path.heading_at(s)), path.curvature_at(s)});
  }
}

Vec2 SampledPath::point_at(double s_m) const {
  if (s_m <= 0.0) return samples_.front().p + samples_.front().t * s_m;
  if (s_m >= length_m_) return samples_.back().p + samples_.back().t * (s_m - length_m_);
  const double u = s_m * inv_spacing_;
  const auto i = std::min(static_cast<std::size_t>(u), samples_.size() - 2);
  const double f = u - static_cast<double>(i);
  return samples_[i].p + (samples_[i + 1].p - samples_[i].p) * f;
}

Vec2 SampledPath::tangent_at(double s_m) const {
  if (s_m <= 0.0) return samples_.front().t;
  if (s_m >= length_m_) return samples_.back().t;
  const double u = s_m * inv_spacing_;
  const auto i = std::min(static_cast<std::size_t>(u), samples_.size() - 2);
  const double f = u - static_cast<double>(i);
  // Normalised with a plain square root: hypot's care for overflow is not needed for a vector
  // near unit length, and it was a tenth of a sweep's time.
  const Vec2 t = samples_[i].t + (samples_[i + 1].t - samples_[i].t) * f;
  const double n = std::sqrt(t.squared_norm());
  return n > 0.0 ? Vec2{t.x / n, t.y / n} : Vec2{};
}

double SampledPath::curvature_at(double s_m) const {
  if (s_m < 0.0 || s_m > length_m_) return 0.0;
  const auto i = std::min(static_cast<std::size_t>(s_m * inv_spacing_ + 0.5), samples_.size() - 1);
  return samples_[i].k;
}

}  // namespace ctp::geometry
