#include "ctp/interaction/intersection_map.h"

#include <gtest/gtest.h>

#include <numbers>

#include "ctp/common/error.h"
#include "ctp/interaction/test_fixtures.h"

namespace ctp::interaction {
namespace {

constexpr double kPi = std::numbers::pi;
using testing::FourWaySpec;

struct Fixture {
  FourWaySpec spec;
  LaneletMap map;
  std::vector<Intersection> ixs;
  explicit Fixture(FourWaySpec s) : spec(s), map(parse_lanelet_map(testing::four_way_osm(s), "fourway.osm")) {
    ixs = find_intersections(map);
  }
  int approach_heading(double local_heading) const {
    for (const auto& a : ixs[0].approaches) {
      if (std::abs(geom::wrap_angle(a.heading_rad - local_heading - spec.rotation_rad)) < 0.1) return a.index;
    }
    return -1;
  }
  int exit_heading(double local_heading) const {
    for (const auto& e : ixs[0].exits) {
      if (std::abs(geom::wrap_angle(e.heading_rad - local_heading - spec.rotation_rad)) < 0.1) return e.index;
    }
    return -1;
  }
};

class FourWay : public ::testing::TestWithParam<double> {};

TEST_P(FourWay, FindsOneIntersectionWithFourApproachesAndExits) {
  FourWaySpec spec;
  spec.rotation_rad = GetParam();
  const Fixture f(spec);
  ASSERT_EQ(f.ixs.size(), 1U);
  const Intersection& ix = f.ixs[0];
  // Straight and left-turn lanelets cross others; right turns only merge, so they stay outside.
  EXPECT_EQ(ix.area.size(), 8U);
  ASSERT_EQ(ix.approaches.size(), 4U);
  ASSERT_EQ(ix.exits.size(), 4U);
  EXPECT_EQ(ix.control, "all_way_stop");
  for (const auto& a : ix.approaches) EXPECT_EQ(a.gates.size(), 2U);  // straight + left share the gate
  const int north = f.approach_heading(kPi / 2);
  const int west = f.exit_heading(kPi);
  ASSERT_GE(north, 0);
  ASSERT_GE(west, 0);
  const Movement m = make_movement(ix, north, west, {});
  EXPECT_EQ(m.kind, TurnKind::kLeft);
  EXPECT_NEAR(m.turn_angle_rad, kPi / 2, 1e-6);
  if (spec.rotation_rad == 0.0) {
    EXPECT_EQ(m.name, "N>W");
  }
  EXPECT_EQ(make_movement(ix, north, f.exit_heading(kPi / 2), {}).kind, TurnKind::kStraight);
  EXPECT_EQ(make_movement(ix, north, f.exit_heading(0.0), {}).kind, TurnKind::kRight);
  EXPECT_EQ(make_movement(ix, north, f.exit_heading(-kPi / 2), {}).kind, TurnKind::kUTurn);
}

TEST_P(FourWay, ClassifiesTracksByTheGatesTheyCross) {
  FourWaySpec spec;
  spec.rotation_rad = GetParam();
  const Fixture f(spec);
  const auto left = find_passage(testing::left_turn_track(spec, {}, 1), f.ixs[0], {});
  ASSERT_TRUE(left.has_value());
  EXPECT_EQ(left->approach, f.approach_heading(kPi / 2));
  EXPECT_EQ(left->exit, f.exit_heading(kPi));
  EXPECT_LT(left->entry_sample, left->exit_sample);
  const auto straight = find_passage(testing::straight_track(spec, 5.0, 2), f.ixs[0], {});
  ASSERT_TRUE(straight.has_value());
  EXPECT_EQ(make_movement(f.ixs[0], straight->approach, straight->exit, {}).kind, TurnKind::kStraight);
  // A track that stops before the intersection has no passage.
  Track stub = testing::straight_track(spec, 5.0, 3);
  stub.samples.resize(20);
  EXPECT_FALSE(find_passage(stub, f.ixs[0], {}).has_value());
  // Driving the wrong way through the gates is not a passage into the intersection from there.
  Track reversed = testing::straight_track(spec, 5.0, 4);
  std::reverse(reversed.samples.begin(), reversed.samples.end());
  const auto rev = find_passage(reversed, f.ixs[0], {});
  if (rev) {
    EXPECT_NE(rev->approach, f.approach_heading(kPi / 2));
  }
}

TEST_P(FourWay, MovementGeometryPutsAOnTheStopLine) {
  FourWaySpec spec;
  spec.rotation_rad = GetParam();
  const Fixture f(spec);
  const Movement m = make_movement(f.ixs[0], f.approach_heading(kPi / 2), f.exit_heading(kPi), {});
  const MovementGeometry g = movement_geometry(f.map, f.ixs[0], m, {});
  EXPECT_TRUE(g.on_stop_line);
  EXPECT_LT(geom::distance(g.A, testing::to_map(spec, {1.75, -9.0})), 0.01);
  EXPECT_LT(geom::distance(g.B, testing::to_map(spec, {0.0, -9.0})), 0.01);
  EXPECT_LT(geom::distance(g.E, testing::to_map(spec, {-8.0, 1.75})), 0.01);
  EXPECT_LT(geom::distance(g.D, testing::to_map(spec, {-8.0, 0.0})), 0.01);
  EXPECT_NEAR(geom::wrap_angle(g.start_heading_rad - spec.rotation_rad - kPi / 2), 0.0, 1e-6);
  EXPECT_NEAR(geom::wrap_angle(g.exit_heading_rad - spec.rotation_rad - kPi), 0.0, 1e-6);
}

INSTANTIATE_TEST_SUITE_P(Rotations, FourWay, ::testing::Values(0.0, 0.4, -2.5));

TEST(FourWayNoStopLines, AIsWhereTheLaneEntersTheIntersection) {
  FourWaySpec spec;
  spec.stop_line_back_m = 0.0;
  spec.all_way_stop = false;
  const Fixture f(spec);
  ASSERT_EQ(f.ixs.size(), 1U);
  EXPECT_EQ(f.ixs[0].control, "");
  const Movement m = make_movement(f.ixs[0], f.approach_heading(kPi / 2), f.exit_heading(kPi), {});
  const MovementGeometry g = movement_geometry(f.map, f.ixs[0], m, {});
  EXPECT_FALSE(g.on_stop_line);
  EXPECT_LT(geom::distance(g.A, testing::to_map(spec, {1.75, -8.0})), 0.01);
}

TEST(TJunction, ThreeApproachesAndTheTwoLeftTurnsThatExist) {
  FourWaySpec spec;
  spec.roads = {true, true, false, true};  // no north road
  spec.rotation_rad = -0.9;
  const Fixture f(spec);
  ASSERT_EQ(f.ixs.size(), 1U);
  EXPECT_EQ(f.ixs[0].approaches.size(), 3U);
  EXPECT_EQ(f.ixs[0].exits.size(), 3U);
  int left = 0;
  for (const auto& a : f.ixs[0].approaches) {
    for (const auto& e : f.ixs[0].exits) {
      const Movement m = make_movement(f.ixs[0], a.index, e.index, {});
      if (m.kind != TurnKind::kLeft) continue;
      ++left;
      const MovementGeometry g = movement_geometry(f.map, f.ixs[0], m, {});
      EXPECT_TRUE(g.on_stop_line) << m.name;
      // Every left turn of this symmetric layout starts 1.75 m right of the divider.
      EXPECT_NEAR(geom::distance(g.A, g.B), 1.75, 0.01) << m.name;
      EXPECT_NEAR(geom::distance(g.E, g.D), 1.75, 0.01) << m.name;
    }
  }
  // Northbound to west and westbound to south; eastbound would turn into the missing road.
  EXPECT_EQ(left, 2);
  const auto p = find_passage(testing::left_turn_track(spec, {}, 1), f.ixs[0], {});
  ASSERT_TRUE(p.has_value());
  EXPECT_EQ(make_movement(f.ixs[0], p->approach, p->exit, {}).kind, TurnKind::kLeft);
}

TEST(TwoLanesEachWay, GatesGroupIntoOneApproachAndTheTurnStartsInTheInnerLane) {
  FourWaySpec spec;
  spec.lanes = 2;
  spec.rotation_rad = 0.2;
  const Fixture f(spec);
  ASSERT_EQ(f.ixs.size(), 1U);
  ASSERT_EQ(f.ixs[0].approaches.size(), 4U);
  ASSERT_EQ(f.ixs[0].exits.size(), 4U);
  for (const auto& a : f.ixs[0].approaches) EXPECT_EQ(a.gates.size(), 3U);  // two straight lanes and the left turn
  const Movement m = make_movement(f.ixs[0], f.approach_heading(kPi / 2), f.exit_heading(kPi), {});
  ASSERT_EQ(m.kind, TurnKind::kLeft);
  const MovementGeometry g = movement_geometry(f.map, f.ixs[0], m, {});
  EXPECT_LT(geom::distance(g.A, testing::to_map(spec, {1.75, -9.0})), 0.01);
  EXPECT_LT(geom::distance(g.B, testing::to_map(spec, {0.0, -9.0})), 0.01);
  EXPECT_LT(geom::distance(g.E, testing::to_map(spec, {-8.0, 1.75})), 0.01);
  EXPECT_LT(geom::distance(g.D, testing::to_map(spec, {-8.0, 0.0})), 0.01);
  // A straight track in the outer lane and a left turn from the inner one.
  const auto s = find_passage(testing::straight_track(spec, 5.0, 1, 1), f.ixs[0], {});
  ASSERT_TRUE(s.has_value());
  EXPECT_EQ(make_movement(f.ixs[0], s->approach, s->exit, {}).kind, TurnKind::kStraight);
  const auto l = find_passage(testing::left_turn_track(spec, {}, 2), f.ixs[0], {});
  ASSERT_TRUE(l.has_value());
  EXPECT_EQ(l->approach, m.approach);
  EXPECT_EQ(l->exit, m.exit);
}

TEST(LaneletGraph, SuccessorsShareBoundEnds) {
  const FourWaySpec spec;
  const LaneletMap map = parse_lanelet_map(testing::four_way_osm(spec), "fourway.osm");
  const LaneletGraph g = build_lanelet_graph(map, 0.3);
  // Lanelet 0 is the south inbound lane: it splits into straight, left and right.
  EXPECT_EQ(g.successors[0].size(), 3U);
  EXPECT_TRUE(g.predecessors[0].empty());
}

TEST(IntersectionParams, ValidateNamesTheField) {
  IntersectionParams p;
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

TEST(SegmentCrossing, Basics) {
  EXPECT_NEAR(segment_crossing({0, 0}, {2, 0}, {1, -1}, {1, 1}).value(), 0.5, 1e-12);
  EXPECT_FALSE(segment_crossing({0, 0}, {2, 0}, {3, -1}, {3, 1}).has_value());
  EXPECT_FALSE(segment_crossing({0, 0}, {2, 0}, {0, 1}, {2, 1}).has_value());
}

}  // namespace
}  // namespace ctp::interaction
