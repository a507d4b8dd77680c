#include "ctp/sim/episode.h"

#include <gtest/gtest.h>

#include <algorithm>

#include <cmath>

#include "ctp/scene/kinematics.h"

namespace ctp::sim {
namespace {

/// An agent that plays a fixed list of accelerations (the last one repeated), turning at once.
class ScriptedAgent : public scene::Agent {
 public:
  explicit ScriptedAgent(std::vector<double> accel_mps2) : accel_(std::move(accel_mps2)) {}
  scene::Decision decide(const scene::Perception& in) override {
    scene::Decision d;
    d.accel_mps2 = accel_[std::min(k_++, accel_.size() - 1)];
    d.turn = in.ego_path < 0;
    d.path = 0;
    d.planning_ms = static_cast<double>(k_);  // 1, 2, 3, ...: the metrics' input, known exactly
    return d;
  }
  std::string name() const override { return "scripted"; }

 private:
  std::vector<double> accel_;
  std::size_t k_ = 0;
};

TEST(Episode, RecordsEveryDecisionAndTheMetricsOfTheCommands) {
  Scenario s;  // no other traffic
  s.intersection.paths.transition_m = 3.0;  // the comfort profile's paths, driven by its controller
  ScriptedAgent agent({1.0, -2.0, 1.0, 0.0});
  const EpisodeResult r = run_episode(s, agent, EgoControl{});
  ASSERT_EQ(r.metrics.outcome, Outcome::goal);
  ASSERT_GE(r.steps.size(), 4U);
  EXPECT_EQ(r.metrics.decisions, r.steps.size());
  EXPECT_EQ(r.steps[1].decision.accel_mps2, -2.0);
  // The controller moves the acceleration at its jerk (4 m/s^3): the motion stays comfortable,
  // and from +1 the command -2 is not reached within its 0.5 s.
  // (Later the speed envelope may brake for the turn; the first 1.5 s are the commands' alone.)
  EXPECT_TRUE(r.metrics.comfort.comfortable) << r.metrics.comfort.first_violation;
  EXPECT_LE(r.metrics.comfort.max_abs_lon_jerk_mps3, 4.0 + 1e-6);
  double lo = 0.0, hi = 0.0;
  for (const MotionSample& m : r.trajectory) {
    if (m.t_s > 1.5 + 1e-9) break;
    lo = std::min(lo, m.lon_accel_mps2);
    hi = std::max(hi, m.lon_accel_mps2);
  }
  EXPECT_NEAR(lo, -1.0, 1e-6);
  EXPECT_NEAR(hi, 1.0, 1e-6);
  EXPECT_EQ(r.trajectory.size(), static_cast<std::size_t>(std::lround(r.metrics.duration_s / World::kSample_s)) + 1);
  const auto n = static_cast<double>(r.steps.size());
  EXPECT_DOUBLE_EQ(r.metrics.planning_mean_ms, (n + 1.0) / 2.0);
  EXPECT_DOUBLE_EQ(r.planning_max_ms, n);
  EXPECT_FALSE(r.metrics.min_distance_m.has_value());  // nobody else on the road
  EXPECT_FALSE(r.metrics.min_ttc_s.has_value());
  EXPECT_EQ(r.metrics.path_name, "ctp1");
  for (std::size_t i = 1; i < r.steps.size(); ++i) {
    EXPECT_NEAR(r.steps[i].t_s - r.steps[i - 1].t_s, 0.5, 1e-9);
    EXPECT_GE(r.steps[i].ego_s_m, r.steps[i - 1].ego_s_m);  // never backwards
  }
}

// Without a jerk limit (the paper's controller) the same commands jump, and the motion breaks
// nuPlan's longitudinal jerk bound.
TEST(Episode, CommandsExecutedAtOnceAreNotComfortable) {
  Scenario s;
  s.intersection.paths.transition_m = 3.0;  // the same paths: only the controller differs
  ScriptedAgent agent({1.0, -2.0, 1.0, 0.0});
  EgoControl instant;
  instant.limits.jerk_mps3 = scene::kNoJerkLimit;
  const EpisodeResult r = run_episode(s, agent, instant);
  EXPECT_FALSE(r.metrics.comfort.comfortable);
  EXPECT_EQ(r.metrics.comfort.first_violation, "lon_jerk");
  EXPECT_NEAR(r.metrics.comfort.min_lon_accel_mps2, -2.0, 1e-9);
}

TEST(Episode, AnEgoThatNeverMovesTimesOut) {
  Scenario s;
  s.world.time_limit_s = 5.0;
  s.ego.speed_mps = 0.0;
  ScriptedAgent agent({0.0});
  const EpisodeResult r = run_episode(s, agent, EgoControl{});
  EXPECT_EQ(r.metrics.outcome, Outcome::timeout);
  EXPECT_FALSE(r.metrics.time_to_pass_s.has_value());
  EXPECT_NEAR(r.metrics.duration_s, 5.0, 1e-9);
  EXPECT_EQ(r.metrics.path_name, "ctp1");  // committed at once, never got far
}

TEST(Episode, DrivingIntoAStraightGoingVehicleIsACollision) {
  Scenario s;
  OncomingSpec o;
  o.intention = intersection::Intention::straight;
  o.distance_m = 20.0;
  o.speed_mps = 8.0;
  s.oncoming = {o};
  ScriptedAgent agent({2.0});
  const EpisodeResult r = run_episode(s, agent, EgoControl{});
  EXPECT_EQ(r.metrics.outcome, Outcome::collision);
  ASSERT_TRUE(r.metrics.min_distance_m.has_value());
  EXPECT_EQ(*r.metrics.min_distance_m, 0.0);
  EXPECT_TRUE(r.metrics.too_close);
  // Every step records the vehicle, with its true intention.
  for (const StepRecord& st : r.steps) {
    ASSERT_EQ(st.vehicles.size(), 1U);
    EXPECT_EQ(st.vehicles[0].intention, intersection::Intention::straight);
  }
}

}  // namespace
}  // namespace ctp::sim
