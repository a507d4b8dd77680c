#include "ctp/sim/world.h"

#include <gtest/gtest.h>

#include "ctp/common/error.h"

namespace ctp::sim {
namespace {

TEST(World, ConstantSpeedVehicleAndEgoKinematics) {
  const ix::Intersection x{ix::IntersectionSpec{}};
  OncomingSpec o;
  o.distance_m = 30.0;
  o.speed_mps = 8.0;
  World w(x, lt::PathFamily::ctp, {20.0, 5.0, {}}, {o}, WorldParams{}, 1);
  w.advance(1.0, false, -1, 1.0);
  EXPECT_NEAR(w.ego_s_m(), -20.0 + 5.0 + 0.5, 1e-9);
  EXPECT_NEAR(w.ego_v_mps(), 6.0, 1e-9);
  EXPECT_NEAR(w.vehicles()[0].s_m, -22.0, 1e-9);
  EXPECT_EQ(w.outcome(), Outcome::running);
  EXPECT_EQ(w.ego_path(), -1);
}

// Braking to a standstill inside a physics step ends exactly where v^2 / (2 b) says, as in the
// planner's model (the trapezoid rule overshot by about a millimetre, enough to put an ego that
// the model stopped at a conflict region's edge past it).
TEST(World, BrakingToAStandstillStopsWhereTheModelSays) {
  const ix::Intersection x{ix::IntersectionSpec{}};
  for (double v0 : {0.281, 0.9, 1.37, 2.0}) {
    for (double a : {-4.0, -3.0, -1.5}) {
      World w(x, lt::PathFamily::ctp, {20.0, v0, {}}, {}, WorldParams{}, 1);
      w.advance(a, false, -1, 0.5);
      const double t_stop = v0 / -a;
      const double expected = t_stop <= 0.5 ? v0 * v0 / (-2.0 * a) : v0 * 0.5 + 0.5 * a * 0.25;
      EXPECT_NEAR(w.ego_s_m(), -20.0 + expected, 1e-12) << v0 << " " << a;
      EXPECT_GE(w.ego_v_mps(), 0.0);
    }
  }
}

TEST(World, SlowToTurnBrakesBeforeItsArc) {
  const ix::Intersection x{ix::IntersectionSpec{}};
  OncomingSpec o;
  o.intention = ix::Intention::right;
  o.behaviour = Behaviour::slow_to_turn;
  o.distance_m = 20.0;
  o.speed_mps = 10.0;
  World w(x, lt::PathFamily::ctp, {40.0, 0.0, {}}, {o}, WorldParams{}, 1);
  double min_v = 1e9;
  for (int k = 0; k < 20; ++k) {
    w.advance(0.0, false, -1, 0.5);
    min_v = std::min(min_v, w.vehicles()[0].v_mps);
  }
  EXPECT_LT(min_v, 6.0);                        // sqrt(2.5 * 9.25) = 4.8 m/s on the arc
  EXPECT_GT(w.vehicles()[0].v_mps, min_v + 1.0);  // and speeds up again after it
}

TEST(World, CollisionIsAnOverlapAndEndsTheEpisode) {
  const ix::Intersection x{ix::IntersectionSpec{}};
  // The ego parked on ctp1 across the oncoming lane; a straight-going vehicle runs into it.
  OncomingSpec o;
  o.distance_m = 45.0;
  o.speed_mps = 10.0;
  World w(x, lt::PathFamily::ctp, {0.0, 0.0, {}}, {o}, WorldParams{}, 1);
  w.advance(1.0, true, 0, 4.0);   // drive onto the arc...
  w.advance(-4.0, false, 0, 1.0);  // ...and stop in the oncoming lane (s = 10 m)
  EXPECT_NEAR(w.ego_s_m(), 10.0, 0.05);
  for (int k = 0; k < 20 && w.outcome() == Outcome::running; ++k) w.advance(-4.0, false, 0, 0.5);
  EXPECT_EQ(w.outcome(), Outcome::collision);
  EXPECT_DOUBLE_EQ(w.min_distance_m(), 0.0);
  EXPECT_TRUE(w.came_too_close());
}

TEST(World, LateVehicleIsInvisibleUntilItAppears) {
  const ix::Intersection x{ix::IntersectionSpec{}};
  OncomingSpec o;
  o.appear_s = 2.0;
  World w(x, lt::PathFamily::ctp, {20.0, 5.0, {}}, {o}, WorldParams{}, 1);
  EXPECT_TRUE(w.perceive().others.empty());
  w.advance(0.0, false, -1, 2.0);
  EXPECT_EQ(w.perceive().others.size(), 1U);
  EXPECT_NEAR(w.vehicles()[0].s_m, -30.0, 1e-9);  // it appears where it was specified
}

TEST(World, BadSpecsAreErrors) {
  const ix::Intersection x{ix::IntersectionSpec{}};
  OncomingSpec o;
  o.approach = ix::Arm::south;
  EXPECT_THROW(World(x, lt::PathFamily::ctp, {}, {o}, WorldParams{}, 1), InvalidInputError);
  o = {};
  o.lane = 5;
  EXPECT_THROW(World(x, lt::PathFamily::ctp, {}, {o}, WorldParams{}, 1), InvalidInputError);
  o = {};
  o.speed_mps = -1;
  EXPECT_THROW(World(x, lt::PathFamily::ctp, {}, {o}, WorldParams{}, 1), InvalidInputError);
}

}  // namespace
}  // namespace ctp::sim
