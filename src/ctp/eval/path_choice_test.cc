// Which candidate path the planner takes in constructed situations (the paper's path-choice
// table), with the road-geometry quarter circle among its candidates (`ctp1`, ratio 0), and that
// with no oncoming vehicle it is never slower than the road-geometry path alone. Iteration budgets
// keep every episode deterministic; each runs in well under a second.

#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "ctp/eval/scenario.h"
#include "ctp/leftturn/profile.h"

namespace ctp::eval {
namespace {

/// The default intersection, the paper's planner with the road-geometry path among its candidates
/// and the path choice that weighs the candidates' times to pass (paths.road_geometry_path,
/// planner.commit_road_geometry_margin_s: the comfort profile's).
Scenario situation(double ego_distance_m, double ego_speed_mps, std::vector<sim::OncomingSpec> oncoming, scene::PathFamily paths) {
  Scenario s;
  leftturn::apply_profile(leftturn::Profile::paper, s.planner, s.intersection.paths);
  s.intersection.paths.road_geometry_path = true;
  s.planner.commit.road_geometry_margin_s = 0.0;
  s.planner.paths = paths;
  s.ego.distance_m = ego_distance_m;
  s.ego.speed_mps = ego_speed_mps;
  s.oncoming = std::move(oncoming);
  s.budget = {500, 0.0};
  s.world.time_limit_s = 40.0;
  return s;
}

sim::OncomingSpec vehicle(intersection::Intention intention, double distance_m, double speed_mps) {
  sim::OncomingSpec o;
  o.approach = intersection::Arm::north;
  o.lane = 0;
  o.intention = intention;
  o.distance_m = distance_m;
  o.speed_mps = speed_mps;
  return o;
}

struct Pass {
  std::string path;
  double ttp_s = 0.0;
};

Pass run(const Scenario& s) {
  const sim::EpisodeResult r = run_scenario(s);
  EXPECT_EQ(r.metrics.outcome, sim::Outcome::goal) << s.name;
  EXPECT_FALSE(r.metrics.too_close) << s.name;
  return {r.metrics.path_name, r.metrics.time_to_pass_s.value_or(1e9)};
}

// With no oncoming vehicle the road-geometry path is the quickest (its wide arc allows the highest
// curve speed): the planner takes it and passes no later than the planner that has only it, from
// any start the sweeps use.
TEST(PathChoice, WithNoVehicleTheRoadGeometryPathIsTakenAndNeverSlower) {
  for (double distance : {10.0, 20.0, 30.0}) {
    for (double speed : {4.0, 6.0, 8.0}) {
      const Pass ours = run(situation(distance, speed, {}, scene::PathFamily::ctp));
      const Pass base = run(situation(distance, speed, {}, scene::PathFamily::baseline));
      EXPECT_EQ(ours.path, "ctp1") << distance << " m, " << speed << " m/s";
      EXPECT_LE(ours.ttp_s, base.ttp_s + 0.1) << distance << " m, " << speed << " m/s";
    }
  }
}

// The table: the situation, the paths the planner may take in it, and whether waiting further
// must pay (ours sooner than the road-geometry path alone by more than a tie).
struct Case {
  std::string name;
  sim::OncomingSpec other;
  std::vector<std::string> paths;
  bool gains = false;
};

TEST(PathChoice, ThePaperTableWithTheRoadGeometryPath) {
  using intersection::Intention;
  const Case cases[] = {
      // Far enough to go first whatever it intends: the quickest path, the road-geometry one.
      {"a vehicle far out", vehicle(Intention::straight, 70.0, 8.0), {"ctp1"}},
      // Going straight, close enough that the ego must wait inside the intersection: it creeps
      // past the earlier CTPs, turns at the furthest and passes sooner (the paper's Fig. 5 (c)).
      {"close, going straight", vehicle(Intention::straight, 36.0, 8.0), {"ctp4"}, true},
      // A fast right-turner clears the way soon: an early, short path (the paper's Fig. 5 (a)).
      {"a fast right-turner", vehicle(Intention::right, 28.0, 10.0), {"ctp1", "ctp2"}},
  };
  for (const Case& c : cases) {
    Scenario s = situation(20.0, 6.0, {c.other}, scene::PathFamily::ctp);
    s.name = c.name;
    const Pass ours = run(s);
    s.planner.paths = scene::PathFamily::baseline;
    const Pass base = run(s);
    EXPECT_NE(std::find(c.paths.begin(), c.paths.end(), ours.path), c.paths.end()) << c.name << ": took " << ours.path;
    EXPECT_LE(ours.ttp_s, base.ttp_s + 0.1) << c.name;
    if (c.gains) {
      EXPECT_LT(ours.ttp_s, base.ttp_s - 0.1) << c.name;
    }
  }
}

// The paper's baseline (`paths: stop_line`) behind a straight-going vehicle that blocks the turn
// (the ego 10 m out at 6 m/s, the vehicle 15 m out at 6 m/s): it stops before its stop line, where
// the road-geometry baseline pulls in to its path's first conflict, and passes no sooner.
TEST(PathChoice, TheStopLineBaselineWaitsAtItsStopLine) {
  auto stop_s = [](const sim::EpisodeResult& r) {
    for (const sim::StepRecord& st : r.steps) {
      if (st.ego_v_mps < 0.3) return st.ego_s_m;
    }
    return 1e9;
  };
  std::vector<sim::EpisodeResult> runs;
  for (scene::PathFamily f : {scene::PathFamily::stop_line, scene::PathFamily::baseline}) {
    Scenario s = situation(10.0, 6.0, {vehicle(intersection::Intention::straight, 15.0, 6.0)}, f);
    runs.push_back(run_scenario(s));
    ASSERT_EQ(runs.back().metrics.outcome, sim::Outcome::goal);
    EXPECT_EQ(runs.back().metrics.path_name, "baseline");
  }
  const double half_length_m = 0.5 * Scenario{}.ego.size.length_m;
  EXPECT_LE(stop_s(runs[0]), -half_length_m + 0.1);
  EXPECT_GT(stop_s(runs[1]), -half_length_m + 0.5);
  EXPECT_GE(*runs[0].metrics.time_to_pass_s, *runs[1].metrics.time_to_pass_s - 0.1);
}

}  // namespace
}  // namespace ctp::eval
