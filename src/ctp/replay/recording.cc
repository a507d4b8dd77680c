#include "ctp/replay/recording.h"

#include <algorithm>
#include <cmath>

#include "ctp/common/error.h"

namespace ctp::replay {

RecordedVehicle::RecordedVehicle(const interaction::Track& track) {
  if (track.samples.empty()) {
    throw InvalidInputError(track.file + ": track " + std::to_string(track.track_id) + " has no samples");
  }
  t0_s_ = 1e-3 * static_cast<double>(track.samples.front().timestamp_ms);
  if (track.length_m > 0.0) length_m_ = track.length_m;
  if (track.width_m > 0.0) width_m_ = track.width_m;
  xy_.reserve(track.samples.size());
  double s = 0.0;
  for (const interaction::TrackSample& p : track.samples) {
    if (!xy_.empty()) s += (p.position - xy_.back()).norm();
    xy_.push_back(p.position);
    psi_.push_back(p.psi_rad);
    speed_.push_back(p.velocity.norm());
    s_.push_back(s);
  }
}

namespace {

RecordedState blend(geometry::Vec2 a, geometry::Vec2 b, double psi_a, double psi_b, double v_a, double v_b, double s_a,
                    double s_b, double f) {
  return {a + (b - a) * f, psi_a + geometry::wrap_angle(psi_b - psi_a) * f, v_a + (v_b - v_a) * f, s_a + (s_b - s_a) * f};
}

}  // namespace

RecordedState RecordedVehicle::at_time(double t_s) const {
  const double u = std::clamp((t_s - t0_s_) / interaction::kTrackDt_s, 0.0, static_cast<double>(xy_.size() - 1));
  const auto k = std::min(static_cast<std::size_t>(u), xy_.size() - 1);
  if (k + 1 >= xy_.size()) return {xy_[k], psi_[k], speed_[k], s_[k]};
  const double f = u - static_cast<double>(k);
  return blend(xy_[k], xy_[k + 1], psi_[k], psi_[k + 1], speed_[k], speed_[k + 1], s_[k], s_[k + 1], f);
}

RecordedState RecordedVehicle::at_arc(double s_m) const {
  if (s_m <= 0.0) return {xy_.front(), psi_.front(), speed_.front(), 0.0};
  if (s_m >= s_.back()) return {xy_.back(), psi_.back(), speed_.back(), s_.back()};
  // The first sample beyond s; the segment before it holds s.
  const auto it = std::upper_bound(s_.begin(), s_.end(), s_m);
  const auto k = static_cast<std::size_t>(it - s_.begin()) - 1;
  const double len = s_[k + 1] - s_[k];
  const double f = len > 0.0 ? (s_m - s_[k]) / len : 0.0;
  return blend(xy_[k], xy_[k + 1], psi_[k], psi_[k + 1], speed_[k], speed_[k + 1], s_[k], s_[k + 1], f);
}

double RecordedVehicle::time_at_arc(double s_m) const {
  if (s_m >= s_.back()) return t_end_s();
  s_m = std::max(s_m, 0.0);
  // The last sample not beyond s, then the fraction of the way to the next.
  const auto it = std::upper_bound(s_.begin(), s_.end(), s_m);
  const auto k = static_cast<std::size_t>(it - s_.begin()) - 1;
  const double len = k + 1 < s_.size() ? s_[k + 1] - s_[k] : 0.0;
  const double f = len > 0.0 ? (s_m - s_[k]) / len : 0.0;
  return t0_s_ + (static_cast<double>(k) + f) * interaction::kTrackDt_s;
}

}  // namespace ctp::replay
