#pragma once
/// Turn onset: where a vehicle starts to steer hard (paper, Section II.A.2, "the starting points
/// where the vehicle makes hard steering").
///
/// The heading (psi_rad) is unwrapped and smoothed with a centred moving average of
/// `smoothing_window_s`; the yaw rate is its central difference. The signal is the yaw rate, or
/// the curvature = yaw rate / max(speed, min_speed_mps). The turning peak is the largest signal in
/// the turn's direction between the entry-gate and the exit-gate crossings (inside the
/// intersection); the onset is where the signal last rises through the threshold before that
/// peak, interpolated linearly between samples, searched back to `search_before_entry_m` of
/// travel before the entry gate (so steering that starts before the stop line is found). A track
/// whose peak stays below the threshold has no onset.

#include <optional>
#include <span>
#include <string>
#include <vector>

#include "ctp/common/enum_names.h"
#include "ctp/geometry/vec2.h"
#include "ctp/interaction/tracks.h"

namespace ctp::interaction {

enum class OnsetSignal { kYawRate, kCurvature };
inline constexpr NamedValue<OnsetSignal> kOnsetSignalNames[] = {{OnsetSignal::kYawRate, "yaw_rate"},
                                                                {OnsetSignal::kCurvature, "curvature"}};
constexpr std::span<const NamedValue<OnsetSignal>> enum_names(OnsetSignal) { return kOnsetSignalNames; }

/// Thresholds of onset detection. Defaults and reasons: docs/interaction.md.
struct OnsetParams {
  OnsetSignal signal = OnsetSignal::kYawRate;
  double smoothing_window_s = 0.5;         ///< centred moving average of the unwrapped heading
  double yaw_rate_threshold_radps = 0.25;  ///< hard steering: |yaw rate| above this (14 deg/s)
  double curvature_threshold_1pm = 0.05;   ///< hard steering for the curvature signal (radius 20 m)
  double min_speed_mps = 1.0;              ///< curvature divides by max(speed, this)
  double search_before_entry_m = 15.0;     ///< the search starts this much travel before the entry gate
  /// Throws InvalidInputError naming the field.
  void validate() const;
};

/// A detected onset.
struct Onset {
  double sample = 0.0;        ///< fractional sample index of the onset
  geometry::Vec2 position;        ///< interpolated position
  double time_s = 0.0;        ///< from the track's first sample
  double peak_signal = 0.0;   ///< largest signal of the turn (rad/s or 1/m), signed
  std::size_t peak_sample = 0;
};

/// Smoothed unwrapped heading and yaw rate (rad/s) per sample.
struct YawProfile {
  std::vector<double> heading_rad;
  std::vector<double> yaw_rate_radps;
  std::vector<double> speed_mps;
};
YawProfile yaw_profile(const Track& track, double smoothing_window_s);

/// The onset of a turn to the left (`left` true) or right: the peak is searched between samples
/// `peak_begin` and `end` (inclusive), the onset from the peak back to `begin` at the earliest;
/// nullopt if the signal never reaches the threshold there.
std::optional<Onset> detect_onset(const Track& track, std::size_t begin, std::size_t peak_begin, std::size_t end,
                                  bool left, const OnsetParams& params);
/// The same with the peak searched over the whole window [begin, end].
inline std::optional<Onset> detect_onset(const Track& track, std::size_t begin, std::size_t end, bool left,
                                         const OnsetParams& params) {
  return detect_onset(track, begin, begin, end, left, params);
}

/// The first sample at or before `sample` that lies `distance_m` of travel earlier (0 if none).
std::size_t sample_before(const Track& track, std::size_t sample, double distance_m);

}  // namespace ctp::interaction
