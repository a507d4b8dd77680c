#include "ctp/baselines/rules.h"

#include <gtest/gtest.h>

#include <random>

#include "ctp/common/error.h"
#include "ctp/scene/kinematics.h"

namespace ctp::baselines {
namespace {

TEST(Rules, ParametersNameTheField) {
  RuleParams p;
  p.path = 0;
  try {
    p.validate("planners[2]");
    FAIL();
  } catch (const FieldError& e) {
    EXPECT_EQ(e.field(), "planners[2].path");
  }
  const intersection::Intersection x{intersection::IntersectionSpec{}};
  RuleParams far;
  far.path = 9;  // the default intersection has three candidate paths
  EXPECT_THROW(CautiousAgent(x, RuleEgo{}, far, "c"), InvalidInputError);
}

TEST(Agents, ArrivalTimes) {
  EXPECT_NEAR(earliest_arrival_s(20.0, 10.0, 0.0, 14.0), 2.0, 1e-12);
  EXPECT_NEAR(earliest_arrival_s(0.0, 10.0, 2.0, 14.0), 0.0, 1e-12);
  // 0 -> 10 m/s takes 5 s and 25 m, then 25 m more at 10 m/s.
  EXPECT_NEAR(earliest_arrival_s(50.0, 0.0, 2.0, 10.0), 7.5, 1e-12);
  EXPECT_LT(earliest_arrival_s(50.0, 5.0, 2.0, 14.0), 50.0 / 5.0);
}

TEST(Agents, GapAcceptanceWaitsForAShortGapAndGoesOnALongOne) {
  const intersection::Intersection x{intersection::IntersectionSpec{}};
  RuleEgo paper_car;  // commands applied at once (the paper's profile)
  paper_car.limits.jerk_mps3 = scene::kNoJerkLimit;
  GapAcceptanceAgent agent(x, paper_car, RuleParams{}, "gap");
  scene::Perception in;
  in.ego_s_m = -3.0;
  in.ego_v_mps = 3.0;
  const geometry::Path route = x.route_from(intersection::Arm::north, 0, intersection::Intention::straight).path;
  in.others.push_back({1, intersection::Arm::north, 0, route.point_at(-20.0), 10.0, {}, std::nullopt});
  (void)agent.decide(in);
  ASSERT_FALSE(agent.threats().empty());
  double stop_s = 1e9;
  for (const Threat& t : agent.threats()) stop_s = std::min(stop_s, t.region.ego_s.begin_m - RuleParams{}.stop_margin_m);
  EXPECT_GT(stop_s, in.ego_s_m);
  in.ego_s_m = stop_s - 0.1;  // waiting at the stop point, the vehicle about 2 s away
  in.ego_v_mps = 0.0;
  EXPECT_LE(agent.decide(in).accel_mps2, 0.0);
  in.ego_v_mps = 4.0;
  in.ego_s_m = stop_s - 3.0;  // rolling towards it too fast to stop there comfortably
  EXPECT_LT(agent.decide(in).accel_mps2, 0.0);
  in.others[0].position = route.point_at(-90.0);  // 9 s away
  const scene::Decision go = agent.decide(in);
  EXPECT_GT(go.accel_mps2, 0.0);
  in.others.clear();
  EXPECT_GT(agent.decide(in).accel_mps2, 0.0);
}

// On a car whose controller carries commands out at a bounded jerk (the comfort profile's), a
// rule-based agent that waits still stops at its stop point: from any approach from which
// braking at its comfortable rate could stop there, against a vehicle that never leaves a gap,
// driven by the same ramp_motion as the world's ego.
TEST(Agents, OnAJerkLimitedCarTheRulesStillStopAtTheirStopPoint) {
  const intersection::Intersection x{intersection::IntersectionSpec{}};
  RuleEgo ego;
  ego.limits.jerk_mps3 = 4.0;
  const RuleParams rule{};
  const geometry::Path route = x.route_from(intersection::Arm::north, 0, intersection::Intention::straight).path;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> start(-40.0, -8.0), speed(2.0, 9.0), accel(-2.0, 2.0);
  int checked = 0;
  for (int k = 0; k < 25; ++k) {
    GapAcceptanceAgent agent(x, ego, rule, "gap");
    scene::Perception in;
    in.ego_s_m = start(rng);
    in.ego_v_mps = speed(rng);
    in.ego_a_mps2 = accel(rng);
    // A vehicle 1.5 s from the stop line at 10 m/s, kept there: the gap never opens.
    in.others.push_back({1, intersection::Arm::north, 0, route.point_at(-15.0), 10.0, {}, std::nullopt});
    (void)agent.decide(in);
    double stop_s = 1e9;
    for (const Threat& t : agent.threats()) stop_s = std::min(stop_s, t.region.ego_s.begin_m - rule.stop_margin_m);
    const scene::LonState s0{in.ego_v_mps, in.ego_a_mps2};
    if (in.ego_s_m + scene::stopping_distance(s0, rule.brake_mps2, 4.0) > stop_s - 0.5) continue;  // cannot stop comfortably from here
    ++checked;
    for (int step = 0; step < 80; ++step) {
      const scene::Decision d = agent.decide(in);
      const scene::LonMotion m = scene::ramp_motion({in.ego_v_mps, in.ego_a_mps2}, d.accel_mps2, 4.0, ego.step_s, ego.limits.max_speed_mps);
      in.ego_s_m += m.ds_m;
      in.ego_v_mps = m.end.v_mps;
      in.ego_a_mps2 = m.end.a_mps2;
      ASSERT_LE(in.ego_s_m, stop_s + 0.05) << "start " << k << " step " << step;
    }
    EXPECT_GT(in.ego_s_m, stop_s - 2.5) << "it waits near its stop point, not metres before it";
  }
  EXPECT_GT(checked, 12);
}

}  // namespace
}  // namespace ctp::baselines
