#include "ctp/geometry/sampled_path.h"

#include <gtest/gtest.h>

#include <numbers>

namespace ctp::geometry {
namespace {

TEST(SampledPath, MatchesTheExactPathWithinTheChordError) {
  const Path p = PathBuilder({{1.75, -11.0}, std::numbers::pi / 2}).line(7.65).arc(5.1, std::numbers::pi / 2).line(20.0).build();
  const SampledPath t(p, 0.25);
  EXPECT_DOUBLE_EQ(t.length_m(), p.length_m());
  for (double s = -5.0; s < p.length_m() + 5.0; s += 0.013) {
    EXPECT_LT(distance(t.point_at(s), p.point_at(s)), 0.25 * 0.25 / (8 * 5.1) + 1e-9) << s;
    const Vec2 e = unit(p.heading_at(s));
    EXPECT_GT(t.tangent_at(s).dot(e), std::cos(0.25 / 5.1)) << s;
  }
  EXPECT_DOUBLE_EQ(t.curvature_at(2.0), 0.0);
  EXPECT_NEAR(t.curvature_at(7.65 + 3.0), 1.0 / 5.1, 1e-12);
}

}  // namespace
}  // namespace ctp::geometry
