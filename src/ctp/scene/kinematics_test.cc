#include "ctp/scene/kinematics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace ctp::scene {
namespace {

TEST(Kinematics, WithoutAJerkLimitTheMotionIsConstantAcceleration) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> v(0.0, 15.0), a(-8.0, 4.0), tau(0.01, 3.0);
  for (int k = 0; k < 2000; ++k) {
    const double v0 = v(rng), cmd = a(rng), t = tau(rng);
    const LonMotion m = ramp_motion({v0, 0.0}, cmd, kNoJerkLimit, t, 14.0);
    // Bit for bit: the paper's profile reproduces the constant-acceleration planner exactly.
    EXPECT_EQ(m.ds_m, travel(std::min(v0, 14.0), cmd, t, 14.0)) << v0 << " " << cmd << " " << t;
    EXPECT_EQ(m.end.v_mps, speed_after(std::min(v0, 14.0), cmd, t, 14.0));
    // A jerk of 0 is "no limit" too (the paper's profile), whatever acceleration it starts from.
    const LonMotion z = ramp_motion({v0, a(rng)}, cmd, 0.0, t, 14.0);
    EXPECT_NEAR(z.ds_m, m.ds_m, 1e-9) << v0 << " " << cmd << " " << t;
    EXPECT_NEAR(z.end.v_mps, m.end.v_mps, 1e-9);
  }
}

// The flow composes: one interval equals the same interval cut in two, whatever the cut (the
// model predicts a step at once; the world integrates it in physics steps).
TEST(Kinematics, ConsecutiveIntervalsCompose) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> v(0.0, 12.0), a(-6.0, 3.0), cut(0.0, 1.0);
  for (int k = 0; k < 3000; ++k) {
    const LonState s{v(rng), a(rng)};
    const double cmd = a(rng), jerk = 4.0, tau = 0.5, t1 = tau * cut(rng);
    const LonMotion whole = ramp_motion(s, cmd, jerk, tau, 14.0);
    const LonMotion first = ramp_motion(s, cmd, jerk, t1, 14.0);
    const LonMotion second = ramp_motion(first.end, cmd, jerk, tau - t1, 14.0);
    EXPECT_NEAR(whole.ds_m, first.ds_m + second.ds_m, 1e-9);
    EXPECT_NEAR(whole.end.v_mps, second.end.v_mps, 1e-9);
    EXPECT_NEAR(whole.end.a_mps2, second.end.a_mps2, 1e-9);
  }
}

TEST(Kinematics, TheAccelerationMovesAtTheJerkLimitAndTheSpeedStaysInRange) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> v(0.0, 14.0), a(-8.0, 4.0);
  for (int k = 0; k < 2000; ++k) {
    const LonState s{v(rng), a(rng)};
    const double cmd = a(rng);
    const LonMotion m = ramp_motion(s, cmd, 4.0, 0.1, 14.0);
    // 4 m/s^3 over 0.1 s, unless it stopped (its brakes then hold it at no acceleration): from 2
    // m/s and more it cannot in 0.1 s, nor reach the cap from 12.
    if (s.v_mps >= 2.0 && s.v_mps <= 12.0) {
      EXPECT_LE(std::abs(m.end.a_mps2 - s.a_mps2), 0.4 + 1e-12);
    }
    EXPECT_GE(m.end.v_mps, 0.0);
    EXPECT_LE(m.end.v_mps, 14.0);
    EXPECT_GE(m.ds_m, 0.0);  // never backwards
  }
  // From rest, a command of +2 builds up: the distance is j t^3 / 6 until it reaches 2 (0.5 s).
  EXPECT_NEAR(ramp_motion({0.0, 0.0}, 2.0, 4.0, 0.4, 14.0).ds_m, 4.0 * 0.4 * 0.4 * 0.4 / 6.0, 1e-12);
  // Braking at a standstill does not move the vehicle, whose brakes hold it at no acceleration;
  // a positive command moves it off from 0 at once.
  EXPECT_EQ(ramp_motion({0.0, -3.0}, -3.0, 4.0, 1.0, 14.0).ds_m, 0.0);
  EXPECT_EQ(ramp_motion({0.0, -3.0}, -3.0, 4.0, 1.0, 14.0).end, (LonState{0.0, 0.0}));
  const LonMotion restart = ramp_motion({0.0, -2.0}, 2.0, 4.0, 0.5, 14.0);
  EXPECT_NEAR(restart.ds_m, 4.0 * 0.5 * 0.5 * 0.5 / 6.0, 1e-12);
  // A vehicle braking to a stop inside the interval ends it stopped, at no acceleration; its
  // braking eases off before (from 1 m/s at -3 m/s^2 it is already fading: v = 1 - 3t + 2t^2
  // reaches 0 at t = 0.5 s).
  const LonMotion stop = ramp_motion({1.0, -3.0}, -3.0, 4.0, 1.0, 14.0);
  EXPECT_NEAR(stop.ds_m, 0.5 - 1.5 * 0.25 + 4.0 * 0.125 / 6.0, 1e-12);
  EXPECT_EQ(stop.end, (LonState{0.0, 0.0}));
  // From enough speed the braking fades out completely: speed and acceleration reach 0 together.
  const LonMotion soft = ramp_motion({2.0, -4.0}, -4.0, 4.0, 3.0, 14.0);
  EXPECT_NEAR(soft.ds_m, 2.0 - 4.0 * 0.5 + 4.0 / 6.0, 1e-12);
  EXPECT_EQ(soft.end, (LonState{0.0, 0.0}));
  const LonMotion half = ramp_motion({2.0, -4.0}, -4.0, 4.0, 0.5, 14.0);
  EXPECT_NEAR(half.end.a_mps2, -2.0, 1e-12);  // easing at the jerk limit, whatever the command
  EXPECT_NEAR(half.end.v_mps, 2.0 - 2.0 + 0.5, 1e-12);
}

