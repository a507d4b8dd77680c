#include "ctp/interaction/onset.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "ctp/common/error.h"

namespace ctp::interaction {

void OnsetParams::validate() const {
  auto check = [](bool ok, const char* field, double v, const char* expected) {
    if (!ok) throw InvalidInputError(std::string("onset.") + field + ": expected " + expected + ", got " + std::to_string(v));
  };
  check(std::isfinite(smoothing_window_s) && smoothing_window_s >= 0.0, "smoothing_window_s", smoothing_window_s,
        "a finite value >= 0");
  check(std::isfinite(yaw_rate_threshold_radps) && yaw_rate_threshold_radps > 0.0, "yaw_rate_threshold_radps",
        yaw_rate_threshold_radps, "a positive value");
  check(std::isfinite(curvature_threshold_1pm) && curvature_threshold_1pm > 0.0, "curvature_threshold_1pm",
        curvature_threshold_1pm, "a positive value");
  check(std::isfinite(min_speed_mps) && min_speed_mps > 0.0, "min_speed_mps", min_speed_mps, "a positive value");
  check(std::isfinite(search_before_entry_m) && search_before_entry_m >= 0.0, "search_before_entry_m",
        search_before_entry_m, "a finite value >= 0");
}

YawProfile yaw_profile(const Track& track, double smoothing_window_s) {
  const std::size_t n = track.samples.size();
  YawProfile p;
  std::vector<double> raw(n);
  for (std::size_t i = 0; i < n; ++i) {
    raw[i] = i == 0 ? track.samples[0].psi_rad
                    : raw[i - 1] + geometry::wrap_angle(track.samples[i].psi_rad - track.samples[i - 1].psi_rad);
  }
  const auto half = static_cast<std::size_t>(std::floor(smoothing_window_s / kTrackDt_s / 2.0 + 1e-9));
  p.heading_rad.resize(n);
  // Prefix sums for the centred moving average; the window shrinks symmetrically at the ends.
  std::vector<double> prefix(n + 1, 0.0);
  for (std::size_t i = 0; i < n; ++i) prefix[i + 1] = prefix[i] + raw[i];
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t h = std::min({half, i, n - 1 - i});
    p.heading_rad[i] = (prefix[i + h + 1] - prefix[i - h]) / static_cast<double>(2 * h + 1);
  }
  p.yaw_rate_radps.assign(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    if (n < 2) break;
    const std::size_t a = i == 0 ? 0 : i - 1;
    const std::size_t b = i + 1 >= n ? n - 1 : i + 1;
    p.yaw_rate_radps[i] = (p.heading_rad[b] - p.heading_rad[a]) / (static_cast<double>(b - a) * kTrackDt_s);
  }
  p.speed_mps.resize(n);
  for (std::size_t i = 0; i < n; ++i) p.speed_mps[i] = track.samples[i].velocity.norm();
  return p;
}

std::size_t sample_before(const Track& track, std::size_t sample, double distance_m) {
  double travelled = 0.0;
  std::size_t i = std::min(sample, track.samples.size() - 1);
  while (i > 0 && travelled < distance_m) {
    travelled += geometry::distance(track.samples[i].position, track.samples[i - 1].position);
    --i;
  }
  return i;
}

std::optional<Onset> detect_onset(const Track& track, std::size_t begin, std::size_t peak_begin, std::size_t end,
                                  bool left, const OnsetParams& params) {
  params.validate();
  if (track.samples.size() < 3) return std::nullopt;
  end = std::min(end, track.samples.size() - 1);
  peak_begin = std::clamp(peak_begin, begin, end);
  if (begin >= end) return std::nullopt;
  const YawProfile prof = yaw_profile(track, params.smoothing_window_s);
  const double sign = left ? 1.0 : -1.0;
  std::vector<double> sig(track.samples.size());
  for (std::size_t i = 0; i < sig.size(); ++i) {
    const double yr = sign * prof.yaw_rate_radps[i];
    sig[i] = params.signal == OnsetSignal::kYawRate ? yr : yr / std::max(prof.speed_mps[i], params.min_speed_mps);
  }
  const double threshold =
      params.signal == OnsetSignal::kYawRate ? params.yaw_rate_threshold_radps : params.curvature_threshold_1pm;
  std::size_t peak = peak_begin;
  for (std::size_t i = peak_begin; i <= end; ++i) {
    if (sig[i] > sig[peak]) peak = i;
  }
  if (sig[peak] < threshold) return std::nullopt;
  std::size_t i = peak;
  while (i > begin && sig[i - 1] >= threshold) --i;
  Onset o;
  o.peak_sample = peak;
  o.peak_signal = sign * sig[peak];
  if (i == begin || sig[i - 1] >= threshold) {
    o.sample = static_cast<double>(i);
  } else {
    const double t = (threshold - sig[i - 1]) / (sig[i] - sig[i - 1]);  // sig[i-1] < threshold <= sig[i]
    o.sample = static_cast<double>(i - 1) + t;
  }
  const auto k = static_cast<std::size_t>(std::floor(o.sample));
  const double frac = o.sample - static_cast<double>(k);
  const geometry::Vec2 a = track.samples[k].position;
  const geometry::Vec2 b = track.samples[std::min(k + 1, track.samples.size() - 1)].position;
  o.position = a + (b - a) * frac;
  o.time_s = o.sample * kTrackDt_s;
  return o;
}

}  // namespace ctp::interaction
