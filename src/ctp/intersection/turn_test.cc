#include "ctp/intersection/turn.h"

#include <gtest/gtest.h>

#include <numbers>
#include <random>

#include "ctp/common/error.h"
#include "ctp/common/testing/error_message.h"

namespace ctp::intersection {
namespace {

constexpr double kPi = std::numbers::pi;
using geometry::Vec2;

// The default intersection's turn: A = (1.75, -11) heading north, E = (-11, 1.75) heading west.
TurnSpec square_turn() { return {{{1.75, -11.0}, kPi / 2}, {0.0, -11.0}, {{-11.0, 1.75}, kPi}, {-11.0, 0.0}}; }

void expect_ends_on_target_lane(const geometry::Path& p, const TurnSpec& t, const Vec2& goal) {
  const geometry::Pose2 end = p.end_pose();
  EXPECT_NEAR(std::abs(geometry::wrap_angle(end.heading_rad - t.exit.heading_rad)), 0.0, 1e-9);
  EXPECT_NEAR(geometry::unit(t.exit.heading_rad).cross(end.position - t.exit.position), 0.0, 1e-9);
  EXPECT_LT(geometry::distance(end.position, goal), 1e-9);
}

TEST(CriticalZone, SquareTurnPointsAndL) {
  const CriticalZone z = critical_zone(square_turn());
  EXPECT_NEAR(z.L_m, 12.75, 1e-12);
  EXPECT_NEAR(z.exit_span_m, 12.75, 1e-12);
  EXPECT_NEAR(z.C.x, 1.75, 1e-12);
  EXPECT_NEAR(z.C.y, 1.75, 1e-12);
  EXPECT_NEAR(z.turn_angle_rad, kPi / 2, 1e-12);
  EXPECT_NEAR(z.square[2].x, -11.0, 1e-12);  // the far corner of the square is E's x
  EXPECT_EQ(z.polygon.size(), 5U);
}

/// The paper's geometry: its three CTP paths, each line, quarter circle, line (no clothoid
/// transitions, no road-geometry path before them: what the paper profile sets).
PathParams paper_paths() {
  PathParams p;
  p.transition_m = 0.0;
  p.road_geometry_path = false;
  return p;
}

TEST(TurnPaths, PaperDistancesAndRadii) {
  const TurnPaths tp = build_turn_paths(square_turn(), paper_paths());
  ASSERT_EQ(tp.ctps.size(), 3U);
  const double L = 12.75;
  const double c[3] = {0.2, 0.4, 0.6};
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(tp.ctps[i].index, i + 1);
    EXPECT_NEAR(tp.ctps[i].distance_m, c[i] * L, 1e-12);
    EXPECT_NEAR(tp.ctps[i].radius_m, (1 - c[i]) * L, 1e-9);
    EXPECT_NEAR(tp.ctps[i].position.y, -11.0 + c[i] * L, 1e-12);
    const geometry::Path& p = tp.candidates[i];
    ASSERT_EQ(p.segments().size(), 3U);
    EXPECT_NEAR(p.segments()[0].length_m(), c[i] * L, 1e-12);
    EXPECT_NEAR(p.segments()[1].radius_m(), (1 - c[i]) * L, 1e-9);
    EXPECT_NEAR(p.segments()[1].sweep_rad(), kPi / 2, 1e-12);
    // Straight, quarter circle, straight to the goal 10 m past E.
    const double expected_len = c[i] * L + (1 - c[i]) * L * kPi / 2 + (12.75 + 10.0 - (1 - c[i]) * L);
    EXPECT_NEAR(p.length_m(), expected_len, 1e-9);
    expect_ends_on_target_lane(p, square_turn(), tp.goal);
  }
  EXPECT_NEAR(tp.baseline_radius_m, L, 1e-9);
  EXPECT_NEAR(tp.baseline.segments().front().radius_m(), L, 1e-9);
  expect_ends_on_target_lane(tp.baseline, square_turn(), tp.goal);
}

// With transitions every path still starts turning at its CTP and ends on the target lane, its
// curvature steps by an eighth of the arc's at most (a clothoid in 8 arcs), and its arc keeps the
// minimum radius: the transitions shorten where that needs it.
TEST(TurnPaths, ClothoidTransitionsKeepTheCtpTheTargetLaneAndTheMinimumRadius) {
  const PathParams params;  // the defaults: 3 m transitions, the road-geometry path first
  ASSERT_EQ(params.transition_m, 3.0);
  PathParams flat = params;
  flat.transition_m = 0.0;
  const TurnPaths tp = build_turn_paths(square_turn(), params);
  const TurnPaths paper = build_turn_paths(square_turn(), flat);  // the same candidates, line-arc-line
  for (std::size_t i = 0; i < tp.candidates.size(); ++i) {
    const geometry::Path& p = tp.candidates[i];
    expect_ends_on_target_lane(p, square_turn(), tp.goal);
    if (tp.ctps[i].distance_m > 0.0) {  // straight up to the CTP (the road-geometry path turns at once)
      EXPECT_NEAR(p.segments()[0].length_m(), tp.ctps[i].distance_m, 1e-9);
      EXPECT_TRUE(p.segments()[0].is_line());
    } else {
      EXPECT_FALSE(p.segments()[0].is_line()) << "the transition starts at the CTP";
    }
    EXPECT_GT(p.segments().size(), 3U);
    EXPECT_LT(tp.ctps[i].radius_m, paper.ctps[i].radius_m);
    EXPECT_GE(tp.ctps[i].radius_m, params.min_turn_radius_m - 1e-6);
    double last_k = 0.0, max_k = 0.0;
    for (const geometry::Segment& seg : p.segments()) {
      EXPECT_LE(std::abs(seg.curvature_1pm() - last_k), 1.0 / (8.0 * tp.ctps[i].radius_m) + 1e-9);
      last_k = seg.curvature_1pm();
      max_k = std::max(max_k, std::abs(last_k));
    }
    EXPECT_NEAR(max_k, 1.0 / tp.ctps[i].radius_m, 1e-9);
  }
  expect_ends_on_target_lane(tp.baseline, square_turn(), tp.goal);
}

TEST(TurnPaths, RandomTurnsAlwaysEndOnTheTargetLane) {
  // Property: for any turn angle and direction, every candidate ends on the target lane, heading along it.
  std::mt19937_64 rng(2024);
  std::uniform_real_distribution<double> ang(50.0, 130.0);
  std::uniform_real_distribution<double> len(12.0, 30.0);
  std::uniform_real_distribution<double> h0(-kPi, kPi);
  int built = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const double sign = trial % 2 == 0 ? 1.0 : -1.0;
    const double theta = sign * ang(rng) * kPi / 180.0;
    const double heading = h0(rng);
    const Vec2 A{3.0, -4.0};
    const Vec2 C = A + geometry::unit(heading) * len(rng);
    const double exit_heading = geometry::wrap_angle(heading + theta);
    const Vec2 E = C + geometry::unit(exit_heading) * len(rng);
    const TurnSpec t{{A, heading}, A, {E, exit_heading}, E};
    PathParams params;
    params.min_turn_radius_m = 1.0;
    params.goal_beyond_exit_m = 40.0;
    const TurnPaths tp = build_turn_paths(t, params);
    for (const geometry::Path& p : tp.candidates) expect_ends_on_target_lane(p, t, tp.goal);
    EXPECT_NEAR(tp.zone.L_m, geometry::distance(A, C), 1e-9);
    ++built;
  }
  EXPECT_EQ(built, 300);
}