TEST(Kinematics, StoppingDistanceGrowsWithTheRamp) {
  // Without a jerk limit: v^2 / 2b.
  EXPECT_NEAR(stopping_distance({10.0, 0.0}, 4.0, kNoJerkLimit), 12.5, 1e-9);
  // A jerk limit adds the distance covered while the braking builds up and while it fades out: 1 s
  // of ramp to -4 at 4 m/s^3 covers v - J/6 and leaves 8 m/s; braking at 4 m/s^2 down to 2 m/s
  // (= 4^2 / 2J) covers (64 - 4) / 8; fading out over the last second covers 2 - 2 + 4/6.
  EXPECT_NEAR(stopping_distance({10.0, 0.0}, 4.0, 4.0), 10.0 - 4.0 / 6.0 + (64.0 - 4.0) / 8.0 + 4.0 / 6.0, 1e-9);
  // Already braking: shorter than from a speeding-up start.
  EXPECT_LT(stopping_distance({10.0, -4.0}, 4.0, 4.0), stopping_distance({10.0, 2.0}, 4.0, 4.0));
  EXPECT_EQ(stopping_distance({0.0, 1.0}, 4.0, 4.0), 0.0);
}

// The command chosen leaves room to stop, and 0.01 m/s^2 more would not (unless it is the command
// asked for, or the floor when nothing fits).
TEST(Kinematics, AStoppableCommandIsTheLargestAfterWhichTheVehicleCanStillStop) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> v(0.0, 14.0), a(-4.0, 2.0), cmd(-4.0, 2.0), room(0.0, 40.0);
  const auto needs = [](LonState s, double c) {
    const LonMotion m = ramp_motion(s, c, 4.0, 0.5, 20.0);
    return m.ds_m + stopping_distance(m.end, 3.0, 4.0);
  };
  for (int k = 0; k < 1000; ++k) {
    const LonState s{v(rng), a(rng)};
    const double asked = cmd(rng), r = room(rng);
    const double c = stoppable_command(s, asked, -4.0, r, 3.0, 4.0, 0.5, 20.0);
    ASSERT_LE(c, std::max(asked, -4.0));
    ASSERT_GE(c, -4.0);
    if (c > -4.0) {
      EXPECT_LE(needs(s, c), r + 1e-9) << s.v_mps << " " << s.a_mps2 << " " << asked << " " << r;
    }
    if (c < asked - 1e-2) {
      EXPECT_GT(needs(s, c + 1e-2), r) << s.v_mps << " " << s.a_mps2 << " " << asked << " " << r;
    }
  }
}

}  // namespace
}  // namespace ctp::scene
