// Planner profiles as the files and sweeps give them: `planner.profile` in a scenario (fields beside
// it override it) and `profile` per planner in a sweep.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "ctp/common/error.h"
#include "ctp/common/testing/error_message.h"
#include "ctp/eval/sweep.h"
#include "ctp/io/scenario_file.h"
#include "ctp/io/sweep_file.h"
#include "ctp/leftturn/profile.h"

namespace ctp::io {
namespace {

eval::Scenario scenario_from(const std::string& text) {
  return parse_scenario(YamlValue::load_string(text, "test.yaml"), CTP_SOURCE_DIR);
}

std::string error_of(const std::string& text) {
  return ctp::testing::error_message([&] { return scenario_from(text); });
}

TEST(Profile, PaperIsThePapersActionsAndPathsWithNoComfortRule) {
  const eval::Scenario s = scenario_from("name: p\nplanner: {profile: paper}\n");
  const leftturn::ModelParams& m = s.planner.model;
  EXPECT_EQ(m.accelerations_mps2, (std::vector<double>{-4, -3, -2, -1, 0, 1, 2, 3, 4}));
  EXPECT_EQ(m.jerk_mps3, 0.0);
  EXPECT_EQ(m.emergency_brake_mps2, 0.0);
  EXPECT_EQ(m.yaw_rate_max_rps, 0.0);
  EXPECT_EQ(s.intersection.paths.transition_m, 0.0);
  EXPECT_EQ(s.planner.shield.keep_options_brake_mps2, 0.0);
  EXPECT_FALSE(s.planner.shield.clear_region);
  EXPECT_EQ(s.planner.shield.move_off_below_mps, 0.0);
  EXPECT_EQ(s.planner.shield.observed_accel_max_mps2, 0.0);
}

TEST(Profile, PaperIsTheDefaultAndFieldsBesideAProfileOverrideIt) {
  const eval::Scenario plain = scenario_from("name: p\n");
  const eval::Scenario paper = scenario_from("name: p\nplanner: {profile: paper}\n");
  EXPECT_EQ(eval::to_json(plain)["planner"], eval::to_json(paper)["planner"]);
  EXPECT_EQ(eval::to_json(plain)["intersection"], eval::to_json(paper)["intersection"]);
  const eval::Scenario comfort = scenario_from("name: p\nplanner: {profile: comfort}\n");
  EXPECT_GT(comfort.planner.model.jerk_mps3, 0.0);
  EXPECT_GT(comfort.planner.model.emergency_brake_mps2, 0.0);
  EXPECT_EQ(comfort.planner.model.accelerations_mps2.back(), 2.0);
  EXPECT_GT(comfort.intersection.paths.transition_m, 0.0);
  EXPECT_TRUE(comfort.planner.shield.clear_region);
  EXPECT_GT(comfort.planner.shield.keep_options_brake_mps2, 0.0);
  const eval::Scenario mixed = scenario_from("name: p\nplanner: {profile: comfort, model: {jerk_mps3: 3}}\n");
  EXPECT_EQ(mixed.planner.model.jerk_mps3, 3.0);
  EXPECT_GT(mixed.planner.model.emergency_brake_mps2, 0.0);
}

TEST(Profile, AnUnknownProfileNamesTheFileLineAndChoices) {
  const std::string e = error_of("name: p\nplanner:\n  profile: gentle\n");
  EXPECT_NE(e.find("test.yaml:3"), std::string::npos) << e;
  EXPECT_NE(e.find("gentle"), std::string::npos) << e;
  EXPECT_NE(e.find("comfort or paper"), std::string::npos) << e;
}

TEST(Profile, ASweepChoosesItPerPlannerAndAppliesItOverEachIntersection) {
  const char* text = R"(
name: prof
seed: 3
mode: grid
repeats: 1
planners:
  - {name: comfort, kind: pomdp, profile: comfort}
  - {name: paper, kind: pomdp}
  - {name: gap, kind: gap_acceptance, profile: comfort}
scenarios:
  intersections: [data/intersections/default.yaml]
  oncoming: [1]
  intentions: [straight]
  speeds_mps: [8]
  gaps_m: [30]
  behaviours: [constant_speed]
planner:
  budget: {iterations: 20}
)";
  const eval::SweepSpec s = parse_sweep(YamlValue::load_string(text, "s.yaml"), CTP_SOURCE_DIR);
  const eval::EpisodeSpec a = eval::make_episode(s, 0), b = eval::make_episode(s, 1);
  EXPECT_GT(a.scenario_def.intersection.paths.transition_m, 0.0);
  EXPECT_EQ(b.scenario_def.intersection.paths.transition_m, 0.0);
  EXPECT_EQ(b.scenario_def.planner.model.jerk_mps3, 0.0);
  EXPECT_EQ(a.scenario_def.planner.model.jerk_mps3, leftturn::comfort_model().jerk_mps3);
  EXPECT_TRUE(std::isinf(eval::rule_ego(b.scenario_def.planner).limits.jerk_mps3));  // the paper's: commands at once
  // A rule-based planner drives the same ego: the profile gives it the comfort controller and paths.
  const eval::EpisodeSpec g = eval::make_episode(s, 2);
  EXPECT_GT(g.scenario_def.intersection.paths.transition_m, 0.0);
  EXPECT_EQ(eval::rule_ego(g.scenario_def.planner).limits.jerk_mps3, leftturn::comfort_model().jerk_mps3);
  // The base planner has no profile of its own: it would not reach the intersections' paths.
  const std::string bad = std::string(text).replace(std::string(text).find("  budget"), 0, "  profile: paper\n");
  EXPECT_THROW((void)parse_sweep(YamlValue::load_string(bad, "s.yaml"), CTP_SOURCE_DIR), InvalidInputError);
}

}  // namespace
}  // namespace ctp::io
