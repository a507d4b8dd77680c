#include "ctp/geometry/segment.h"

#include <gtest/gtest.h>

#include <numbers>
#include <random>

#include "ctp/common/error.h"

namespace ctp::geometry {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(Segment, LineEndPointAndLength) {
  const Segment s = Segment::line({{1.0, 2.0}, kPi / 2}, 5.0);
  EXPECT_DOUBLE_EQ(s.length_m(), 5.0);
  EXPECT_NEAR(s.end().position.x, 1.0, 1e-12);
  EXPECT_NEAR(s.end().position.y, 7.0, 1e-12);
  EXPECT_DOUBLE_EQ(s.curvature_1pm(), 0.0);
}

TEST(Segment, QuarterArcLengthEndAndCurvature) {
  // From the origin heading north, a left quarter circle of radius 4 ends at (-4, 4) heading west.
  const Segment s = Segment::arc({{0.0, 0.0}, kPi / 2}, 4.0, kPi / 2);
  EXPECT_NEAR(s.length_m(), 2.0 * kPi, 1e-12);
  EXPECT_NEAR(s.curvature_1pm(), 0.25, 1e-15);
  EXPECT_NEAR(s.end().position.x, -4.0, 1e-12);
  EXPECT_NEAR(s.end().position.y, 4.0, 1e-12);
  EXPECT_NEAR(std::abs(wrap_angle(s.end().heading_rad - kPi)), 0.0, 1e-12);
  EXPECT_NEAR(s.centre().x, -4.0, 1e-12);
  EXPECT_NEAR(s.centre().y, 0.0, 1e-12);
  // A right turn has negative curvature and its centre on the right.
  const Segment r = Segment::arc({{0.0, 0.0}, kPi / 2}, 4.0, -kPi / 2);
  EXPECT_NEAR(r.curvature_1pm(), -0.25, 1e-15);
  EXPECT_NEAR(r.end().position.x, 4.0, 1e-12);
}

TEST(Segment, EveryArcPointIsOneRadiusFromTheCentre) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-kPi, kPi);
  std::uniform_real_distribution<double> rr(1.0, 30.0);
  for (int i = 0; i < 100; ++i) {
    const double radius = rr(rng);
    const Segment s = Segment::arc({{u(rng), u(rng)}, u(rng)}, radius, u(rng));
    for (int k = 0; k <= 10; ++k) {
      const double t = s.length_m() * k / 10.0;
      EXPECT_NEAR(distance(s.point_at(t), s.centre()), radius, 1e-9);
    }
  }
}

TEST(Segment, ProjectionOfArcPointsIsExact) {
  const Segment s = Segment::arc({{0.0, 0.0}, 0.3}, 6.0, -1.2);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> us(0.0, s.length_m());
  std::uniform_real_distribution<double> ud(-2.0, 2.0);
  for (int i = 0; i < 500; ++i) {
    const double t = us(rng);
    const double d = ud(rng);
    const Vec2 p = s.point_at(t) + unit(s.heading_at(t)).left() * d;
    const Projection pr = s.project(p, 0.0, s.length_m());
    EXPECT_NEAR(pr.s_m, t, 1e-9);
    EXPECT_NEAR(pr.d_m, d, 1e-9);
  }
}

TEST(Segment, RejectsBadParameters) {
  EXPECT_THROW(Segment::line({}, -1.0), GeometryError);
  EXPECT_THROW(Segment::arc({}, 0.0, 1.0), GeometryError);
  EXPECT_THROW(Segment::arc({}, -3.0, 1.0), GeometryError);
  EXPECT_THROW(Segment::arc({}, 3.0, 7.0), GeometryError);
}

}  // namespace
}  // namespace ctp::geometry
