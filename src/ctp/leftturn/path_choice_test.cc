// The path choice at the road-geometry CTP (path_choice.h) on the paper's intersection with the
// road-geometry quarter circle as path 0: the yielding policy's time to pass, and the two expected
// times the planner weighs, against what they are made of. The closed-loop choice the planner then
// makes: eval/path_choice_test.cc.
#include "ctp/leftturn/path_choice.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "ctp/leftturn/planner.h"
#include "ctp/leftturn/profile.h"

namespace ctp::leftturn {
namespace {

intersection::IntersectionSpec road_geometry_spec() {
  intersection::IntersectionSpec s;
  s.paths.transition_m = 0.0;
  s.paths.road_geometry_path = true;
  return s;
}

struct Fixture {
  Fixture() : scene{x, scene::PathFamily::ctp, {}, ego_limits(paper_model())}, model{scene, paper_model(), &belief} {}
  intersection::Intersection x{road_geometry_spec()};
  scene::Scene scene;
  RootBelief belief{};
  Model model;
  static constexpr int kHorizon = 40;

  State ego(double s_m, double v_mps) const {
    State s;
    s.ego_s_m = s_m;
    s.ego_v_mps = v_mps;
    return s;
  }
  /// Adds a vehicle on the north approach at `s_m` of its routes, tracked with `prior`.
  void add_vehicle(IntentionFilter& f, double s_m, double v_mps, std::array<double, scene::kNumIntentions> prior) {
    const int i = scene.add_vehicle(intersection::Arm::north, 0);
    f.add(scene, i, scene.other(i).routes[1].point_at(s_m), v_mps, prior);
  }
  /// The state `base` (which counts vehicle i) with vehicle i of `f` at intention k.
  static State with(const IntentionFilter& f, State base, int i, int k) {
    const VehicleTrack& t = f.track(i);
    const auto ku = static_cast<std::size_t>(k);
    base.others[static_cast<std::size_t>(i)] = {static_cast<float>(t.s_m[ku]), static_cast<float>(t.v_mps), static_cast<std::uint8_t>(k)};
    return base;
  }
  /// The best later CTP's time for `s` (the road-geometry path's when every later CTP is behind).
  double later(State s) const {
    const double rg = (s.path = 0, yielding_pass_time_s(model, s, kHorizon));
    double best = std::numeric_limits<double>::infinity();
    for (int p = 1; p < scene.num_paths(); ++p) {
      if (scene.ego_path(p).turn_s_m < s.ego_s_m) continue;
      s.path = static_cast<std::int8_t>(p);
      best = std::min(best, yielding_pass_time_s(model, s, kHorizon));
    }
    return std::isfinite(best) ? best : rg;
  }
};

TEST(PathChoice, PathZeroIsTheRoadGeometryPathAndTheLaterOnesTurnLater) {
  Fixture f;
  ASSERT_GE(f.scene.num_paths(), 3);
  EXPECT_EQ(f.scene.ego_path(0).turn_s_m, 0.0);
  for (int p = 1; p < f.scene.num_paths(); ++p) EXPECT_GT(f.scene.ego_path(p).turn_s_m, 0.0) << p;
}

// Alone, the time to pass is 0 at or past the exit, grows the farther back the ego starts, and is
// never shorter than the distance at the model's top speed.
TEST(PathChoice, AloneTheYieldingPassTimeGrowsWithTheDistanceToTheExit) {
  Fixture f;
  for (int p = 0; p < f.scene.num_paths(); ++p) {
    State s = f.ego(0.0, 0.0);
    s.path = static_cast<std::int8_t>(p);
    const double exit_m = f.scene.ego_path(p).exit_s_m;
    s.ego_s_m = exit_m;
    EXPECT_EQ(yielding_pass_time_s(f.model, s, Fixture::kHorizon), 0.0);
    double last = 0.0;
    for (double back_m : {1.0, 5.0, 10.0, 20.0, 30.0}) {
      s.ego_s_m = exit_m - back_m;
      s.ego_v_mps = 6.0;
      const double t = yielding_pass_time_s(f.model, s, Fixture::kHorizon);
      EXPECT_GE(t, last) << "path " << p << ", " << back_m << " m back";
      EXPECT_GE(t + f.model.params().step_s, back_m / f.model.params().max_speed_mps) << p;
      last = t;
    }
  }
}

// Without vehicles the one hypothesis is the ego's state: the road-geometry time is path 0's, the
// later one the best later CTP's still ahead, and the road-geometry path's once every CTP is behind.
TEST(PathChoice, WithoutVehiclesTheChoiceIsTheEgosOwnTimes) {
  Fixture f;
  const IntentionFilter none;
  for (double ego_s : {-20.0, -5.0, 0.5}) {
    const State base = f.ego(ego_s, 6.0);
    const RoadGeometryChoice c = road_geometry_choice(f.model, none, base, 0.01, 8, Fixture::kHorizon);
    State s = base;
    s.path = 0;
    EXPECT_DOUBLE_EQ(c.road_geometry_s, yielding_pass_time_s(f.model, s, Fixture::kHorizon)) << ego_s;
    EXPECT_DOUBLE_EQ(c.later_s, f.later(base)) << ego_s;
  }
  const double past_every_ctp = f.scene.ego_path(f.scene.num_paths() - 1).turn_s_m + 0.5;
  const RoadGeometryChoice c = road_geometry_choice(f.model, none, f.ego(past_every_ctp, 6.0), 0.01, 8, Fixture::kHorizon);
  EXPECT_DOUBLE_EQ(c.later_s, c.road_geometry_s);
}

// With one vehicle, each time is the belief-weighted mean over its intentions; an intention below
// min_prob is left out and the rest renormalised; a cap of one hypothesis keeps the most probable.
TEST(PathChoice, TheTimesAreTheBeliefWeightedMeansOverTheHypotheses) {
  Fixture f;
  IntentionFilter filter;
  f.add_vehicle(filter, -25.0, 8.0, {0.2, 0.5, 0.3});
  State base = f.ego(-15.0, 6.0);
  base.n_others = 1;
  const VehicleTrack& t = filter.track(0);
  auto expect = [&](double min_prob, int cap) {
    std::vector<std::pair<double, int>> hs;  // (probability, intention), most probable first
    for (int k = 0; k < scene::kNumIntentions; ++k) {
      if (t.p[static_cast<std::size_t>(k)] >= min_prob) hs.emplace_back(t.p[static_cast<std::size_t>(k)], k);
    }
    std::stable_sort(hs.begin(), hs.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
    hs.resize(std::min(hs.size(), static_cast<std::size_t>(cap)));
    double rg = 0.0, later = 0.0, total = 0.0;
    for (const auto& [p, k] : hs) {
      State s = Fixture::with(filter, base, 0, k);
      later += p * f.later(s);
      s.path = 0;
      rg += p * yielding_pass_time_s(f.model, s, Fixture::kHorizon);
      total += p;
    }
    const RoadGeometryChoice c = road_geometry_choice(f.model, filter, base, min_prob, cap, Fixture::kHorizon);
    EXPECT_NEAR(c.road_geometry_s, rg / total, 1e-9) << min_prob << " " << cap;
    EXPECT_NEAR(c.later_s, later / total, 1e-9) << min_prob << " " << cap;
  };
  // The vehicle matters: going straight it holds the ego back longer than turning right.
  State straight = Fixture::with(filter, base, 0, 1), right = Fixture::with(filter, base, 0, 2);
  straight.path = right.path = 0;
  EXPECT_GT(yielding_pass_time_s(f.model, straight, Fixture::kHorizon), yielding_pass_time_s(f.model, right, Fixture::kHorizon));
  expect(0.01, 8);
  expect(0.25, 8);  // left (0.2) left out
  expect(0.01, 1);  // straight alone
}

}  // namespace
}  // namespace ctp::leftturn
