#pragma once
/// From a Lanelet2 map to the planner's geometry: every left-turn movement of every junction of
/// the map as an intersection::TurnSpec, with its critical zone (the same code as the parametric
/// intersections), and the routes of the traffic coming the other way. `ctp paths --map`, the map
/// sites (map_site.h) and the CTP analysis all start here.

#include <optional>
#include <string>
#include <vector>

#include "ctp/intersection/turn.h"
#include "ctp/maps/junctions.h"
#include "ctp/maps/lanelet_map.h"

namespace ctp::maps {

/// The TurnSpec of a movement measured on the map.
intersection::TurnSpec turn_spec(const MovementGeometry& g);

/// One left-turn movement of a map.
struct MapTurn {
  int junction = 0;                      ///< Junction::index
  Movement movement;
  MovementGeometry geometry;
  intersection::TurnSpec spec;
  std::optional<intersection::CriticalZone> zone;  ///< nullopt when critical_zone() rejects the geometry
  std::string zone_error;                ///< its message then
};

/// Every (approach, exit) pair of every junction that turns left, in junction, approach, exit
/// order.
std::vector<MapTurn> left_turns_of_map(const LaneletMap& map, const std::vector<Junction>& junctions,
                                       const JunctionParams& params);

/// The movement named `name` (e.g. "S>E", or "ix1:W>S"); throws InvalidInputError listing the
/// names that exist.
const MapTurn& find_map_turn(const std::vector<MapTurn>& turns, const std::string& name);

/// A map's junctions and every left-turn movement of them.
struct MapTurns {
  std::vector<Junction> junctions;  ///< find_junctions
  std::vector<MapTurn> turns;       ///< left_turns_of_map
};
/// Throws InvalidInputError, its message starting with `where` (e.g. "map FILE"), when the map has
/// no junction or no left-turn movement.
MapTurns find_map_turns(const LaneletMap& map, const JunctionParams& params, const std::string& where);

/// The junction of `turn` (Junction::index); throws ctp::Error if `junctions`, the ones the turn
/// was found at, do not hold it.
const Junction& junction_of(const std::vector<Junction>& junctions, const MapTurn& turn);

/// A route of a vehicle coming the other way (from the approach opposite the turn's), for the
/// conflict regions of the candidate paths.
struct MapRoute {
  std::string name;                ///< oncoming_<movement>_<kind>, e.g. oncoming_S>S_straight
  Movement movement;
  geometry::Pose2 entry;               ///< on its stop line (or gate), heading into the junction
  geometry::Pose2 exit;                ///< where it leaves the junction
  std::optional<geometry::Path> path;  ///< intersection::route_path(entry, exit, beyond_m); nullopt if it cannot be built
  std::string error;               ///< why not, then
};
/// The route of movement `m` from `entry` (default: the movement's own A and start heading) to
/// its exit, with intersection::route_path. A straight movement is built straight through, with
/// intersection::route_path's S-bend absorbing the lateral offset: the headings of a map's lanes are never
/// exactly parallel, and a slightly bent road would otherwise give lines that do not meet ahead of
/// the entry.
MapRoute make_route(const LaneletMap& map, const Junction& junction, const Movement& m, const JunctionParams& params,
                    double beyond_m, const std::optional<geometry::Pose2>& entry = std::nullopt);
/// The same from the movement's geometry `g` (one of lane_geometries, say).
MapRoute make_route(const Movement& m, const MovementGeometry& g, double beyond_m,
                    const std::optional<geometry::Pose2>& entry = std::nullopt);
/// The route of one lane of movement `m` (`g` from lane_geometries) along the map's lanelets: from
/// A to the entry lanelet's start, along the centrelines of g.area_lanelets, then `beyond_m`
/// straight on along the exit heading; line segments between the centreline points (s = 0 at A).
/// Without area lanelets, make_route(m, g, beyond_m).
MapRoute make_lane_route(const LaneletMap& map, const Movement& m, const MovementGeometry& g, double beyond_m);
/// The opposite approach is the one heading most nearly against the turn's approach (within
/// approach_heading_tolerance_rad of the reverse); every exit it can reach but a U-turn gives one
/// route (make_route). Empty when no approach comes the other way.
std::vector<MapRoute> oncoming_routes(const LaneletMap& map, const Junction& junction, const MapTurn& turn,
                                      const JunctionParams& params, double beyond_m = 30.0);

}  // namespace ctp::maps
