#include "ctp/geometry/footprint.h"

#include <gtest/gtest.h>

#include <numbers>
#include <random>

namespace ctp::geometry {
namespace {

TEST(Footprint, AxisAlignedDistances) {
  const Footprint a{{0.0, 0.0}, {1.0, 0.0}, 4.0, 2.0};
  const Footprint b{{7.0, 0.0}, {1.0, 0.0}, 4.0, 2.0};
  EXPECT_FALSE(overlaps(a, b));
  EXPECT_NEAR(distance(a, b), 3.0, 1e-12);
  const Footprint c{{0.0, 3.0}, {1.0, 0.0}, 4.0, 2.0};
  EXPECT_NEAR(distance(a, c), 1.0, 1e-12);
  const Footprint d{{3.5, 0.5}, {1.0, 0.0}, 4.0, 2.0};
  EXPECT_TRUE(overlaps(a, d));
  EXPECT_DOUBLE_EQ(distance(a, d), 0.0);
}

TEST(Footprint, RotatedCornerNearAnEdge) {
  // A square turned 45 degrees whose corner points at a's right edge (x = 2), 0.5 m away.
  const double h = std::sqrt(2.0);  // half-diagonal of a 2 x 2 square
  const Footprint a{{0.0, 0.0}, {1.0, 0.0}, 4.0, 2.0};
  const Footprint b{{2.5 + h, 0.0}, unit(std::numbers::pi / 4), 2.0, 2.0};
  EXPECT_FALSE(overlaps(a, b));
  EXPECT_NEAR(distance(a, b), 0.5, 1e-12);
}

TEST(Footprint, OverlapAgreesWithPointSampling) {
  // Property: SAT overlap equals "some point of a lies in b or vice versa" on random pairs.
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> u(-4.0, 4.0);
  std::uniform_real_distribution<double> ang(-std::numbers::pi, std::numbers::pi);
  auto inside = [](const Footprint& r, Vec2 p) {
    const Vec2 d = p - r.centre;
    return std::abs(d.dot(r.axis)) <= 0.5 * r.length_m + 1e-12 && std::abs(d.dot(r.axis.left())) <= 0.5 * r.width_m + 1e-12;
  };
  int both = 0;
  for (int i = 0; i < 2000; ++i) {
    const Footprint a{{u(rng), u(rng)}, unit(ang(rng)), 4.5, 1.8};
    const Footprint b{{u(rng), u(rng)}, unit(ang(rng)), 4.5, 1.8};
    bool sampled = false;
    for (int ix = 0; ix <= 20 && !sampled; ++ix) {
      for (int iy = 0; iy <= 8 && !sampled; ++iy) {
        const Vec2 pa = a.centre + a.axis * (a.length_m * (ix / 20.0 - 0.5)) + a.axis.left() * (a.width_m * (iy / 8.0 - 0.5));
        const Vec2 pb = b.centre + b.axis * (b.length_m * (ix / 20.0 - 0.5)) + b.axis.left() * (b.width_m * (iy / 8.0 - 0.5));
        sampled = inside(b, pa) || inside(a, pb);
      }
    }
    const bool sat = overlaps(a, b);
    if (sampled) {
      EXPECT_TRUE(sat);  // a sampled overlap is a real overlap
    }
    if (!sat) {
      EXPECT_GT(distance(a, b), 0.0);
    }
    both += sat ? 1 : 0;
  }
  EXPECT_GT(both, 100);  // the sample covers both cases
}

}  // namespace
}  // namespace ctp::geometry
