#include "ctp/scene/scene.h"

#include <gtest/gtest.h>

#include <algorithm>

namespace ctp::scene {
namespace {

// The conflict regions of two vehicles, region by region: same count, same ego and other spans.
void expect_same_conflicts(const OtherVehicle& a, const OtherVehicle& b) {
  ASSERT_EQ(a.conflicts.size(), b.conflicts.size());
  for (std::size_t p = 0; p < b.conflicts.size(); ++p) {
    for (std::size_t k = 0; k < static_cast<std::size_t>(kNumIntentions); ++k) {
      ASSERT_EQ(a.conflicts[p][k].size(), b.conflicts[p][k].size());
      for (std::size_t r = 0; r < b.conflicts[p][k].size(); ++r) {
        EXPECT_EQ(a.conflicts[p][k][r].ego_s.begin_m, b.conflicts[p][k][r].ego_s.begin_m);
        EXPECT_EQ(a.conflicts[p][k][r].ego_s.end_m, b.conflicts[p][k][r].ego_s.end_m);
        EXPECT_EQ(a.conflicts[p][k][r].other_s.begin_m, b.conflicts[p][k][r].other_s.begin_m);
        EXPECT_EQ(a.conflicts[p][k][r].other_s.end_m, b.conflicts[p][k][r].other_s.end_m);
      }
    }
  }
}

TEST(Scene, AVehicleOnAKnownLaneReusesItsGeometry) {
  const intersection::Intersection x{intersection::IntersectionSpec{}};
  Scene a(x, PathFamily::ctp);
  a.add_vehicle(intersection::Arm::north, 0);
  a.set_appearance(0, 3, -20.0, 7.0, {0.2, 0.5, 0.3});
  const int second = a.add_vehicle(intersection::Arm::north, 0);  // copied from the first
  Scene b(x, PathFamily::ctp);
  b.add_vehicle(intersection::Arm::north, 0);                     // computed afresh
  const OtherVehicle& copied = a.other(second);
  const OtherVehicle& fresh = b.other(0);
  EXPECT_EQ(copied.appear_step, 0);                     // its own appearance, not the first's
  EXPECT_EQ(copied.prior, fresh.prior);
  expect_same_conflicts(copied, fresh);
  for (std::size_t k = 0; k < static_cast<std::size_t>(kNumIntentions); ++k) {
    EXPECT_EQ(copied.routes[k].length_m(), fresh.routes[k].length_m());
  }
  // A different size is computed, not copied.
  const int big = a.add_vehicle(intersection::Arm::north, 0, VehicleSize{12.0, 2.5});
  EXPECT_NE(a.other(big).conflicts[0][1].front().ego_s.begin_m, fresh.conflicts[0][1].front().ego_s.begin_m);
}

TEST(Scene, PrecomputedLanesGiveTheSameGeometry) {
  const intersection::Intersection x{intersection::IntersectionSpec{}};
  Scene a(x, PathFamily::ctp);
  EXPECT_EQ(a.precompute_lanes(), 6);  // three other arms, two inbound lanes each
  EXPECT_EQ(a.precompute_lanes(), 0);  // already known
  Scene b(x, PathFamily::ctp);
  for (intersection::Arm arm : {intersection::Arm::north, intersection::Arm::east, intersection::Arm::west}) {
    for (int lane : {0, 1}) {
      const OtherVehicle& pa = a.other(a.add_vehicle(arm, lane));
      const OtherVehicle& pb = b.other(b.add_vehicle(arm, lane));
      expect_same_conflicts(pa, pb);
      if (a.num_others() == kMaxOthers) break;
    }
  }
}

// The paper's baseline: the baseline's path and regions, each region reaching back to where the
// ego's front is on its stop line (it may not enter the intersection while a crossed route is threatened).
TEST(Scene, TheStopLineBaselineWaitsWithItsFrontOnTheLine) {
  const intersection::Intersection x{intersection::IntersectionSpec{}};
  Scene base(x, PathFamily::baseline), line(x, PathFamily::stop_line);
  ASSERT_EQ(line.num_paths(), 1);
  EXPECT_EQ(line.ego_path(0).goal_s_m, base.ego_path(0).goal_s_m);
  int regions = 0;
  for (intersection::Arm arm : {intersection::Arm::north, intersection::Arm::east, intersection::Arm::west}) {
    const OtherVehicle& a = base.other(base.add_vehicle(arm, 0));
    const OtherVehicle& b = line.other(line.add_vehicle(arm, 0));
    for (std::size_t k = 0; k < static_cast<std::size_t>(kNumIntentions); ++k) {
      ASSERT_EQ(a.conflicts[0][k].size(), b.conflicts[0][k].size());
      for (std::size_t r = 0; r < a.conflicts[0][k].size(); ++r) {
        const intersection::ConflictRegion &ca = a.conflicts[0][k][r], &cb = b.conflicts[0][k][r];
        EXPECT_EQ(cb.ego_s.begin_m, std::min(ca.ego_s.begin_m, -0.5 * line.ego_size().length_m));
        EXPECT_EQ(cb.ego_s.end_m, ca.ego_s.end_m);
        EXPECT_EQ(cb.other_s.begin_m, ca.other_s.begin_m);
        EXPECT_EQ(cb.other_s.end_m, ca.other_s.end_m);
        ++regions;
      }
    }
  }
  EXPECT_GT(regions, 0);
}

TEST(Scene, MarchingFrameIsTheApproachFrame) {
  const intersection::Intersection x{intersection::IntersectionSpec{}};
  const Scene scene(x, PathFamily::ctp);
  const geometry::Vec2 a = scene.marching_xy(scene.turn().zone.A);
  EXPECT_NEAR(a.x, 0.0, 1e-12);
  EXPECT_NEAR(a.y, 0.0, 1e-12);
  const geometry::Vec2 goal = scene.marching_xy(scene.turn().goal);
  EXPECT_NEAR(goal.y, 12.75, 1e-9);
  EXPECT_LT(goal.x, -20.0);  // the turn goes towards -x
  intersection::IntersectionSpec lhs;
  lhs.traffic = intersection::TrafficSide::left;
  const intersection::Intersection lx{lhs};
  const scene::Scene ls(lx, scene::PathFamily::ctp);
  const geometry::Vec2 lgoal = ls.marching_xy(ls.turn().goal);
  EXPECT_NEAR(lgoal.x, goal.x, 1e-9);  // mirrored traffic: the same marching coordinates
  EXPECT_NEAR(lgoal.y, goal.y, 1e-9);
}

}  // namespace
}  // namespace ctp::scene
