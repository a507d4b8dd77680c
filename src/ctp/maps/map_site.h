#pragma once
/// A left-turn movement of a Lanelet2 map as an intersection the planner and the simulator can use
/// (intersection::IntersectionSpec::site): scenario files and sweeps that name a map and a movement.

#include <memory>
#include <string>
#include <vector>

#include "ctp/intersection/intersection.h"
#include "ctp/maps/junctions.h"
#include "ctp/maps/lanelet_map.h"

namespace ctp::maps {

/// The ego's turn, and for each other approach one route per intention. Arms are assigned
/// relative to the ego's approach: the ego's arm is the compass direction it comes from (nearest
/// of N/E/S/W), and every other approach takes the arm at its angle from the ego's, rounded to a
/// quarter turn (the approach opposite the ego's is the opposite arm). All routes of an arm start
/// from one entry pose (the straight movement's, else the first one's), as the parametric
/// intersection's routes all start in one lane, so that an approaching vehicle's position says
/// nothing of its intention before it turns. For each intention the exit closest to the nominal
/// turn (left +90, straight 0, right -90 deg) is taken.
struct MapSite {
  std::shared_ptr<const intersection::SiteGeometry> site;
  intersection::Arm ego_arm = intersection::Arm::south;
  std::string movement;            ///< the ego's movement, e.g. "S>E"
  int junction = 0;                ///< Junction::index of the movement
  double L_m = 0.0;
  std::vector<std::string> notes;  ///< approaches, movements and routes left out, and why
};
/// Throws InvalidInputError (naming the map and the movement) when the map has no junction or no
/// such left-turn movement, or its critical zone cannot be built. `movement` empty: the first
/// left-turn movement listed by left_turns_of_map.
MapSite build_map_site(const LaneletMap& map, const std::string& movement, const JunctionParams& params = {},
                       double beyond_m = 30.0);

}  // namespace ctp::maps
