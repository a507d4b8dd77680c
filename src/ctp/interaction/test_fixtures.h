#pragma once
/// Synthetic fixtures for the interaction tests: a four-way intersection written as Lanelet2 OSM
/// (with lat/lon from the inverse UTM projection) and vehicle tracks with known turn onsets,
/// written as INTERACTION CSV. Nothing here comes from the recorded dataset.

#include <array>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "ctp/geometry/vec2.h"
#include "ctp/interaction/tracks.h"

namespace ctp::interaction::testing {

/// A right-hand-traffic four-way crossing of two straight roads, one lane each way.
struct FourWaySpec {
  geom::Vec2 centre{1000.0, 1000.0};  ///< map-frame centre, metres
  double rotation_rad = 0.0;          ///< whole map rotated by this about the centre
  double lane_width_m = 3.5;
  double box_half_m = 8.0;            ///< the intersection area spans +-box_half around the centre
  double road_length_m = 50.0;        ///< approach and exit lanes this long
  double stop_line_back_m = 1.0;      ///< stop lines this far before the box edge (0: none)
  bool all_way_stop = true;
  int lanes = 1;                      ///< lanes each way (1 or 2); left turns from and to lane 0
  /// Roads present: south, east, north, west (a T-junction leaves one out).
  std::array<bool, 4> roads{true, true, true, true};
};

/// The OSM XML text of the map.
std::string four_way_osm(const FourWaySpec& spec);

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
Track left_turn_track(const FourWaySpec& spec, const LeftTurnTrack& t, std::int64_t track_id);
/// A straight track from the south approach to the north exit, in inbound lane `lane`.
Track straight_track(const FourWaySpec& spec, double speed_mps, std::int64_t track_id, int lane = 0);

/// Writes tracks as an INTERACTION CSV (header, sorted rows, `eol` line endings).
std::string tracks_csv(const std::vector<Track>& tracks, const std::string& eol = "\n");

/// The point (x, y) of the unrotated local frame in the map frame.
geom::Vec2 to_map(const FourWaySpec& spec, geom::Vec2 local);

/// A fresh empty directory under the system temp directory.
std::filesystem::path temp_dir(const std::string& name);
void write_file(const std::filesystem::path& p, const std::string& text);

}  // namespace ctp::interaction::testing
