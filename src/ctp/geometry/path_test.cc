#include "ctp/geometry/path.h"

#include <gtest/gtest.h>

#include <numbers>
#include <random>

#include "ctp/common/error.h"

namespace ctp::geometry {
namespace {

constexpr double kPi = std::numbers::pi;

// The shape of a candidate path: straight, left quarter circle, straight.
Path three_segment_path(double straight1_m = 5.0, double radius_m = 8.0, double straight2_m = 12.0) {
  return PathBuilder({{1.75, -11.0}, kPi / 2}).line(straight1_m).arc(radius_m, kPi / 2).line(straight2_m).build();
}

// A wiggly path with joins of every kind: line-arc, arc-arc (reversing), arc-line.
Path s_curve_path() {
  return PathBuilder({{0.0, 0.0}, 0.2}).line(3.0).arc(5.0, 0.9).arc(7.0, -1.4).line(4.0).arc(4.0, 0.5).build();
}

TEST(Path, AnalyticLengthAndEndPoint) {
  const Path p = three_segment_path(5.0, 8.0, 12.0);
  EXPECT_NEAR(p.length_m(), 5.0 + 8.0 * kPi / 2 + 12.0, 1e-12);
  EXPECT_NEAR(p.end_pose().position.x, 1.75 - 8.0 - 12.0, 1e-9);
  EXPECT_NEAR(p.end_pose().position.y, -11.0 + 5.0 + 8.0, 1e-9);
  EXPECT_NEAR(std::abs(wrap_angle(p.end_pose().heading_rad - kPi)), 0.0, 1e-12);
  EXPECT_EQ(p.segments().size(), 3U);
  EXPECT_DOUBLE_EQ(p.segment_start_s(1), 5.0);
}

TEST(Path, ContinuousPositionAndHeadingAtEveryJoin) {
  for (const Path& p : {three_segment_path(), s_curve_path()}) {
    for (std::size_t i = 1; i < p.segments().size(); ++i) {
      const double s = p.segment_start_s(i);
      constexpr double eps = 1e-7;
      EXPECT_LT(distance(p.point_at(s - eps), p.point_at(s + eps)), 3 * eps);
      EXPECT_LT(std::abs(wrap_angle(p.heading_at(s - eps) - p.heading_at(s + eps))), 1e-6);
    }
  }
}

TEST(Path, CurvatureOfEachSegment) {
  const Path p = three_segment_path(5.0, 8.0, 12.0);
  EXPECT_DOUBLE_EQ(p.curvature_at(2.0), 0.0);
  EXPECT_DOUBLE_EQ(p.curvature_at(5.0 + 1.0), 1.0 / 8.0);
  EXPECT_DOUBLE_EQ(p.curvature_at(p.length_m() - 1.0), 0.0);
  EXPECT_DOUBLE_EQ(p.curvature_at(-3.0), 0.0);
  EXPECT_DOUBLE_EQ(p.curvature_at(p.length_m() + 3.0), 0.0);
  const Path q = s_curve_path();
  EXPECT_NEAR(q.curvature_at(q.segment_start_s(2) + 0.1), -1.0 / 7.0, 1e-15);
}

TEST(Path, ExtendsAlongEndTangents) {
  const Path p = three_segment_path();
  const Vec2 before = p.point_at(-4.0);
  EXPECT_NEAR(before.x, 1.75, 1e-12);
  EXPECT_NEAR(before.y, -15.0, 1e-12);
  const Vec2 after = p.point_at(p.length_m() + 2.0);
  EXPECT_NEAR(after.x, p.end_pose().position.x - 2.0, 1e-9);
  EXPECT_NEAR(after.y, p.end_pose().position.y, 1e-9);
  const FrenetPoint f = p.to_frenet({1.75 + 0.5, -20.0});
  EXPECT_NEAR(f.s_m, -9.0, 1e-9);
  EXPECT_NEAR(f.d_m, -0.5, 1e-9);  // east of a north-bound path is to its right
}

TEST(Path, FrenetRoundTripNearEveryPath) {
  std::mt19937_64 rng(42);
  for (const Path& p : {three_segment_path(), s_curve_path(), three_segment_path(0.0, 10.0, 3.0)}) {
    double min_radius = 1e9;
    for (const Segment& seg : p.segments()) min_radius = std::min(min_radius, seg.radius_m());
    std::uniform_real_distribution<double> us(-5.0, p.length_m() + 5.0);
    std::uniform_real_distribution<double> ud(-0.45 * min_radius, 0.45 * min_radius);
    for (int i = 0; i < 2000; ++i) {
      const FrenetPoint f{us(rng), ud(rng)};
      const Vec2 xy = p.to_cartesian(f);
      const FrenetPoint g = p.to_frenet(xy);
      const Vec2 back = p.to_cartesian(g);
      // The point itself always comes back; (s, d) too wherever the nearest foot is unique.
      EXPECT_LT(distance(back, xy), 1e-9) << "s=" << f.s_m << " d=" << f.d_m;
      EXPECT_NEAR(std::abs(g.d_m), distance(p.point_at(g.s_m), xy), 1e-9);
      EXPECT_LE(std::abs(g.d_m), std::abs(f.d_m) + 1e-9);  // never farther than the point we made
      const FrenetPoint seeded = p.to_frenet(xy, f.s_m, 3.0);
      EXPECT_NEAR(seeded.s_m, f.s_m, 1e-7);
      EXPECT_NEAR(seeded.d_m, f.d_m, 1e-7);
    }
  }
}

TEST(Path, SIsMonotoneAlongThePath) {
  for (const Path& p : {three_segment_path(), s_curve_path()}) {
    double last = -1e9;
    for (double s = -3.0; s <= p.length_m() + 3.0; s += 0.05) {
      const FrenetPoint f = p.to_frenet(p.point_at(s));
      EXPECT_GT(f.s_m, last - 1e-9);
      EXPECT_NEAR(f.s_m, s, 1e-9);
      EXPECT_NEAR(f.d_m, 0.0, 1e-9);
      last = f.s_m;
    }
  }
}

TEST(Path, RobustAtTheOuterSideOfAJoin) {
  // Points on the outside of the line-arc join project exactly to the join.
  const Path p = three_segment_path(5.0, 8.0, 12.0);
  const Vec2 join = p.point_at(5.0);
  const Vec2 outside = join + Vec2{1.0, 0.0};  // east of the join: the right-hand side
  const FrenetPoint f = p.to_frenet(outside);
  EXPECT_NEAR(f.s_m, 5.0, 1e-9);
  EXPECT_NEAR(f.d_m, -1.0, 1e-9);
}

TEST(Path, SamplingCoversBothEnds) {
  const Path p = three_segment_path();
  const auto samples = p.sample(0.5);
  ASSERT_GE(samples.size(), 2U);
  EXPECT_DOUBLE_EQ(samples.front().s_m, 0.0);
  EXPECT_DOUBLE_EQ(samples.back().s_m, p.length_m());
  for (std::size_t i = 1; i < samples.size(); ++i) {
    EXPECT_GT(samples[i].s_m, samples[i - 1].s_m);
    EXPECT_LE(samples[i].s_m - samples[i - 1].s_m, 0.5 + 1e-12);
  }
  EXPECT_THROW((void)p.sample(0.0), InvalidInputError);
}

TEST(Path, RejectsSegmentsThatDoNotJoin) {
  std::vector<Segment> segs{Segment::line({{0, 0}, 0.0}, 3.0), Segment::line({{3.1, 0}, 0.0}, 3.0)};
  EXPECT_THROW(Path{segs}, GeometryError);
  std::vector<Segment> kink{Segment::line({{0, 0}, 0.0}, 3.0), Segment::line({{3.0, 0}, 0.1}, 3.0)};
  EXPECT_THROW(Path{kink}, GeometryError);
  EXPECT_THROW(Path{std::vector<Segment>{}}, GeometryError);
}

}  // namespace
}  // namespace ctp::geometry
