#include "ctp/intersection/intersection.h"

#include <gtest/gtest.h>

#include <memory>
#include <numbers>
#include <random>
#include <set>

#include "ctp/common/error.h"
#include "ctp/common/testing/error_message.h"

namespace ctp::intersection {
namespace {

constexpr double kPi = std::numbers::pi;
using geometry::Vec2;

IntersectionSpec asymmetric_spec() {
  IntersectionSpec s;
  s.name = "asymmetric";
  s.arm(Arm::north) = {1, 1, 3.0, std::nullopt};
  s.arm(Arm::east) = {3, 2, 3.25, std::nullopt};
  s.arm(Arm::south) = {2, 2, 3.5, std::nullopt};
  s.arm(Arm::west) = {1, 2, 3.75, 12.0};
  return s;
}

void expect_on_lane_heading_along(const geometry::Path& p, const geometry::Pose2& lane) {
  const geometry::Pose2 end = p.end_pose();
  EXPECT_NEAR(std::abs(geometry::wrap_angle(end.heading_rad - lane.heading_rad)), 0.0, 1e-9);
  EXPECT_NEAR(geometry::unit(lane.heading_rad).cross(end.position - lane.position), 0.0, 1e-9);
}

/// `s` with the paper's paths (line, quarter circle, line: no clothoid transitions).
IntersectionSpec paper_paths(IntersectionSpec s) {
  s.paths.transition_m = 0.0;
  s.paths.road_geometry_path = false;  // the paper's three CTP paths alone
  return s;
}

TEST(Intersection, DefaultSymmetricGeometry) {
  const Intersection x{paper_paths(IntersectionSpec{})};
  for (Arm a : kArms) {
    EXPECT_DOUBLE_EQ(x.crossing_edge_m(a), 7.0);
    EXPECT_DOUBLE_EQ(x.stop_line_m(a), 11.0);
  }
  const TurnSpec t = x.ego_turn();
  EXPECT_NEAR(t.start.position.x, 1.75, 1e-12);
  EXPECT_NEAR(t.start.position.y, -11.0, 1e-12);
  EXPECT_NEAR(t.exit.position.x, -11.0, 1e-12);
  EXPECT_NEAR(t.exit.position.y, 1.75, 1e-12);
  const TurnPaths tp = x.ego_paths();
  EXPECT_NEAR(tp.zone.L_m, 12.75, 1e-12);
  EXPECT_NEAR(tp.ctps[0].distance_m, 2.55, 1e-12);
  EXPECT_NEAR(tp.ctps[1].radius_m, 7.65, 1e-9);
  EXPECT_NEAR(tp.ctps[2].radius_m, 5.1, 1e-9);
  EXPECT_GT(tp.zone.turn_angle_rad, 0.0);  // a left turn
  for (const auto& p : tp.candidates) expect_on_lane_heading_along(p, t.exit);
}

TEST(Intersection, AsymmetricLFollowsTheApproachAndTheTargetLane) {
  const Intersection x{paper_paths(asymmetric_spec())};
  // South stop line: the crossing road's south edge is the east arm's 2 outbound lanes (6.5 m)
  // or the west arm's 1 inbound lane (3.75 m): 6.5 + 4 = 10.5 m.
  EXPECT_DOUBLE_EQ(x.crossing_edge_m(Arm::south), 6.5);
  EXPECT_DOUBLE_EQ(x.stop_line_m(Arm::south), 10.5);
  EXPECT_DOUBLE_EQ(x.stop_line_m(Arm::west), 12.0);
  const TurnPaths tp = x.ego_paths();
  // L = |AC| = south stop line + the target lane's offset from the west road's centreline.
  EXPECT_NEAR(tp.zone.L_m, 10.5 + 0.5 * 3.75, 1e-12);
  // |CE| = west stop line + the ego lane's offset: differs from L on this intersection.
  EXPECT_NEAR(tp.zone.exit_span_m, 12.0 + 0.5 * 3.5, 1e-12);
  for (std::size_t i = 0; i < tp.ctps.size(); ++i) {
    EXPECT_NEAR(tp.ctps[i].distance_m, x.spec().paths.ratios[i] * tp.zone.L_m, 1e-12);
    EXPECT_NEAR(tp.ctps[i].radius_m, (1 - x.spec().paths.ratios[i]) * tp.zone.L_m, 1e-9);
    expect_on_lane_heading_along(tp.candidates[i], x.ego_turn().exit);
  }
}

TEST(Intersection, LeftHandTrafficIsTheMirrorImage) {
  IntersectionSpec rs = asymmetric_spec();
  IntersectionSpec ls = rs;
  ls.traffic = TrafficSide::left;
  std::swap(ls.arm(Arm::east), ls.arm(Arm::west));  // the mirror swaps east and west
  const Intersection r{rs};
  const Intersection l{ls};
  EXPECT_EQ(l.crossing_turn(), Intention::right);
  const TurnPaths pr = r.ego_paths();
  const TurnPaths pl = l.ego_paths();
  EXPECT_NEAR(pl.zone.L_m, pr.zone.L_m, 1e-12);
  EXPECT_LT(pl.zone.turn_angle_rad, 0.0);
  const geometry::Transform2 mirror{0.0, true, {}};
  for (std::size_t i = 0; i < pr.candidates.size(); ++i) {
    for (double s = -3.0; s < pr.candidates[i].length_m() + 3.0; s += 0.37) {
      const Vec2 a = mirror.apply(pr.candidates[i].point_at(s));
      const Vec2 b = pl.candidates[i].point_at(s);
      EXPECT_NEAR(a.x, b.x, 1e-9);
      EXPECT_NEAR(a.y, b.y, 1e-9);
      EXPECT_NEAR(mirror.apply_curvature(pr.candidates[i].curvature_at(s)), pl.candidates[i].curvature_at(s), 1e-12);
    }
  }
  // Routes mirror too: north-straight stays north-straight, east-left becomes west-right.
  const auto rr = r.routes();
  const auto lr = l.routes();
  ASSERT_EQ(rr.size(), lr.size());
}

TEST(Intersection, EveryApproachAndIntentionHasARoute) {
  const Intersection x{IntersectionSpec{}};
  const auto routes = x.routes();
  EXPECT_EQ(routes.size(), 9U);
  std::set<std::string> names;
  for (const Route& r : routes) {
    names.insert(r.name);
    expect_on_lane_heading_along(r.path, x.exit_pose(r.exit_arm, r.exit_lane));
    const geometry::Pose2 start = r.path.start_pose();
    const geometry::Pose2 entry = x.entry_pose(r.approach, r.entry_lane);
    EXPECT_LT(geometry::distance(start.position, entry.position), 1e-9);
  }
  EXPECT_TRUE(names.count("oncoming_north_straight"));
  EXPECT_TRUE(names.count("oncoming_north_right"));
  EXPECT_TRUE(names.count("oncoming_west_left"));
  EXPECT_FALSE(names.count("oncoming_south_left"));  // the ego's own approach
  const auto it = std::find_if(routes.begin(), routes.end(), [](const Route& r) { return r.name == "oncoming_north_right"; });
  EXPECT_EQ(it->exit_arm, Arm::west);
  EXPECT_EQ(it->entry_lane, 1);  // outermost
}

TEST(Intersection, EgoFromAnyApproachGetsTheSameLAndEndsOnItsTarget) {
  for (TrafficSide side : {TrafficSide::right, TrafficSide::left}) {
    for (Arm a : kArms) {
      IntersectionSpec s;
      s.traffic = side;
      s.ego_approach = a;
      const Intersection x{s};
      const TurnPaths tp = x.ego_paths();
      EXPECT_NEAR(tp.zone.L_m, 12.75, 1e-12) << to_string(a);
      for (const auto& p : tp.candidates) expect_on_lane_heading_along(p, x.ego_turn().exit);
    }
  }
}

TEST(Intersection, RandomLayoutsGiveValidPaths) {
  // Property over seeded random layouts: L is the stop line plus the target lane's offset.
  std::mt19937_64 rng(99);
  std::uniform_int_distribution<int> lanes(1, 3);
  std::uniform_real_distribution<double> width(3.0, 4.0);
  for (int trial = 0; trial < 200; ++trial) {
    IntersectionSpec s;
    for (Arm a : kArms) s.arm(a) = {lanes(rng), lanes(rng), width(rng), std::nullopt};
    s.traffic = trial % 2 ? TrafficSide::left : TrafficSide::right;
    s.ego_approach = kArms[static_cast<std::size_t>(trial % 4)];
    s.paths.min_turn_radius_m = 1.0;  // small layouts: the radius check has its own test
    const Intersection x{s};
    const Arm target = Intersection::exit_arm(s.ego_approach, x.crossing_turn());
    const TurnPaths tp = x.ego_paths();
    EXPECT_NEAR(tp.zone.L_m, x.stop_line_m(s.ego_approach) + 0.5 * s.arm(target).lane_width_m, 1e-9);
    for (const auto& p : tp.candidates) expect_on_lane_heading_along(p, x.ego_turn().exit);
    EXPECT_FALSE(x.routes().empty());
  }
}

void expect_invalid(const IntersectionSpec& s, const std::string& fragment) {
  const std::string m = ctp::testing::error_message([&] { Intersection x{s}; });
  EXPECT_NE(m.find(fragment), std::string::npos) << m;
}

TEST(Intersection, BadInputNamesTheField) {
  IntersectionSpec s;
  s.arm(Arm::east).lane_width_m = -3.5;
  expect_invalid(s, "arms.east.lane_width_m = -3.5: expected 2 to 6 m");
  s = {};
  s.arm(Arm::north).lanes_in = -1;
  expect_invalid(s, "arms.north.lanes_in = -1");
  s = {};
  s.arm(Arm::south).stop_line_m = 5.0;
  expect_invalid(s, "arms.south.stop_line_m = 5: expected at least 7 m");
  s = {};
  s.arm(Arm::west).lanes_out = 0;
  expect_invalid(s, "ego.target_lane = 0: the west arm, where the turn leads, has 0 outbound lane(s)");
  s = {};
  s.ego_lane = 2;
  expect_invalid(s, "ego.lane = 2");
  s = {};
  s.arm(s.ego_approach).lanes_in = 0;
  expect_invalid(s, "lanes_in = 0: the ego approaches on the south arm, which needs at least one inbound lane");
  s = {};
  s.paths.ratios = {0.5, 0.3};
  expect_invalid(s, "paths.ratios[1] = 0.3");
  // Lengths of kilometres are mistakes (sampled finely, they ran out of memory).
  s = {};
  s.arm_length_m = 1e9;
  expect_invalid(s, "arm_length_m = 1e+09: expected 1 to 1000 m");
  s = {};
  s.stop_line_setback_m = 1e12;
  expect_invalid(s, "stop_line_setback_m = 1e+12: expected 0 to 100 m");
  s = {};
  s.paths.goal_beyond_exit_m = 1e9;
  expect_invalid(s, "paths.goal_beyond_exit_m = 1e+09: expected 0 to 1000 m");
}

TEST(Intersection, TooSmallForTheRatiosIsAGeometryError) {
  IntersectionSpec s;
  for (Arm a : kArms) s.arm(a) = {1, 1, 3.0, std::nullopt};
  s.stop_line_setback_m = 0.5;  // L = 3.5 + 1.5 = 5: (1 - 0.6) * 5 = 2 m < 4.5 m
  const Intersection x{s};
  EXPECT_THROW((void)x.ego_paths(), GeometryError);
}


// A measured site (as built from a map): the intersection answers from its geometry.
namespace site_tests {

IntersectionSpec site_spec() {
  // The default intersection's ego turn and two of its routes, given as measured geometry.
  const Intersection parametric{IntersectionSpec{}};
  auto g = std::make_shared<SiteGeometry>();
  g->source = "hand-made site";
  g->ego_turn = parametric.ego_turn();
  g->arm_names[static_cast<int>(Arm::south)] = "N";
  g->arm_names[static_cast<int>(Arm::north)] = "S";
  g->routes[static_cast<int>(Arm::north)][static_cast<int>(Intention::straight)] =
      parametric.route_from(Arm::north, 0, Intention::straight).path;
  g->routes[static_cast<int>(Arm::north)][static_cast<int>(Intention::right)] =
      parametric.route_from(Arm::north, 0, Intention::right).path;
  g->surfaces.push_back({Vec2{0, 0}, Vec2{1, 0}, Vec2{1, 1}, Vec2{0, 1}});
  g->markings.push_back({Marking::Kind::stop_line, Vec2{0, 0}, Vec2{1, 0}});
  IntersectionSpec s;
  s.name = "site";
  s.ego_approach = Arm::south;
  s.site = g;
  return s;
}

TEST(Site, AnswersFromItsGeometry) {
  const Intersection parametric{IntersectionSpec{}};
  const Intersection x{site_spec()};
  ASSERT_NE(x.site(), nullptr);
  EXPECT_EQ(parametric.site(), nullptr);
  // The same turn gives the same candidate paths.
  const TurnPaths a = parametric.ego_paths();
  const TurnPaths b = x.ego_paths();
  ASSERT_EQ(a.candidates.size(), b.candidates.size());
  for (std::size_t i = 0; i < a.candidates.size(); ++i) EXPECT_DOUBLE_EQ(a.candidates[i].length_m(), b.candidates[i].length_m());
  EXPECT_TRUE(x.has_route(Arm::north, Intention::straight));
  EXPECT_TRUE(x.has_route(Arm::north, Intention::right));
  EXPECT_FALSE(x.has_route(Arm::north, Intention::left));
  EXPECT_FALSE(x.has_route(Arm::east, Intention::straight));
  const Route r = x.route_from(Arm::north, 0, Intention::straight);
  EXPECT_EQ(r.name, "oncoming_north_straight");
  EXPECT_DOUBLE_EQ(r.path.length_m(), parametric.route_from(Arm::north, 0, Intention::straight).path.length_m());
  EXPECT_EQ(x.routes().size(), 2u);
  EXPECT_EQ(x.road_surfaces().size(), 1u);
  EXPECT_EQ(x.markings().size(), 1u);
}

TEST(Site, MissingRoutesAndLanesAreClearErrors) {
  const Intersection x{site_spec()};
  try {
    (void)x.route_from(Arm::north, 0, Intention::left);
    FAIL() << "expected an error";
  } catch (const InvalidInputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("no left movement from the north arm (approach S of hand-made site)"), std::string::npos) << m;
    EXPECT_NE(m.find("it has straight, right"), std::string::npos) << m;
  }
  EXPECT_THROW((void)x.route_from(Arm::north, 1, Intention::straight), InvalidInputError);
  try {
    (void)x.route_from(Arm::west, 0, Intention::straight);
    FAIL() << "expected an error";
  } catch (const InvalidInputError& e) {
    EXPECT_NE(std::string(e.what()).find("west arm (no approach of hand-made site)"), std::string::npos) << e.what();
  }
}

TEST(Site, ValidationNamesWhatIsWrong) {
  IntersectionSpec s = site_spec();
  s.ego_approach = Arm::east;  // not an arm of the site
  EXPECT_THROW(Intersection{s}, InvalidInputError);
  s = site_spec();
  s.traffic = TrafficSide::left;
  EXPECT_THROW(Intersection{s}, InvalidInputError);
  s = site_spec();
  s.paths.ratios = {0.5, 0.4};
  EXPECT_THROW(Intersection{s}, InvalidInputError);
}

}  // namespace site_tests

}  // namespace
}  // namespace ctp::intersection
