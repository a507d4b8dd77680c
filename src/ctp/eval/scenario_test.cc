#include "ctp/eval/scenario.h"

#include <gtest/gtest.h>

namespace ctp::eval {
namespace {

Scenario one_vehicle(intersection::Intention it, double speed) {
  Scenario s;
  s.budget = {400, 0.0};
  sim::OncomingSpec o;
  o.intention = it;
  o.speed_mps = speed;
  o.distance_m = 25.0;
  s.oncoming = {o};
  return s;
}

TEST(Scenario, NoTrafficReachesTheGoal) {
  Scenario s;
  s.budget = {300, 0.0};
  const sim::EpisodeResult r = run_scenario(s);
  EXPECT_EQ(r.metrics.outcome, sim::Outcome::goal);
  ASSERT_TRUE(r.metrics.time_to_pass_s.has_value());
  EXPECT_LT(*r.metrics.time_to_pass_s, 12.0);
}

TEST(Scenario, DeterministicWithAnIterationBudget) {
  const Scenario s = one_vehicle(intersection::Intention::straight, 9.0);
  const sim::EpisodeResult a = run_scenario(s);
  const sim::EpisodeResult b = run_scenario(s);
  ASSERT_EQ(a.steps.size(), b.steps.size());
  for (std::size_t i = 0; i < a.steps.size(); ++i) {
    EXPECT_EQ(a.steps[i].decision.accel_mps2, b.steps[i].decision.accel_mps2);
    EXPECT_EQ(a.steps[i].ego_s_m, b.steps[i].ego_s_m);
  }
}

TEST(Scenario, SafeAgainstEachIntention) {
  for (intersection::Intention it : intersection::kIntentions) {
    const sim::EpisodeResult r = run_scenario(one_vehicle(it, 9.0));
    EXPECT_EQ(r.metrics.outcome, sim::Outcome::goal) << intersection::to_string(it);
    EXPECT_FALSE(r.metrics.too_close) << intersection::to_string(it) << " min distance " << r.metrics.min_distance_m.value_or(-1.0);
  }
}

}  // namespace
}  // namespace ctp::eval
