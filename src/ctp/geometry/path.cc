#include "ctp/geometry/path.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "ctp/common/error.h"

namespace ctp::geometry {

Path::Path(std::vector<Segment> segments) : segments_(std::move(segments)) {
  if (segments_.empty()) throw GeometryError("path: needs at least one segment");
  starts_s_.reserve(segments_.size());
  double s = 0.0;
  for (std::size_t i = 0; i < segments_.size(); ++i) {
    if (i > 0) {
      const Pose2 prev = segments_[i - 1].end();
      const Pose2& next = segments_[i].start();
      const double gap = distance(prev.position, next.position);
      const double turn = std::abs(wrap_angle(prev.heading_rad - next.heading_rad));
      if (gap > kJoinTolerance_m || turn > kJoinTolerance_rad) {
        throw GeometryError("path: segment " + std::to_string(i) + " does not join segment " + std::to_string(i - 1) +
                            " (position gap " + std::to_string(gap) + " m, heading jump " + std::to_string(turn) +
                            " rad); expected continuous position and heading");
      }
    }
    starts_s_.push_back(s);
    s += segments_[i].length_m();
  }
  length_m_ = s;
}

std::size_t Path::segment_index(double s_m) const {
  // Last segment whose start is <= s (the segment that starts at a join answers there).
  const auto it = std::upper_bound(starts_s_.begin(), starts_s_.end(), s_m);
  if (it == starts_s_.begin()) return 0;
  return static_cast<std::size_t>(it - starts_s_.begin()) - 1;
}

Vec2 Path::point_at(double s_m) const {
  if (s_m < 0.0) {
    const Pose2 p = start_pose();
    return p.position + p.direction() * s_m;
  }
  if (s_m > length_m_) {
    const Pose2 p = end_pose();
    return p.position + p.direction() * (s_m - length_m_);
  }
  const std::size_t i = segment_index(s_m);
  return segments_[i].point_at(s_m - starts_s_[i]);
}

double Path::heading_at(double s_m) const {
  if (s_m < 0.0) return start_pose().heading_rad;
  if (s_m >= length_m_) return end_pose().heading_rad;
  const std::size_t i = segment_index(s_m);
  return segments_[i].heading_at(s_m - starts_s_[i]);
}

double Path::curvature_at(double s_m) const {
  if (s_m < 0.0 || s_m > length_m_) return 0.0;
  if (s_m == length_m_) return segments_.back().curvature_1pm();
  return segments_[segment_index(s_m)].curvature_1pm();
}

Pose2 Path::pose_at(double s_m) const { return {point_at(s_m), heading_at(s_m)}; }

std::vector<PathSample> Path::sample(double spacing_m) const {
  if (!(spacing_m > 0.0)) throw InvalidInputError("path sampling: spacing_m must be > 0");
  std::vector<PathSample> out;
  const auto n = static_cast<std::size_t>(std::floor(length_m_ / spacing_m));
  out.reserve(n + 2);
  for (std::size_t k = 0; k <= n; ++k) {
    const double s = static_cast<double>(k) * spacing_m;
    if (s > length_m_) break;
    out.push_back({s, point_at(s), heading_at(s), curvature_at(s)});
  }
  if (out.empty() || length_m_ - out.back().s_m > 1e-9) {
    out.push_back({length_m_, point_at(length_m_), heading_at(length_m_), curvature_at(length_m_)});
  }
  return out;
}

Projection Path::project_range(Vec2 p, std::size_t first, std::size_t last, bool extend_front,
                               bool extend_back) const {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  Projection best{0.0, 0.0, kInf};
  auto consider = [&best](const Projection& pr, double s0) {
    if (pr.distance_m < best.distance_m) best = {pr.s_m + s0, pr.d_m, pr.distance_m};
  };
  if (extend_front) {
    // The tangent ray before the start: s in (-inf, 0].
    consider(Segment::line(start_pose(), 0.0).project(p, -kInf, 0.0), 0.0);
  }
  for (std::size_t i = first; i <= last; ++i) {
    consider(segments_[i].project(p, 0.0, segments_[i].length_m()), starts_s_[i]);
  }
  if (extend_back) {
    consider(Segment::line(end_pose(), 0.0).project(p, 0.0, kInf), length_m_);
  }
  return best;
}

FrenetPoint Path::to_frenet(Vec2 p) const {
  const Projection pr = project_range(p, 0, segments_.size() - 1, true, true);
  return {pr.s_m, pr.d_m};
}

FrenetPoint Path::to_frenet(Vec2 p, double seed_s_m, double window_m) const {
  const double lo = seed_s_m - window_m;
  const double hi = seed_s_m + window_m;
  if (hi < 0.0 || lo > length_m_ || !(window_m >= 0.0)) {
    // Window entirely on an extension (or invalid): the tangent ray there, else global.
    if (hi < 0.0) {
      const Projection pr = Segment::line(start_pose(), 0.0).project(p, -std::numeric_limits<double>::infinity(), 0.0);
      return {pr.s_m, pr.d_m};
    }
    if (lo > length_m_ && window_m >= 0.0) {
      const Projection pr = Segment::line(end_pose(), 0.0).project(p, 0.0, std::numeric_limits<double>::infinity());
      return {pr.s_m + length_m_, pr.d_m};
    }
    return to_frenet(p);
  }
  const std::size_t first = segment_index(std::max(lo, 0.0));
  const std::size_t last = segment_index(std::min(hi, length_m_));
  const Projection pr = project_range(p, first, last, lo <= 0.0, hi >= length_m_);
  return {pr.s_m, pr.d_m};
}

Vec2 Path::to_cartesian(FrenetPoint f) const {
  return point_at(f.s_m) + unit(heading_at(f.s_m)).left() * f.d_m;
}

Projection Path::project_within(Vec2 p) const { return project_range(p, 0, segments_.size() - 1, false, false); }

PathBuilder& PathBuilder::line(double length_m) {
  if (std::abs(length_m) < 1e-9) return *this;  // zero-length pieces add nothing; negative ones throw
  segments_.push_back(Segment::line(current_, length_m));
  current_ = segments_.back().end();
  return *this;
}

PathBuilder& PathBuilder::arc(double radius_m, double sweep_rad) {
  if (sweep_rad == 0.0) return *this;
  segments_.push_back(Segment::arc(current_, radius_m, sweep_rad));
  current_ = segments_.back().end();
  return *this;
}

PathBuilder& PathBuilder::spiral(double length_m, double from_1pm, double to_1pm, int pieces) {
  if (!(length_m > 0.0) || pieces < 1) return *this;
  const double piece = length_m / pieces;
  for (int i = 0; i < pieces; ++i) {
    const double k = from_1pm + (to_1pm - from_1pm) * (i + 0.5) / pieces;
    if (std::abs(k) < 1e-12) {
      line(piece);
    } else {
      arc(1.0 / std::abs(k), k * piece);
    }
  }
  return *this;
}

Path PathBuilder::build() const { return Path(segments_); }

}  // namespace ctp::geometry
