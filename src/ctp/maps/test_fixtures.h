#pragma once
/// Synthetic maps for the tests of the map layer and above: a four-way intersection written as
/// Lanelet2 OSM (with lat/lon from the inverse UTM projection). Nothing here comes from the
/// recorded dataset. Tracks driven on these maps: ctp/interaction/test_fixtures.h.

#include <array>
#include <filesystem>
#include <string>

#include "ctp/geometry/vec2.h"

namespace ctp::maps::testing {

/// A right-hand-traffic four-way crossing of two straight roads, one lane each way.
struct FourWaySpec {
  geometry::Vec2 centre{1000.0, 1000.0};  ///< map-frame centre, metres
  double rotation_rad = 0.0;          ///< whole map rotated by this about the centre
  double lane_width_m = 3.5;
  double box_half_m = 8.0;            ///< the intersection area spans +-box_half around the centre
  double road_length_m = 50.0;        ///< approach and exit lanes this long
  double stop_line_back_m = 1.0;      ///< stop lines this far before the box edge (0: none)
  bool all_way_stop = true;
  /// Instead of the all-way stop, a priority road: the east and west roads have right of way and
  /// the south and north roads yield (one right_of_way relation each, its ref_line the road's stop
  /// line), refers to a stop sign (usR1-1) when `minor_stop_sign`.
  bool priority_east_west = false;
  bool minor_stop_sign = true;
  int lanes = 1;                      ///< lanes each way (1 or 2); left turns from and to lane 0
  /// Roads present: south, east, north, west (a T-junction leaves one out).
  std::array<bool, 4> roads{true, true, true, true};
};

/// The OSM XML text of the map.
std::string four_way_osm(const FourWaySpec& spec);

/// The point (x, y) of the unrotated local frame in the map frame.
geometry::Vec2 to_map(const FourWaySpec& spec, geometry::Vec2 local);

/// A fresh empty directory under the system temp directory.
std::filesystem::path temp_dir(const std::string& name);
void write_file(const std::filesystem::path& p, const std::string& text);

}  // namespace ctp::maps::testing
