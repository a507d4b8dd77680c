#include "ctp/maps/junctions.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "ctp/common/error.h"
#include "ctp/maps/test_fixtures.h"

namespace ctp::maps {
namespace {

constexpr double kPi = std::numbers::pi;
using testing::FourWaySpec;

struct Fixture {
  FourWaySpec spec;
  LaneletMap map;
  std::vector<Junction> junctions;
  explicit Fixture(FourWaySpec s) : spec(s), map(parse_lanelet_map(testing::four_way_osm(s), "fourway.osm")) {
    junctions = find_junctions(map);
  }
  int approach_heading(double local_heading) const {
    for (const auto& a : junctions[0].approaches) {
      if (std::abs(geometry::wrap_angle(a.heading_rad - local_heading - spec.rotation_rad)) < 0.1) return a.index;
    }
    return -1;
  }
  int exit_heading(double local_heading) const {
    for (const auto& e : junctions[0].exits) {
      if (std::abs(geometry::wrap_angle(e.heading_rad - local_heading - spec.rotation_rad)) < 0.1) return e.index;
    }
    return -1;
  }
};

class FourWay : public ::testing::TestWithParam<double> {};

TEST_P(FourWay, FindsOneJunctionWithFourApproachesAndExits) {
  FourWaySpec spec;
  spec.rotation_rad = GetParam();
  const Fixture f(spec);
  ASSERT_EQ(f.junctions.size(), 1U);
  const Junction& junction = f.junctions[0];
  // Straight and left-turn lanelets cross others; right turns only merge, so they stay outside.
  EXPECT_EQ(junction.area.size(), 8U);
  ASSERT_EQ(junction.approaches.size(), 4U);
  ASSERT_EQ(junction.exits.size(), 4U);
  EXPECT_EQ(junction.control, "all_way_stop");
  for (const auto& a : junction.approaches) EXPECT_EQ(a.gates.size(), 2U);  // straight + left share the gate
  const int north = f.approach_heading(kPi / 2);
  const int west = f.exit_heading(kPi);
  ASSERT_GE(north, 0);
  ASSERT_GE(west, 0);
  const Movement m = make_movement(junction, north, west, {});
  EXPECT_EQ(m.kind, TurnKind::kLeft);
  EXPECT_NEAR(m.turn_angle_rad, kPi / 2, 1e-6);
  if (spec.rotation_rad == 0.0) {
    EXPECT_EQ(m.name, "N>W");
  }
  EXPECT_EQ(make_movement(junction, north, f.exit_heading(kPi / 2), {}).kind, TurnKind::kStraight);
  EXPECT_EQ(make_movement(junction, north, f.exit_heading(0.0), {}).kind, TurnKind::kRight);
  EXPECT_EQ(make_movement(junction, north, f.exit_heading(-kPi / 2), {}).kind, TurnKind::kUTurn);
}

TEST_P(FourWay, MovementGeometryPutsAOnTheStopLine) {
  FourWaySpec spec;
  spec.rotation_rad = GetParam();
  const Fixture f(spec);
  const Movement m = make_movement(f.junctions[0], f.approach_heading(kPi / 2), f.exit_heading(kPi), {});
  const MovementGeometry g = movement_geometry(f.map, f.junctions[0], m, {});
  EXPECT_TRUE(g.on_stop_line);
  EXPECT_LT(geometry::distance(g.A, testing::to_map(spec, {1.75, -9.0})), 0.01);
  EXPECT_LT(geometry::distance(g.B, testing::to_map(spec, {0.0, -9.0})), 0.01);
  EXPECT_LT(geometry::distance(g.E, testing::to_map(spec, {-8.0, 1.75})), 0.01);
  EXPECT_LT(geometry::distance(g.D, testing::to_map(spec, {-8.0, 0.0})), 0.01);
  EXPECT_NEAR(geometry::wrap_angle(g.start_heading_rad - spec.rotation_rad - kPi / 2), 0.0, 1e-6);
  EXPECT_NEAR(geometry::wrap_angle(g.exit_heading_rad - spec.rotation_rad - kPi), 0.0, 1e-6);
}

INSTANTIATE_TEST_SUITE_P(Rotations, FourWay, ::testing::Values(0.0, 0.4, -2.5));

TEST(FourWayNoStopLines, AIsWhereTheLaneEntersTheJunction) {
  FourWaySpec spec;
  spec.stop_line_back_m = 0.0;
  spec.all_way_stop = false;
  const Fixture f(spec);
  ASSERT_EQ(f.junctions.size(), 1U);
  EXPECT_EQ(f.junctions[0].control, "");
  const Movement m = make_movement(f.junctions[0], f.approach_heading(kPi / 2), f.exit_heading(kPi), {});
  const MovementGeometry g = movement_geometry(f.map, f.junctions[0], m, {});
  EXPECT_FALSE(g.on_stop_line);
  EXPECT_LT(geometry::distance(g.A, testing::to_map(spec, {1.75, -8.0})), 0.01);
}

TEST(TJunction, ThreeApproachesAndTheTwoLeftTurnsThatExist) {
  FourWaySpec spec;
  spec.roads = {true, true, false, true};  // no north road
  spec.rotation_rad = -0.9;
  const Fixture f(spec);
  ASSERT_EQ(f.junctions.size(), 1U);
  EXPECT_EQ(f.junctions[0].approaches.size(), 3U);
  EXPECT_EQ(f.junctions[0].exits.size(), 3U);
  int left = 0;
  for (const auto& a : f.junctions[0].approaches) {
    for (const auto& e : f.junctions[0].exits) {
      const Movement m = make_movement(f.junctions[0], a.index, e.index, {});
      if (m.kind != TurnKind::kLeft) continue;
      ++left;
      const MovementGeometry g = movement_geometry(f.map, f.junctions[0], m, {});
      EXPECT_TRUE(g.on_stop_line) << m.name;
      // Every left turn of this symmetric layout starts 1.75 m right of the divider.
      EXPECT_NEAR(geometry::distance(g.A, g.B), 1.75, 0.01) << m.name;
      EXPECT_NEAR(geometry::distance(g.E, g.D), 1.75, 0.01) << m.name;
    }
  }
  // Northbound to west and westbound to south; eastbound would turn into the missing road.
  EXPECT_EQ(left, 2);
}

TEST(TwoLanesEachWay, GatesGroupIntoOneApproachAndTheTurnStartsInTheInnerLane) {
  FourWaySpec spec;
  spec.lanes = 2;
  spec.rotation_rad = 0.2;
  const Fixture f(spec);
  ASSERT_EQ(f.junctions.size(), 1U);
  ASSERT_EQ(f.junctions[0].approaches.size(), 4U);
  ASSERT_EQ(f.junctions[0].exits.size(), 4U);
  // Two straight lanes and the left turn.
  for (const auto& a : f.junctions[0].approaches) EXPECT_EQ(a.gates.size(), 3U);
  const Movement m = make_movement(f.junctions[0], f.approach_heading(kPi / 2), f.exit_heading(kPi), {});
  ASSERT_EQ(m.kind, TurnKind::kLeft);
  const MovementGeometry g = movement_geometry(f.map, f.junctions[0], m, {});
  EXPECT_LT(geometry::distance(g.A, testing::to_map(spec, {1.75, -9.0})), 0.01);
  EXPECT_LT(geometry::distance(g.B, testing::to_map(spec, {0.0, -9.0})), 0.01);
  EXPECT_LT(geometry::distance(g.E, testing::to_map(spec, {-8.0, 1.75})), 0.01);
  EXPECT_LT(geometry::distance(g.D, testing::to_map(spec, {-8.0, 0.0})), 0.01);
}

TEST(TwoLanesEachWay, LaneGeometriesGoStraightInEachLaneAndTurnFromTheLanesThatTurn) {
  FourWaySpec spec;
  spec.lanes = 2;
  spec.rotation_rad = 0.2;
  const Fixture f(spec);
  ASSERT_EQ(f.junctions.size(), 1U);
  const StopLineIndex stop_lines(f.map);
  const Movement straight = make_movement(f.junctions[0], f.approach_heading(kPi / 2), f.exit_heading(kPi / 2), {});
  ASSERT_EQ(straight.kind, TurnKind::kStraight);
  const std::vector<MovementGeometry> lanes = lane_geometries(f.map, f.junctions[0], straight, {}, stop_lines);
  ASSERT_EQ(lanes.size(), 2U);
  // One per lane, each on its stop line and leaving in the same lane: no diagonal across lanes.
  EXPECT_LT(geometry::distance(lanes[0].A, testing::to_map(spec, {1.75, -9.0})) +
                geometry::distance(lanes[1].A, testing::to_map(spec, {5.25, -9.0})),
            0.01);
  for (const MovementGeometry& g : lanes) {
    EXPECT_TRUE(g.on_stop_line);
    EXPECT_LT(std::abs(geometry::unit(g.start_heading_rad).cross(g.E - g.A)), 0.01);
  }
  // movement_geometry is the leftmost of them.
  EXPECT_LT(geometry::distance(movement_geometry(f.map, f.junctions[0], straight, {}).A, lanes[0].A), 1e-9);
  // The left turn exists from the inner lane only.
  const Movement left = make_movement(f.junctions[0], f.approach_heading(kPi / 2), f.exit_heading(kPi), {});
  const std::vector<MovementGeometry> turning = lane_geometries(f.map, f.junctions[0], left, {}, stop_lines);
  ASSERT_EQ(turning.size(), 1U);
  EXPECT_LT(geometry::distance(turning[0].A, lanes[0].A), 0.01);
}

TEST(LaneletGraph, SuccessorsShareBoundEnds) {
  const FourWaySpec spec;
  const LaneletMap map = parse_lanelet_map(testing::four_way_osm(spec), "fourway.osm");
  const LaneletGraph g = build_lanelet_graph(map, 0.3);
  // Lanelet 0 is the south inbound lane: it splits into straight, left and right.
  EXPECT_EQ(g.successors[0].size(), 3U);
  EXPECT_TRUE(g.predecessors[0].empty());
}

TEST(JunctionParams, ValidateNamesTheField) {
  JunctionParams p;
  p.approach_gap_m = -1.0;
  try {
    p.validate();
    FAIL();
  } catch (const InvalidInputError& e) {
    EXPECT_NE(std::string(e.what()).find("intersection.approach_gap_m"), std::string::npos);
  }
  p = {};
  p.left_turn_max_rad = 0.5;
  EXPECT_THROW(p.validate(), InvalidInputError);
}

// The piece search finds exactly the pairs that pairing every segment of every two lanelets
// finds (a property over random polylines: random walks that wander across each other, long
// enough to make many pieces, some pairs crossing only far from their starts).
TEST(CrossingLanelets, FindsWhatPairingEverySegmentFinds) {
  JunctionParams params;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::size_t crossings = 0;
  for (int trial = 0; trial < 40; ++trial) {
    LaneletMap map;
    map.lanelets.resize(6);
    for (Lanelet& l : map.lanelets) {
      geometry::Vec2 p{20.0 * unit(rng), 20.0 * unit(rng)};
      double heading = 3.2 * unit(rng);
      const int n = 2 + static_cast<int>(std::abs(unit(rng)) * 120.0);
      for (int i = 0; i < n; ++i) {
        l.centreline.push_back(p);
        heading += 0.3 * unit(rng);
        p = p + geometry::Vec2{std::cos(heading), std::sin(heading)} * 0.6;
      }
    }
    std::vector<std::pair<int, int>> brute;
    for (int a = 0; a < 6; ++a) {
      for (int b = a + 1; b < 6; ++b) {
        const auto& la = map.lanelets[static_cast<std::size_t>(a)].centreline;
        const auto& lb = map.lanelets[static_cast<std::size_t>(b)].centreline;
        bool cross = false;
        for (std::size_t i = 1; i < la.size() && !cross; ++i) {
          for (std::size_t j = 1; j < lb.size() && !cross; ++j) {
            if (!segment_crossing(la[i - 1], la[i], lb[j - 1], lb[j])) continue;
            const geometry::Vec2 r = (la[i] - la[i - 1]).normalized(), q = (lb[j] - lb[j - 1]).normalized();
            const double angle = std::abs(std::atan2(r.cross(q), r.dot(q)));
            cross = angle >= params.min_crossing_angle_rad && angle <= kPi - params.min_crossing_angle_rad;
          }
        }
        if (cross) brute.emplace_back(a, b);
      }
    }
    crossings += brute.size();
    EXPECT_EQ(crossing_lanelets(map, params), brute) << "trial " << trial;
  }
  EXPECT_GT(crossings, 40U);  // the draw does make crossings to find
}

TEST(SegmentCrossing, Basics) {
  EXPECT_NEAR(segment_crossing({0, 0}, {2, 0}, {1, -1}, {1, 1}).value(), 0.5, 1e-12);
  EXPECT_FALSE(segment_crossing({0, 0}, {2, 0}, {3, -1}, {3, 1}).has_value());
  EXPECT_FALSE(segment_crossing({0, 0}, {2, 0}, {0, 1}, {2, 1}).has_value());
}

}  // namespace
}  // namespace ctp::maps
