#pragma once
/// Synthetic vehicle tracks for the interaction tests, driven on the four-way maps of
/// ctp/maps/test_fixtures.h, with known turn onsets, written as INTERACTION CSV. Nothing here comes
/// from the recorded dataset.

#include <string>
#include <vector>

#include "ctp/interaction/tracks.h"
#include "ctp/maps/test_fixtures.h"

namespace ctp::interaction::testing {

/// A left turn from the south approach (heading north, in the unrotated frame) to the west exit:
/// straight along the lane centre at `speed_mps`, then from `onset_y_m` (unrotated local y, the
/// box centre at 0) a constant-yaw-rate quarter circle that ends on the west exit lane's centre,
/// then straight west. Positions, velocities and psi are exact (no noise).
struct LeftTurnTrack {
  double onset_y_m = -5.0;
  double speed_mps = 4.0;
  double start_y_m = -40.0;
  double end_x_m = -40.0;
};
Track left_turn_track(const maps::testing::FourWaySpec& spec, const LeftTurnTrack& t, std::int64_t track_id);
/// A straight track from the south approach to the north exit, in inbound lane `lane`.
Track straight_track(const maps::testing::FourWaySpec& spec, double speed_mps, std::int64_t track_id, int lane = 0);

/// Writes tracks as an INTERACTION CSV (header, sorted rows, `eol` line endings).
std::string tracks_csv(const std::vector<Track>& tracks, const std::string& eol = "\n");

}  // namespace ctp::interaction::testing