TEST(PathParams, RejectsBadRatios) {
  auto expect_error = [](std::vector<double> ratios, const char* fragment) {
    PathParams p;
    p.ratios = std::move(ratios);
    const std::string m = ctp::testing::error_message([&] { p.validate(); });
    EXPECT_NE(m.find(fragment), std::string::npos) << m;
  };
  expect_error({0.2, 1.0}, "ratios[1] = 1: expected in [0, 1)");
  expect_error({-0.1, 0.5}, "ratios[0] = -0.1");
  expect_error({0.0, 0.0}, "strictly increasing");
  expect_error({0.4, 0.2}, "strictly increasing");
  expect_error({0.4, 0.4}, "strictly increasing");
  expect_error({}, "ratios = 0 entries: expected 1 to 32 entries");
}

TEST(TurnPaths, ACtpAtTheStartOfTheTurnGivesTheBaselinePath) {
  PathParams p;
  p.ratios = {0.0, 0.4};
  const TurnPaths tp = build_turn_paths(square_turn(), p);
  ASSERT_EQ(tp.candidates.size(), 2U);
  const geometry::Path& c0 = tp.candidates[0];
  EXPECT_NEAR(tp.ctps[0].radius_m, tp.baseline_radius_m, 1e-9);
  EXPECT_NEAR(tp.ctps[0].distance_m, 0.0, 1e-12);
  ASSERT_NEAR(c0.length_m(), tp.baseline.length_m(), 1e-9);
  for (double s = 0.0; s <= c0.length_m(); s += 0.25) {
    EXPECT_LT(geometry::distance(c0.point_at(s), tp.baseline.point_at(s)), 1e-9) << s;
  }
}

