#include "ctp/scene/all_way_stop.h"

#include <gtest/gtest.h>

#include <vector>

namespace ctp::scene {
namespace {

constexpr double kStep_s = 0.1;

// A vehicle approaching its line from `from_m` (front, before it) at `v_mps`, stopping there for
// `wait_s` from time `stop_at_s`, then driving through: its front at time t.
AllWayStopVehicle driver(int id, double t_s, double stop_at_s, double wait_s, bool crossing = true) {
  constexpr double kV_mps = 5.0;
  AllWayStopVehicle v{id, 0.0, 0.0, false};
  if (t_s < stop_at_s) {
    v.front_s_m = -kV_mps * (stop_at_s - t_s);
    v.speed_mps = kV_mps;
  } else if (t_s < stop_at_s + wait_s) {
    v.front_s_m = 0.0;
  } else {
    v.front_s_m = kV_mps * (t_s - stop_at_s - wait_s);
    v.speed_mps = kV_mps;
  }
  v.crossing = crossing && v.front_s_m > 0.0 && v.front_s_m < 30.0;  // through the ego's way for 30 m
  return v;
}

// When the ego (stopped from `ego_stop_s` on) is first given its turn, the others as `at(t)` says.
template <typename At>
std::optional<double> ego_turn_s(AllWayStop& rule, double ego_stop_s, At at) {
  for (double t = 0.0; t < 40.0; t += kStep_s) {
    const std::vector<AllWayStopVehicle> others = at(t);
    rule.update(t, t >= ego_stop_s, others);
    if (t >= ego_stop_s && !rule.yield_to()) return t;
  }
  return std::nullopt;
}

TEST(AllWayStop, TheEgoWaitsForAVehicleThatArrivedFirstAndGoesBeforeOneThatArrivedLater) {
  // Vehicle 1 stops at its line at t = 2 s, waits 3 s, goes; vehicle 2 stops at t = 6 s and waits
  // 10 s (it would wait for the ego). The ego makes its stop at t = 4 s.
  AllWayStop rule;
  const auto at = [](double t) { return std::vector{driver(1, t, 2.0, 3.0), driver(2, t, 6.0, 10.0)}; };
  const std::optional<double> go = ego_turn_s(rule, 4.0, at);
  ASSERT_TRUE(go.has_value());
  // Not before vehicle 1 has gone and crossed (its front 30 m past its line at t = 11 s).
  EXPECT_GE(*go, 11.0 - 1e-9);
  // Before vehicle 2 goes (t = 16 s): it arrived after the ego.
  EXPECT_LT(*go, 16.0);
  // Had the ego stopped before vehicle 1, it would have had the first turn.
  AllWayStop early;
  const std::optional<double> first = ego_turn_s(early, 1.0, at);
  ASSERT_TRUE(first.has_value());
  EXPECT_LT(*first, 2.0);
}

TEST(AllWayStop, AVehicleInTheIntersectionGoesFirstWhoeverArrivedFirst) {
  // Vehicle 3 never stops (it rolls through at 5 m/s): it blocks while it crosses, only then.
  AllWayStop rule;
  const auto at = [](double t) { return std::vector{driver(3, t, 5.0, 0.0)}; };
  const std::optional<double> go = ego_turn_s(rule, 1.0, at);
  ASSERT_TRUE(go.has_value());
  EXPECT_LT(*go, 5.0 + 1e-9);  // before it reaches its line: the ego's turn
  AllWayStop later;
  const std::optional<double> after = ego_turn_s(later, 5.5, at);  // it is in the intersection then
  ASSERT_TRUE(after.has_value());
  EXPECT_GE(*after, 11.0 - 1e-9);  // until it has crossed (30 m at 5 m/s)
  // One that does not cross the ego's way (it turns away) does not hold the ego.
  AllWayStop away;
  const auto turning_away = [](double t) { return std::vector{driver(4, t, 2.0, 3.0, false)}; };
  const std::optional<double> go_away = ego_turn_s(away, 4.0, turning_away);
  ASSERT_TRUE(go_away.has_value());
  EXPECT_LT(go_away.value(), 5.0 + kStep_s);  // it held the ego only until it went (arrived first)
}

TEST(AllWayStop, NoTurnIsCountedBeforeTheEgoHasStopped) {
  AllWayStop rule;
  const std::vector<AllWayStopVehicle> waiting{{7, 0.0, 0.0, false}};
  rule.update(0.0, false, waiting);
  EXPECT_FALSE(rule.yield_to().has_value());
  EXPECT_FALSE(rule.ego_arrival_s().has_value());
  rule.update(0.1, true, waiting);
  EXPECT_EQ(rule.yield_to(), 7);
  EXPECT_DOUBLE_EQ(rule.ego_arrival_s().value(), 0.1);
}

}  // namespace
}  // namespace ctp::scene
