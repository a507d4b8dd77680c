#include "ctp/leftturn/intention_filter.h"

#include <gtest/gtest.h>

namespace ctp::leftturn {
namespace {

TEST(IntentionFilter, StaysAtThePriorWhileApproachingThenResolves) {
  const intersection::Intersection x{intersection::IntersectionSpec{}};
  scene::Scene scene(x, scene::PathFamily::ctp);
  const int i = scene.add_vehicle(intersection::Arm::north, 0);
  for (int truth = 0; truth < scene::kNumIntentions; ++truth) {
    IntentionFilter f;
    const geometry::Path& route = scene.other(i).routes[static_cast<std::size_t>(truth)];
    double s = -30.0;
    const double v = 8.0;
    f.add(scene, i, route.point_at(s), v, {1.0, 1.0, 1.0});
    while (s + v * 0.5 < 0.0) {
      s += v * 0.5;
      f.update(scene, i, route.point_at(s), v, 0.5);
      for (double p : f.track(i).p) EXPECT_NEAR(p, 1.0 / 3.0, 0.02) << "before the stop line";
    }
    for (int k = 0; k < 4; ++k) {
      s += v * 0.5;
      f.update(scene, i, route.point_at(s), v, 0.5);
    }
    EXPECT_GT(f.track(i).p[static_cast<std::size_t>(truth)], 0.95) << "truth " << truth;
    EXPECT_NEAR(f.track(i).s_m[static_cast<std::size_t>(truth)], s, 0.05);
  }
}

TEST(IntentionFilter, FollowsAChangeOfMind) {
  const intersection::Intersection x{intersection::IntersectionSpec{}};
  scene::Scene scene(x, scene::PathFamily::ctp);
  const int i = scene.add_vehicle(intersection::Arm::north, 0);
  IntentionFilter f;
  f.add(scene, i, scene.other(i).routes[2].point_at(-20.0), 6.0, {0.05, 0.05, 0.9});  // confident: right
  double s = -20.0;
  const geometry::Path& straight = scene.other(i).routes[1];
  for (int k = 0; k < 12; ++k) {
    s += 3.0;
    f.update(scene, i, straight.point_at(s), 6.0, 0.5);
  }
  EXPECT_GT(f.track(i).p[1], 0.9);
}

}  // namespace
}  // namespace ctp::leftturn
