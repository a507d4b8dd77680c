#include "ctp/sim/episode.h"

#include <gtest/gtest.h>

namespace ctp::sim {
namespace {

Scenario one_vehicle(ix::Intention it, double speed) {
  Scenario s;
  s.budget = {400, 0.0};
  OncomingSpec o;
  o.intention = it;
  o.speed_mps = speed;
  o.distance_m = 25.0;
  s.oncoming = {o};
  return s;
}

TEST(Episode, NoTrafficReachesTheGoal) {
  Scenario s;
  s.budget = {300, 0.0};
  const EpisodeResult r = run_episode(s);
  EXPECT_EQ(r.outcome, Outcome::goal);
  ASSERT_TRUE(r.time_to_pass_s.has_value());
  EXPECT_LT(*r.time_to_pass_s, 12.0);
}

TEST(Episode, DeterministicWithAnIterationBudget) {
  const Scenario s = one_vehicle(ix::Intention::straight, 9.0);
  const EpisodeResult a = run_episode(s);
  const EpisodeResult b = run_episode(s);
  ASSERT_EQ(a.steps.size(), b.steps.size());
  for (std::size_t i = 0; i < a.steps.size(); ++i) {
    EXPECT_EQ(a.steps[i].accel_mps2, b.steps[i].accel_mps2);
    EXPECT_EQ(a.steps[i].ego_s_m, b.steps[i].ego_s_m);
  }
}

TEST(Episode, SafeAgainstEachIntention) {
  for (ix::Intention it : ix::kIntentions) {
    const EpisodeResult r = run_episode(one_vehicle(it, 9.0));
    EXPECT_EQ(r.outcome, Outcome::goal) << ix::to_string(it);
    EXPECT_FALSE(r.too_close) << ix::to_string(it) << " min distance " << r.min_distance_m;
  }
}

}  // namespace
}  // namespace ctp::sim
