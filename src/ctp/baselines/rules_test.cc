#include "ctp/baselines/rules.h"

#include <gtest/gtest.h>

#include "ctp/common/error.h"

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
  GapAcceptanceAgent agent(x, RuleEgo{}, RuleParams{}, "gap");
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

}  // namespace
}  // namespace ctp::baselines
