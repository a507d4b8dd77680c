#pragma once
/// A recorded vehicle as the replay drives it: its INTERACTION track as a function of time (the log)
/// and of arc length along its recorded path (what a reactive vehicle keeps while it changes its
/// speed). Times are seconds on the file's clock (timestamp_ms / 1000).

#include <cstddef>
#include <cstdint>
#include <vector>

#include "ctp/geometry/footprint.h"
#include "ctp/geometry/vec2.h"
#include "ctp/interaction/tracks.h"

namespace ctp::replay {

/// A recorded vehicle's state at one instant.
struct RecordedState {
  geometry::Vec2 position;   ///< centre, map frame
  double heading_rad = 0.0;
  double speed_mps = 0.0;
  double s_m = 0.0;          ///< arc length along its recorded path from its first sample
};

class RecordedVehicle {
 public:
  /// Throws InvalidInputError for a track without samples.
  explicit RecordedVehicle(const interaction::Track& track);

  double t_begin_s() const { return t0_s_; }
  double t_end_s() const { return t0_s_ + static_cast<double>(xy_.size() - 1) * interaction::kTrackDt_s; }
  bool present_at(double t_s) const { return t_s >= t0_s_ - 1e-9 && t_s <= t_end_s() + 1e-9; }
  double length_m() const { return length_m_; }
  double width_m() const { return width_m_; }
  double path_length_m() const { return s_.back(); }

  /// The log at time t (linear between samples; clamped to the track's ends).
  RecordedState at_time(double t_s) const;
  /// Where the recorded path is at arc length s (clamped), with the heading recorded there.
  RecordedState at_arc(double s_m) const;
  /// The latest time at which the log had not yet gone beyond arc length s (the log's clock for a
  /// vehicle that is held back at s).
  double time_at_arc(double s_m) const;
  geometry::Footprint footprint(const RecordedState& s) const {
    return {s.position, geometry::unit(s.heading_rad), length_m_, width_m_};
  }

 private:
  double t0_s_ = 0.0;
  double length_m_ = 4.6;
  double width_m_ = 1.85;
  std::vector<geometry::Vec2> xy_;
  std::vector<double> psi_;
  std::vector<double> speed_;
  std::vector<double> s_;  ///< cumulative arc length per sample
};

}  // namespace ctp::replay
