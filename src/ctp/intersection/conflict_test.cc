#include "ctp/intersection/conflict.h"

#include <gtest/gtest.h>

#include <numbers>

#include "ctp/intersection/intersection.h"

namespace ctp::intersection {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(Conflict, PerpendicularCrossingGivesOneRegionOfTwiceTheThreshold) {
  const geometry::Path a = geometry::PathBuilder({{0.0, -10.0}, kPi / 2}).line(20.0).build();   // x = 0, north
  const geometry::Path b = geometry::PathBuilder({{-10.0, 3.0}, 0.0}).line(20.0).build();       // y = 3, east
  const auto regions = conflict_regions(a, b, 2.0);
  ASSERT_EQ(regions.size(), 1U);
  EXPECT_NEAR(regions[0].ego_s.begin_m, 11.0, 1e-3);
  EXPECT_NEAR(regions[0].ego_s.end_m, 15.0, 1e-3);
  EXPECT_NEAR(regions[0].other_s.begin_m, 8.0, 1e-3);
  EXPECT_NEAR(regions[0].other_s.end_m, 12.0, 1e-3);
  EXPECT_NEAR(regions[0].min_distance_m, 0.0, 1e-9);
}

TEST(Conflict, ParallelLanesFartherThanTheThresholdDoNotConflict) {
  const geometry::Path a = geometry::PathBuilder({{0.0, 0.0}, 0.0}).line(20.0).build();
  const geometry::Path b = geometry::PathBuilder({{0.0, 3.5}, 0.0}).line(20.0).build();
  EXPECT_TRUE(conflict_regions(a, b, 3.2).empty());
  EXPECT_EQ(conflict_regions(a, b, 3.6).size(), 1U);
}

TEST(Conflict, EgoPathsCrossOncomingStraightButNotOncomingRight) {
  const Intersection x{IntersectionSpec{}};
  const TurnPaths tp = x.ego_paths();
  const auto routes = x.routes();
  auto route = [&](const std::string& name) {
    for (const Route& r : routes) {
      if (r.name == name) return r.path;
    }
    throw std::runtime_error("no route " + name);
  };
  const geometry::Path straight = route("oncoming_north_straight");
  const geometry::Path right = route("oncoming_north_right");
  for (const geometry::Path& p : tp.candidates) {
    const auto cs = conflict_regions(p, straight, 3.2);
    ASSERT_EQ(cs.size(), 1U);
    // Inside the region the ego is closer than 3.2 m to the oncoming lane (x = -1.75), outside it is not.
    const SInterval e = cs[0].ego_s;
    for (double t = e.begin_m + 1e-3; t < e.end_m; t += 0.05) {
      EXPECT_LT(straight.project_within(p.point_at(t)).distance_m, 3.2);
    }
    EXPECT_GE(straight.project_within(p.point_at(e.begin_m - 1e-3)).distance_m, 3.2 - 1e-6);
    EXPECT_GE(straight.project_within(p.point_at(e.end_m + 1e-3)).distance_m, 3.2 - 1e-6);
    EXPECT_NEAR(cs[0].min_distance_m, 0.0, 0.05);  // the paths cross (sampled at 0.05 m)
    // The oncoming right turn goes to the outer westbound lane, 3.5 m from the ego's target lane.
    EXPECT_TRUE(conflict_regions(p, right, 3.2).empty());
  }
}

}  // namespace
}  // namespace ctp::intersection
