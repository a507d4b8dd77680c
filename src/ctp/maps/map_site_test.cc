// A map's left-turn movement as an intersection for the planner (build_map_site), on synthetic
// four-way and T-junction maps at many rotations.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "ctp/common/error.h"
#include "ctp/maps/map_site.h"
#include "ctp/maps/map_turns.h"
#include "ctp/maps/test_fixtures.h"
#include "ctp/intersection/conflict.h"

namespace ctp::maps {
namespace {

constexpr double kPi = std::numbers::pi;
using testing::FourWaySpec;

// A crossing large enough for the default ratios (the fixture's default box gives ctp3 a radius
// below the 4.5 m minimum).
FourWaySpec big(FourWaySpec s = {}) {
  s.box_half_m = 12.0;
  return s;
}

// The name of the fixture's left turn from the south approach (heading north before rotation).
std::string south_left_turn(const LaneletMap& map, double rotation_rad) {
  const auto junctions = find_junctions(map);
  for (const MapTurn& t : left_turns_of_map(map, junctions, {})) {
    const double h = junctions[0].approaches[static_cast<std::size_t>(t.movement.approach)].heading_rad;
    if (std::abs(geometry::wrap_angle(h - 0.5 * kPi - rotation_rad)) < 0.2) return t.movement.name;
  }
  return "";
}

intersection::Arm compass_arm(double from_rad) {
  const double h = geometry::wrap_angle(from_rad);
  if (std::abs(h) <= kPi / 4) return intersection::Arm::east;
  if (h > kPi / 4 && h < 3 * kPi / 4) return intersection::Arm::north;
  if (h < -kPi / 4 && h > -3 * kPi / 4) return intersection::Arm::south;
  return intersection::Arm::west;
}

class MapSiteRotation : public ::testing::TestWithParam<double> {};

TEST_P(MapSiteRotation, ArmsFollowTheEgoAndEveryRouteLeavesItsArmTheRightWay) {
  FourWaySpec spec = big();
  spec.rotation_rad = GetParam();
  const LaneletMap map = parse_lanelet_map(testing::four_way_osm(spec), "fourway.osm");
  const std::string name = south_left_turn(map, spec.rotation_rad);
  ASSERT_FALSE(name.empty());
  const MapSite ms = build_map_site(map, name);
  EXPECT_EQ(ms.movement, name);
  EXPECT_TRUE(ms.notes.empty());
  const double ego_heading = 0.5 * kPi + spec.rotation_rad;
  // Compass rounding at exactly 45 degrees may go either way; the fixtures avoid it.
  EXPECT_EQ(ms.ego_arm, compass_arm(ego_heading + kPi));

  intersection::IntersectionSpec s;
  s.ego_approach = ms.ego_arm;
  s.site = ms.site;
  const intersection::Intersection x{s};
  EXPECT_NEAR(x.ego_turn().start.heading_rad, geometry::wrap_angle(ego_heading), 0.05);
  // Each other arm: traffic from it heads at the arm's angle from the ego's heading, and each
  // intention leaves turning the way it says; all routes of an arm start at one pose.
  const struct {
    intersection::Intention ego_turn;  // the ego, turning this way, leaves by the arm
    double heading_off;      // traffic from that arm heads this far from the ego's heading
  } arms[] = {{intersection::Intention::straight, kPi}, {intersection::Intention::right, 0.5 * kPi}, {intersection::Intention::left, -0.5 * kPi}};
  for (const auto& a : arms) {
    const intersection::Arm arm = intersection::Intersection::exit_arm(ms.ego_arm, a.ego_turn);
    ASSERT_FALSE(ms.site->arm_names[static_cast<int>(arm)].empty()) << intersection::to_string(arm);
    std::optional<geometry::Pose2> first;
    for (intersection::Intention it : intersection::kIntentions) {
      ASSERT_TRUE(x.has_route(arm, it)) << intersection::to_string(arm) << " " << intersection::to_string(it);
      const geometry::Path p = x.route_from(arm, 0, it).path;
      const geometry::Pose2 start = p.start_pose();
      EXPECT_NEAR(std::abs(geometry::wrap_angle(start.heading_rad - ego_heading - a.heading_off)), 0.0, 0.05)
          << intersection::to_string(arm);
      const double turn = geometry::wrap_angle(p.end_pose().heading_rad - start.heading_rad);
      const double nominal = it == intersection::Intention::left ? 0.5 * kPi : it == intersection::Intention::right ? -0.5 * kPi : 0.0;
      EXPECT_NEAR(turn, nominal, 0.1) << intersection::to_string(arm) << " " << intersection::to_string(it);
      if (!first) first = start;
      EXPECT_NEAR(geometry::distance(first->position, start.position), 0.0, 1e-9);
    }
  }
  EXPECT_FALSE(x.has_route(ms.ego_arm, intersection::Intention::straight));
  EXPECT_FALSE(x.road_surfaces().empty());
  EXPECT_FALSE(x.markings().empty());

  // The oncoming straight route crosses every candidate path.
  const intersection::TurnPaths tp = x.ego_paths();
  const geometry::Path oncoming = x.route_from(intersection::Intersection::exit_arm(ms.ego_arm, intersection::Intention::straight), 0, intersection::Intention::straight).path;
  for (std::size_t p = 0; p < tp.candidates.size(); ++p) {
    EXPECT_FALSE(intersection::conflict_regions(tp.candidates[p], oncoming, s.paths.conflict_distance_m).empty()) << "path " << p;
  }
}

INSTANTIATE_TEST_SUITE_P(Rotations, MapSiteRotation, ::testing::Values(0.0, 0.3, 0.7, 1.2, -2.0, 3.0));

TEST(MapSite, TJunctionHasOnlyTheMovementsOfTheMap) {
  FourWaySpec spec = big();
  spec.roads = {true, false, true, true};  // south, east (absent), north, west
  const LaneletMap map = parse_lanelet_map(testing::four_way_osm(spec), "tee.osm");
  const MapSite ms = build_map_site(map, south_left_turn(map, 0.0));
  EXPECT_EQ(ms.ego_arm, intersection::Arm::south);
  intersection::IntersectionSpec s;
  s.ego_approach = ms.ego_arm;
  s.site = ms.site;
  const intersection::Intersection x{s};
  EXPECT_TRUE(x.has_route(intersection::Arm::north, intersection::Intention::straight));
  EXPECT_TRUE(x.has_route(intersection::Arm::north, intersection::Intention::right));   // towards the west
  EXPECT_FALSE(x.has_route(intersection::Arm::north, intersection::Intention::left));   // the east road is absent
  EXPECT_TRUE(ms.site->arm_names[static_cast<int>(intersection::Arm::east)].empty());
  try {
    (void)x.route_from(intersection::Arm::east, 0, intersection::Intention::straight);
    FAIL() << "expected an error";
  } catch (const InvalidInputError& e) {
    EXPECT_NE(std::string(e.what()).find("east arm (no approach"), std::string::npos) << e.what();
  }
}

TEST(MapSite, UnknownMovementListsTheMovementsThatExist) {
  const LaneletMap map = parse_lanelet_map(testing::four_way_osm(big()), "fourway.osm");
  try {
    (void)build_map_site(map, "X>Y");
    FAIL() << "expected an error";
  } catch (const InvalidInputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("fourway.osm"), std::string::npos) << m;
    EXPECT_NE(m.find("expected one of: "), std::string::npos) << m;
  }
}

}  // namespace
}  // namespace ctp::maps