TEST(TurnPaths, TheRoadGeometryPathComesFirstAndLeavesTheOtherCandidatesAsTheyWere) {
  PathParams p;
  p.road_geometry_path = false;  // the ratios alone (the paper's)
  const TurnPaths plain = build_turn_paths(square_turn(), p);
  p.road_geometry_path = true;
  const TurnPaths with = build_turn_paths(square_turn(), p);
  ASSERT_EQ(with.candidates.size(), plain.candidates.size() + 1);
  EXPECT_EQ(with.ctps[0].index, 1);
  EXPECT_DOUBLE_EQ(with.ctps[0].ratio, 0.0);
  EXPECT_NEAR(with.candidates[0].length_m(), with.baseline.length_m(), 1e-9);
  EXPECT_NEAR(with.ctps[0].radius_m, with.baseline_radius_m, 1e-9);
  for (std::size_t i = 0; i < plain.candidates.size(); ++i) {
    EXPECT_EQ(with.ctps[i + 1].index, plain.ctps[i].index + 1);
    EXPECT_DOUBLE_EQ(with.ctps[i + 1].ratio, plain.ctps[i].ratio);
    EXPECT_NEAR(with.candidates[i + 1].length_m(), plain.candidates[i].length_m(), 1e-12);
  }
  // Ratios that already start at 0 hold the road-geometry path: nothing is added.
  p.ratios = {0.0, 0.4};
  EXPECT_EQ(p.candidate_ratios(), p.ratios);
  EXPECT_EQ(build_turn_paths(square_turn(), p).candidates.size(), 2U);
}

TEST(TurnPaths, RadiusBelowMinimumIsAnError) {
  PathParams p = paper_paths();
  p.ratios = {0.2, 0.9};  // (1 - 0.9) * 12.75 = 1.275 m
  try {
    (void)build_turn_paths(square_turn(), p);
    FAIL();
  } catch (const GeometryError& e) {
    EXPECT_NE(std::string(e.what()).find("ctp2: radius 1.275 m is below paths.min_turn_radius_m"), std::string::npos)
        << e.what();
  }
}

TEST(TurnPaths, PathThatCannotReachTheGoalIsAnError) {
  // The target lane ends 2 m past the corner: a 10 m wide turn overshoots the goal.
  const TurnSpec t{{{0.0, 0.0}, kPi / 2}, {}, {{-1.0, 20.0}, kPi}, {}};
  PathParams p;
  p.goal_beyond_exit_m = 1.0;
  EXPECT_THROW((void)build_turn_paths(t, p), GeometryError);
}

TEST(CriticalZone, RejectsTurnsThatDoNotMeetAhead) {
  const TurnSpec behind{{{0.0, 0.0}, kPi / 2}, {}, {{-5.0, -3.0}, kPi}, {}};
  EXPECT_THROW((void)critical_zone(behind), GeometryError);
  const TurnSpec straight{{{0.0, 0.0}, kPi / 2}, {}, {{0.0, 30.0}, kPi / 2}, {}};
  EXPECT_THROW((void)critical_zone(straight), GeometryError);
}

TEST(RoutePath, RightAngleTurnUsesTheWidestArcThatFits) {
  // From (-1.75, 11) heading south, turning left into the eastbound lane at (11, -1.75).
  const geometry::Path p = route_path({{-1.75, 11.0}, -kPi / 2}, {{11.0, -1.75}, 0.0}, 40.0);
  EXPECT_NEAR(p.segments().front().radius_m(), 12.75, 1e-9);
  EXPECT_NEAR(p.end_pose().position.x, 51.0, 1e-9);
  EXPECT_NEAR(p.end_pose().position.y, -1.75, 1e-9);
}

TEST(RoutePath, StraightWithOffsetIsAnSBend) {
  const geometry::Path p = route_path({{-1.5, 10.0}, -kPi / 2}, {{-1.75, -10.0}, -kPi / 2}, 5.0);
  EXPECT_NEAR(p.end_pose().position.x, -1.75, 1e-9);
  EXPECT_NEAR(p.end_pose().position.y, -15.0, 1e-9);
  EXPECT_NEAR(std::abs(geometry::wrap_angle(p.end_pose().heading_rad + kPi / 2)), 0.0, 1e-9);
  EXPECT_EQ(p.segments().size(), 3U);
}

}  // namespace
}  // namespace ctp::intersection
