#include "ctp/interaction/passage.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <numbers>

#include "ctp/interaction/test_fixtures.h"

namespace ctp::interaction {
namespace {

constexpr double kPi = std::numbers::pi;
using maps::testing::FourWaySpec;
using maps::TurnKind;

struct Fixture {
  FourWaySpec spec;
  maps::LaneletMap map;
  std::vector<maps::Junction> junctions;
  explicit Fixture(FourWaySpec s)
      : spec(s), map(maps::parse_lanelet_map(maps::testing::four_way_osm(s), "fourway.osm")) {
    junctions = maps::find_junctions(map);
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
  TurnKind kind(const TrackPassage& p) const { return maps::make_movement(junctions[0], p.approach, p.exit, {}).kind; }
};

class FourWay : public ::testing::TestWithParam<double> {};

TEST_P(FourWay, ClassifiesTracksByTheGatesTheyCross) {
  FourWaySpec spec;
  spec.rotation_rad = GetParam();
  const Fixture f(spec);
  ASSERT_EQ(f.junctions.size(), 1U);
  const auto left = find_passage(testing::left_turn_track(spec, {}, 1), f.junctions[0], {});
  ASSERT_TRUE(left.has_value());
  EXPECT_EQ(left->approach, f.approach_heading(kPi / 2));
  EXPECT_EQ(left->exit, f.exit_heading(kPi));
  EXPECT_LT(left->entry_sample, left->exit_sample);
  const auto straight = find_passage(testing::straight_track(spec, 5.0, 2), f.junctions[0], {});
  ASSERT_TRUE(straight.has_value());
  EXPECT_EQ(f.kind(*straight), TurnKind::kStraight);
  // A track that stops before the junction has no passage.
  Track stub = testing::straight_track(spec, 5.0, 3);
  stub.samples.resize(20);
  EXPECT_FALSE(find_passage(stub, f.junctions[0], {}).has_value());
  // Driving the wrong way through the gates is not a passage into the junction from there.
  Track reversed = testing::straight_track(spec, 5.0, 4);
  std::reverse(reversed.samples.begin(), reversed.samples.end());
  const auto rev = find_passage(reversed, f.junctions[0], {});
  if (rev) {
    EXPECT_NE(rev->approach, f.approach_heading(kPi / 2));
  }
}

TEST_P(FourWay, EveryTrackSampleLiesInALanelet) {
  FourWaySpec spec;
  spec.rotation_rad = GetParam();
  const Fixture f(spec);
  for (const Track& t : {testing::straight_track(spec, 5.0, 1), testing::left_turn_track(spec, {}, 2)}) {
    for (const auto& s : t.samples) EXPECT_GE(f.map.find_lanelet(s.position), 0) << s.position.x << "," << s.position.y;
  }
}

INSTANTIATE_TEST_SUITE_P(Rotations, FourWay, ::testing::Values(0.0, 0.4, -2.5));

TEST(TJunction, TheLeftTurnTrackMakesALeftTurn) {
  FourWaySpec spec;
  spec.roads = {true, true, false, true};  // no north road
  spec.rotation_rad = -0.9;
  const Fixture f(spec);
  ASSERT_EQ(f.junctions.size(), 1U);
  const auto p = find_passage(testing::left_turn_track(spec, {}, 1), f.junctions[0], {});
  ASSERT_TRUE(p.has_value());
  EXPECT_EQ(f.kind(*p), TurnKind::kLeft);
}

TEST(TwoLanesEachWay, AStraightTrackInTheOuterLaneAndALeftTurnFromTheInnerOne) {
  FourWaySpec spec;
  spec.lanes = 2;
  spec.rotation_rad = 0.2;
  const Fixture f(spec);
  ASSERT_EQ(f.junctions.size(), 1U);
  const auto s = find_passage(testing::straight_track(spec, 5.0, 1, 1), f.junctions[0], {});
  ASSERT_TRUE(s.has_value());
  EXPECT_EQ(f.kind(*s), TurnKind::kStraight);
  const auto l = find_passage(testing::left_turn_track(spec, {}, 2), f.junctions[0], {});
  ASSERT_TRUE(l.has_value());
  EXPECT_EQ(l->approach, f.approach_heading(kPi / 2));
  EXPECT_EQ(l->exit, f.exit_heading(kPi));
}

}  // namespace
}  // namespace ctp::interaction
