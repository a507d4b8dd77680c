// Closed-loop safety and behaviour of the planner: the shipped scenarios, a seeded sweep of random
// scenarios, and the paper's qualitative claims. Iteration budgets keep these deterministic.

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

#include "ctp/common/testing/interaction_data.h"
#include "ctp/io/scenario_file.h"
#include "ctp/leftturn/profile.h"
#include "ctp/pomdp/rng.h"
#include "ctp/eval/scenario.h"

namespace ctp::io {
namespace {

#if defined(__SANITIZE_ADDRESS__)
constexpr int kRandomScenarios = 20;  // the sanitizer build runs ~10x slower: a shorter sweep
#else
constexpr int kRandomScenarios = 200;
#endif

std::string scenario_path(const std::string& name) { return std::string(CTP_SOURCE_DIR) + "/data/scenarios/" + name + ".yaml"; }

// Two seeds at 400 iterations per decision (deterministic): the goal, never closer than the safe distance.
void expect_goal_at_a_safe_distance(eval::Scenario s, const std::string& name) {
  s.budget = {400, 0.0};
  for (std::uint64_t seed : {1ULL, 2ULL}) {
    s.seed = seed;
    const sim::EpisodeResult r = eval::run_scenario(s);
    EXPECT_EQ(r.metrics.outcome, sim::Outcome::goal) << name << " seed " << seed;
    EXPECT_FALSE(r.metrics.too_close) << name << " seed " << seed << ": min distance " << r.metrics.min_distance_m.value_or(-1.0);
  }
}

TEST(ShippedScenarios, NeverCollideNorComeCloserThanTheSafeDistance) {
  int n = 0;
  for (const auto& entry : std::filesystem::directory_iterator(std::string(CTP_SOURCE_DIR) + "/data/scenarios")) {
    if (entry.path().extension() != ".yaml") continue;
    expect_goal_at_a_safe_distance(load_scenario_file(entry.path().string()), entry.path().filename().string());
    ++n;
  }
  EXPECT_GE(n, 10) << "shipped scenarios found in data/scenarios";
}

// The shipped scenarios on real Lanelet2 maps (data/scenarios/maps/): the maps are read from
// $CTP_DATA_DIR or ../shared/data beside the repository, never shipped.
TEST(ShippedMapScenarios, NeverCollideNorComeCloserThanTheSafeDistance) {
  if (const std::string why = ctp::testing::missing_interaction_data({"maps"}); !why.empty()) {
    GTEST_SKIP() << why << ": the map scenarios are not run";
  }
  int n = 0;
  for (const auto& entry : std::filesystem::directory_iterator(std::string(CTP_SOURCE_DIR) + "/data/scenarios/maps")) {
    if (entry.path().extension() != ".yaml") continue;
    const eval::Scenario s = load_scenario_file(entry.path().string());
    ASSERT_NE(s.intersection.site, nullptr) << entry.path().filename();
    expect_goal_at_a_safe_distance(s, entry.path().filename().string());
    ++n;
  }
  EXPECT_GE(n, 3);
}

// The scenarios of the paper's Fig. 5 state the paper's planner; every other shipped scenario,
// the main job's default.yaml among them, runs the default (the comfort profile).
TEST(ShippedScenarios, TheFigureFiveCasesStateThePapersPlannerTheOthersRunTheDefault) {
  for (const char* name : {"going_straight", "going_straight_baseline", "turning_right_fast", "turning_right_slow"}) {
    const eval::Scenario s = load_scenario_file(scenario_path(name));
    EXPECT_EQ(s.planner.model.accelerations_mps2, leftturn::paper_model().accelerations_mps2) << name;
    EXPECT_EQ(s.planner.model.jerk_mps3, 0.0) << name;
    EXPECT_FALSE(s.intersection.paths.road_geometry_path) << name;
  }
  for (const char* name : {"default", "no_traffic", "turning_left", "two_vehicles", "four_vehicles", "late_vehicle"}) {
    const eval::Scenario s = load_scenario_file(scenario_path(name));
    EXPECT_EQ(s.planner.model.accelerations_mps2, leftturn::ModelParams{}.accelerations_mps2) << name;
    EXPECT_EQ(s.planner.model.jerk_mps3, leftturn::ModelParams{}.jerk_mps3) << name;
    EXPECT_TRUE(s.intersection.paths.road_geometry_path) << name;
  }
}

TEST(RandomScenarios, SeededSweepIsSafe) {
  pomdp::Rng rng(20261212);
  int goals = 0;
  for (int k = 0; k < kRandomScenarios; ++k) {
    eval::Scenario s;
    s.name = "random" + std::to_string(k);
    s.budget = {200, 0.0};
    s.seed = static_cast<std::uint64_t>(k) + 1;
    s.ego.distance_m = 10.0 + 15.0 * rng.uniform();
    s.ego.speed_mps = 2.0 + 6.0 * rng.uniform();
    const int n = 1 + static_cast<int>(rng.below(2));
    double gap = 0.0;
    for (int i = 0; i < n; ++i) {
      sim::OncomingSpec o;
      o.approach = intersection::Arm::north;
      o.lane = 0;
      o.intention = intersection::kIntentions[rng.below(3)];
      o.speed_mps = 5.0 + 7.0 * rng.uniform();
      gap += 5.0 + 35.0 * rng.uniform();
      o.distance_m = gap;
      s.oncoming.push_back(o);
    }
    const sim::EpisodeResult r = eval::run_scenario(s);
    ASSERT_NE(r.metrics.outcome, sim::Outcome::collision) << s.name;
    EXPECT_FALSE(r.metrics.too_close) << s.name << ": min distance " << r.metrics.min_distance_m.value_or(-1.0);
    goals += r.metrics.outcome == sim::Outcome::goal ? 1 : 0;
  }
  EXPECT_EQ(goals, kRandomScenarios);  // and every one of them gets through within the time limit
}

// A shipped going-straight scenario with its vehicle starting `distance_m` out, at 3000 iterations
// per decision (deterministic), with the paper's planner (its actions and paths).
eval::Scenario going_straight_from(const std::string& name, double distance_m) {
  eval::Scenario s = load_scenario_file(scenario_path(name));
  leftturn::apply_profile(leftturn::Profile::paper, s.planner, s.intersection.paths);
  s.oncoming.at(0).distance_m = distance_m;
  s.budget = {3000, 0.0};
  return s;
}

// The paper's path choice behind a straight-going vehicle: when the ego has to wait for it inside
// the intersection (the vehicle starts 40 m out instead of the shipped scenario's 28 m), it creeps
// past the earlier CTPs, takes the furthest one, and passes sooner than on the baseline path.
TEST(PaperBehaviour, WaitingBehindAStraightGoingVehicleTakesTheFurthestCtp) {
  const sim::EpisodeResult ctp = eval::run_scenario(going_straight_from("going_straight", 40.0));
  ASSERT_EQ(ctp.metrics.outcome, sim::Outcome::goal);
  EXPECT_EQ(ctp.metrics.path_name, "ctp3");
  EXPECT_FALSE(ctp.metrics.too_close);
  eval::Scenario b = going_straight_from("going_straight_baseline", 40.0);
  b.seed = 2;  // seed 1 goes first (before the vehicle); seed 2 waits for it, like the CTP ego
  const sim::EpisodeResult base = eval::run_scenario(b);
  ASSERT_EQ(base.metrics.outcome, sim::Outcome::goal);
  ASSERT_TRUE(ctp.metrics.time_to_pass_s && base.metrics.time_to_pass_s);
  EXPECT_LT(*ctp.metrics.time_to_pass_s, *base.metrics.time_to_pass_s);
}

// With the way clear whatever the oncoming vehicle intends, the ego commits before its intention
// is known (it goes first instead of waiting for the belief to resolve).
TEST(PaperBehaviour, GoesFirstWhenTheWayIsClearWhateverTheIntention) {
  const sim::EpisodeResult r = eval::run_scenario(going_straight_from("going_straight", 60.0));
  ASSERT_EQ(r.metrics.outcome, sim::Outcome::goal);
  ASSERT_TRUE(r.metrics.time_to_pass_s.has_value());
  EXPECT_LT(*r.metrics.time_to_pass_s, 7.0);
  int commit = -1;
  for (std::size_t i = 0; i < r.steps.size() && commit < 0; ++i) {
    if (r.steps[i].decision.path >= 0) commit = static_cast<int>(i);
  }
  ASSERT_GE(commit, 0);
  const auto& b = r.steps[static_cast<std::size_t>(commit)].vehicles.at(0).belief;
  EXPECT_LT(std::max({b[0], b[1], b[2]}), 0.9);  // committed while the intention was unresolved
}

// The paper's planner (the shipped one, slower into the turn, finds the way clear to go first here).
TEST(PaperBehaviour, CreepsWhileTheIntentionIsUnknownThenCommits) {
  eval::Scenario s = load_scenario_file(scenario_path("going_straight"));
  leftturn::apply_profile(leftturn::Profile::paper, s.planner, s.intersection.paths);
  s.budget = {400, 0.0};
  const sim::EpisodeResult r = eval::run_scenario(s);
  ASSERT_EQ(r.metrics.outcome, sim::Outcome::goal);
  // While the oncoming vehicle's intention is unresolved (max belief < 0.9), the ego is slower
  // than it started and has not committed to a path.
  bool slowed = false;
  int first_commit = -1;
  int resolved = -1;
  for (std::size_t i = 0; i < r.steps.size(); ++i) {
    const auto& st = r.steps[i];
    const auto& b = st.vehicles[0].belief;
    const double pmax = std::max({b[0], b[1], b[2]});
    if (resolved < 0 && pmax > 0.9) resolved = static_cast<int>(i);
    if (resolved < 0 && st.ego_v_mps < s.ego.speed_mps - 1.0) slowed = true;
    if (first_commit < 0 && st.decision.path >= 0) first_commit = static_cast<int>(i);
  }
  EXPECT_TRUE(slowed);
  ASSERT_GE(resolved, 0);
  EXPECT_GE(first_commit, resolved);
}

}  // namespace
}  // namespace ctp::io
