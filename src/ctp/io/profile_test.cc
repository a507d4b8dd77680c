// Planner profiles as the files and sweeps give them: `planner.profile` in a scenario (fields beside
// it override it) and `profile` per planner in a sweep.
#include <gtest/gtest.h>

#include <cmath>
#include <optional>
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

// "The default" and "comfort" are one thing: a file without a profile resolves to every value the
// comfort profile sets, in the planner and in the intersection's paths, and the paper profile
// differs from it in each of the fields it sets.
TEST(Profile, ComfortIsTheDefaultAndFieldsBesideAProfileOverrideIt) {
  const eval::Scenario plain = scenario_from("name: p\n");
  const eval::Scenario comfort = scenario_from("name: p\nplanner: {profile: comfort}\n");
  EXPECT_EQ(eval::to_json(plain)["planner"], eval::to_json(comfort)["planner"]);
  EXPECT_EQ(eval::to_json(plain)["intersection"], eval::to_json(comfort)["intersection"]);
  EXPECT_GT(plain.planner.model.jerk_mps3, 0.0);
  EXPECT_GT(plain.planner.model.emergency_brake_mps2, 0.0);
  EXPECT_EQ(plain.planner.model.accelerations_mps2.back(), 2.0);
  EXPECT_GT(plain.intersection.paths.transition_m, 0.0);
  EXPECT_TRUE(plain.intersection.paths.road_geometry_path);
  EXPECT_TRUE(plain.planner.shield.clear_region);
  EXPECT_GT(plain.planner.shield.keep_options_brake_mps2, 0.0);
  EXPECT_EQ(plain.planner.commit.road_geometry_margin_s, std::optional<double>(0.0));
  const eval::Scenario paper = scenario_from("name: p\nplanner: {profile: paper}\n");
  EXPECT_NE(eval::to_json(plain)["planner"], eval::to_json(paper)["planner"]);
  const eval::Scenario mixed = scenario_from("name: p\nplanner: {profile: paper, model: {jerk_mps3: 3}}\n");
  EXPECT_EQ(mixed.planner.model.jerk_mps3, 3.0);
  EXPECT_EQ(mixed.planner.model.accelerations_mps2.back(), 4.0);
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
  - {name: comfort, kind: pomdp}
  - {name: paper, kind: pomdp, profile: paper}
  - {name: gap, kind: gap_acceptance}
  - {name: gap_paper, kind: gap_acceptance, profile: paper}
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
  // A rule-based planner drives the same ego: by default the comfort controller and paths, under
  // the paper profile the paper's.
  const eval::EpisodeSpec g = eval::make_episode(s, 2), gp = eval::make_episode(s, 3);
  EXPECT_GT(g.scenario_def.intersection.paths.transition_m, 0.0);
  EXPECT_EQ(eval::rule_ego(g.scenario_def.planner).limits.jerk_mps3, leftturn::comfort_model().jerk_mps3);
  EXPECT_EQ(gp.scenario_def.intersection.paths.transition_m, 0.0);
  EXPECT_TRUE(std::isinf(eval::rule_ego(gp.scenario_def.planner).limits.jerk_mps3));
  // The base planner has no profile of its own: it would not reach the intersections' paths.
  const std::string bad = std::string(text).replace(std::string(text).find("  budget"), 0, "  profile: paper\n");
  EXPECT_THROW((void)parse_sweep(YamlValue::load_string(bad, "s.yaml"), CTP_SOURCE_DIR), InvalidInputError);
}

}  // namespace
}  // namespace ctp::io
