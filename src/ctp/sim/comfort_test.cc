#include "ctp/sim/comfort.h"

#include <gtest/gtest.h>

#include <cmath>

namespace ctp::sim {
namespace {

// Savitzky-Golay of order 2 (3 for the second derivative) is exact on polynomials of that order,
// at every sample, the ends included.
TEST(Comfort, DerivativesAreExactOnPolynomials) {
  const double dt = 0.1;
  std::vector<double> quad, cubic;
  for (int i = 0; i < 20; ++i) {
    const double t = i * dt;
    quad.push_back(1.0 + 2.0 * t - 3.0 * t * t);
    cubic.push_back(t * t * t - t);
  }
  const auto d1 = savgol_derivative(quad, dt, 1);
  const auto d2 = savgol_derivative(cubic, dt, 2);
  for (int i = 0; i < 20; ++i) {
    EXPECT_NEAR(d1[static_cast<std::size_t>(i)], 2.0 - 6.0 * i * dt, 1e-9) << i;
    EXPECT_NEAR(d2[static_cast<std::size_t>(i)], 6.0 * i * dt, 1e-8) << i;
  }
  // The interior first derivative is the window's slope: (-2, -1, 0, 1, 2) / 10 dt.
  const std::vector<double> step{0, 0, 0, 1, 1, 1, 1};
  EXPECT_NEAR(savgol_derivative(step, dt, 1)[3], (1.0 * 0 + 2.0 * 1 - 1.0 * 0 - 2.0 * 0 + 1.0) / (10.0 * dt), 1e-12);
  EXPECT_EQ(savgol_derivative({1, 2, 3}, dt, 1), (std::vector<double>{0, 0, 0}));
}

std::vector<MotionSample> straight(double v0, const std::vector<double>& accel, double dt) {
  std::vector<MotionSample> out;
  double v = v0, x = 0.0;
  for (std::size_t i = 0; i < accel.size(); ++i) {
    out.push_back({static_cast<double>(i) * dt, x, 0.0, 0.0, v, accel[i], 0.0});
    x += v * dt;
    v += accel[i] * dt;
  }
  return out;
}

TEST(Comfort, SteadyDrivingIsComfortableAndAJumpInAccelerationIsNot) {
  const std::vector<double> steady(40, 0.5);
  const ComfortReport ok = comfort_report(straight(6.0, steady, 0.1), 0.1);
  EXPECT_TRUE(ok.comfortable) << ok.first_violation;
  EXPECT_NEAR(ok.max_abs_lon_jerk_mps3, 0.0, 1e-9);
  // From +2 to -3 m/s^2 between two samples: a jerk far beyond 4.13 m/s^3.
  std::vector<double> jump(40, 2.0);
  for (std::size_t i = 20; i < jump.size(); ++i) jump[i] = -3.0;
  const ComfortReport bad = comfort_report(straight(6.0, jump, 0.1), 0.1);
  EXPECT_FALSE(bad.comfortable);
  EXPECT_EQ(bad.first_violation, "lon_jerk");
  EXPECT_GT(bad.max_abs_lon_jerk_mps3, 4.13);
  // A ramp of 4 m/s^3 stays within the jerk bound.
  std::vector<double> ramp;
  for (int i = 0; i < 40; ++i) ramp.push_back(std::clamp(2.0 - 0.4 * (i - 10), -3.0, 2.0));
  EXPECT_LE(comfort_report(straight(6.0, ramp, 0.1), 0.1).max_abs_lon_jerk_mps3, 4.0 + 1e-9);
  // Braking harder than 4.05 m/s^2 breaks the first bound.
  EXPECT_EQ(comfort_report(straight(10.0, std::vector<double>(40, -5.0), 0.1), 0.1).first_violation, "lon_accel_min");
}

TEST(Comfort, TurningIsMeasuredFromTheHeading) {
  // A circle of radius 10 m at 5 m/s: yaw rate 0.5 rad/s, lateral acceleration 2.5 m/s^2.
  std::vector<MotionSample> arc;
  for (int i = 0; i < 50; ++i) {
    const double t = i * 0.1, h = 0.5 * t;
    arc.push_back({t, 10.0 * std::sin(h), 10.0 * (1.0 - std::cos(h)), std::remainder(h, 2.0 * M_PI), 5.0, 0.0, 2.5});
  }
  const ComfortReport r = comfort_report(arc, 0.1);
  EXPECT_NEAR(r.max_abs_yaw_rate_rps, 0.5, 1e-9);
  EXPECT_NEAR(r.max_abs_yaw_accel_rps2, 0.0, 1e-6);
  EXPECT_NEAR(r.max_abs_lat_accel_mps2, 2.5, 1e-12);
  EXPECT_TRUE(r.comfortable);
}

}  // namespace
}  // namespace ctp::sim
