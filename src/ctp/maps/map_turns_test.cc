#include "ctp/maps/map_turns.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "ctp/common/error.h"
#include "ctp/intersection/conflict.h"
#include "ctp/maps/test_fixtures.h"

namespace ctp::maps {
namespace {

using testing::FourWaySpec;

TEST(MapTurns, FindByNameListsTheAlternatives) {
  const FourWaySpec spec;
  const LaneletMap map = parse_lanelet_map(testing::four_way_osm(spec), "fourway.osm");
  const auto junctions = find_junctions(map);
  const auto turns = left_turns_of_map(map, junctions, {});
  ASSERT_EQ(turns.size(), 4U);
  for (const MapTurn& t : turns) {
    ASSERT_TRUE(t.zone.has_value()) << t.zone_error;
    EXPECT_NEAR(t.zone->L_m, 10.75, 0.01);  // symmetric: every left turn has the same zone
  }
  EXPECT_EQ(find_map_turn(turns, "N>W").movement.name, "N>W");
  try {
    find_map_turn(turns, "X>Y");
    FAIL();
  } catch (const InvalidInputError& e) {
    EXPECT_NE(std::string(e.what()).find("expected one of: "), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("N>W"), std::string::npos);
  }
}

TEST(MapTurns, OncomingRoutesAndTheCandidatePathsFromTheMap) {
  FourWaySpec spec;
  spec.rotation_rad = 0.7;
  const LaneletMap map = parse_lanelet_map(testing::four_way_osm(spec), "fourway.osm");
  const auto junctions = find_junctions(map);
  const auto turns = left_turns_of_map(map, junctions, {});
  const MapTurn& t = turns.front();
  const auto routes = oncoming_routes(map, junctions[0], t, {});
  ASSERT_EQ(routes.size(), 3U);  // straight, right and left of the opposite approach
  int straight = 0;
  for (const MapRoute& r : routes) {
    ASSERT_TRUE(r.path.has_value()) << r.name << ": " << r.error;
    // The opposite approach heads against the turn's approach.
    EXPECT_NEAR(std::abs(geometry::wrap_angle(r.entry.heading_rad - t.spec.start.heading_rad)), 3.14159265, 0.01);
    if (r.movement.kind == TurnKind::kStraight) ++straight;
  }
  EXPECT_EQ(straight, 1);
  // The map's TurnSpec feeds the planner's own path builder; its candidates cross the oncoming
  // straight route.
  intersection::PathParams pp;
  pp.min_turn_radius_m = 2.0;
  const intersection::TurnPaths paths = intersection::build_turn_paths(t.spec, pp);
  ASSERT_EQ(paths.candidates.size(), 4U);  // the road-geometry path, then the three CTP paths
  for (const MapRoute& r : routes) {
    if (r.movement.kind != TurnKind::kStraight) continue;
    for (const auto& c : paths.candidates) EXPECT_FALSE(intersection::conflict_regions(c, *r.path, 3.2).empty());
  }
}

}  // namespace
}  // namespace ctp::maps
