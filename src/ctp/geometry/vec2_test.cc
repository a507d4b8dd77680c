#include "ctp/geometry/vec2.h"

#include <gtest/gtest.h>

#include <numbers>
#include <random>

namespace ctp::geometry {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(Vec2, WrapAngleStaysInHalfOpenRange) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-50.0, 50.0);
  for (int i = 0; i < 1000; ++i) {
    const double a = u(rng);
    const double w = wrap_angle(a);
    EXPECT_GT(w, -kPi);
    EXPECT_LE(w, kPi);
    EXPECT_NEAR(std::sin(w), std::sin(a), 1e-9);
    EXPECT_NEAR(std::cos(w), std::cos(a), 1e-9);
  }
  EXPECT_DOUBLE_EQ(wrap_angle(kPi), kPi);
  EXPECT_DOUBLE_EQ(wrap_angle(-kPi), kPi);
}

TEST(Vec2, LeftIsCounterClockwise) {
  const Vec2 e{1.0, 0.0};
  EXPECT_EQ(e.left(), (Vec2{0.0, 1.0}));
  EXPECT_GT(e.cross(e.left()), 0.0);
  const Vec2 r = e.rotated(kPi / 2);
  EXPECT_NEAR(r.x, 0.0, 1e-15);
  EXPECT_NEAR(r.y, 1.0, 1e-15);
}

TEST(Transform2, MirrorFlipsHeadingAndCurvature) {
  const Transform2 m{0.0, true, {}};
  EXPECT_EQ(m.apply(Vec2{2.0, 3.0}), (Vec2{-2.0, 3.0}));
  EXPECT_NEAR(m.apply_heading(0.0), kPi, 1e-12);            // east becomes west
  EXPECT_NEAR(m.apply_heading(kPi / 2), kPi / 2, 1e-12);    // north stays north
  EXPECT_DOUBLE_EQ(m.apply_curvature(0.2), -0.2);
}

TEST(Transform2, HeadingFollowsTransformedDirection) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-kPi, kPi);
  for (bool mirror : {false, true}) {
    for (int i = 0; i < 200; ++i) {
      const Transform2 t{u(rng), mirror, {u(rng), u(rng)}};
      const double h = u(rng);
      const Vec2 d = t.apply_vector(unit(h));
      const Vec2 e = unit(t.apply_heading(h));
      EXPECT_NEAR(d.x, e.x, 1e-12);
      EXPECT_NEAR(d.y, e.y, 1e-12);
    }
  }
}

}  // namespace
}  // namespace ctp::geometry
