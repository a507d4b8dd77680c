#include "ctp/scene/all_way_stop.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <vector>

namespace ctp::scene {
namespace {

constexpr double kStep_s = 0.1;
constexpr double kNever_s = std::numeric_limits<double>::infinity();

// A vehicle approaching its line from `from_m` (front, before it) at `v_mps`, stopping there for
// `wait_s` from time `stop_at_s`, then driving through: its front at time t. If `crossing`, its
// route crosses the ego's from 10 m to 30 m past its line.
AllWayStopVehicle driver(int id, double t_s, double stop_at_s, double wait_s, bool crossing = true) {
  constexpr double kV_mps = 5.0;
  AllWayStopVehicle v{id, 0.0, 0.0, kNever_s};
  if (t_s < stop_at_s) {
    v.front_s_m = -kV_mps * (stop_at_s - t_s);
    v.speed_mps = kV_mps;
  } else if (t_s < stop_at_s + wait_s) {
    v.front_s_m = 0.0;
  } else {
    v.front_s_m = kV_mps * (t_s - stop_at_s - wait_s);
    v.speed_mps = kV_mps;
  }
  if (crossing && v.front_s_m < 30.0) v.crossing_in_s = std::max(0.0, 10.0 - v.front_s_m) / std::max(v.speed_mps, 0.5);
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

TEST(AllWayStop, AVehicleWithoutPrecedenceHoldsTheEgoOnlyWithinTheHorizon) {
  // Vehicle 3 never stops (it rolls through at 5 m/s from t = 5 s): it has no precedence. When the
  // ego stops at t = 5.5 s its front is 2.5 m past its line, 1.5 s from the ego's way.
  const auto at = [](double t) { return std::vector{driver(3, t, 5.0, 0.0)}; };
  AllWayStop before(AllWayStopParams{.crossing_horizon_s = 0.0});
  const std::optional<double> go = ego_turn_s(before, 1.0, at);
  ASSERT_TRUE(go.has_value());
  EXPECT_LT(*go, 5.0 + 1e-9);  // before it reaches its line: the ego's turn
  AllWayStop within(AllWayStopParams{.crossing_horizon_s = 2.0});
  const std::optional<double> held = ego_turn_s(within, 5.5, at);
  ASSERT_TRUE(held.has_value());
  EXPECT_GE(*held, 11.0 - 1e-9);  // until it has crossed (30 m at 5 m/s)
  AllWayStop beyond(AllWayStopParams{.crossing_horizon_s = 1.0});
  const std::optional<double> free = ego_turn_s(beyond, 5.5, at);
  ASSERT_TRUE(free.has_value());
  EXPECT_LT(*free, 5.5 + 1.5 * kStep_s);  // 1.5 s away: the planner's, not the order's
  AllWayStop in_way(AllWayStopParams{.crossing_horizon_s = 0.0});  // horizon 0: held while it is in the ego's way (10 m to 30 m: t = 7 s to 11 s)
  const std::optional<double> in_it = ego_turn_s(in_way, 7.5, at);
  ASSERT_TRUE(in_it.has_value());
  EXPECT_GE(*in_it, 11.0 - 1e-9);
}

TEST(AllWayStop, AVehicleWithPrecedenceHoldsTheEgoUntilItHasGoneAndOnlyIfItCrosses) {
  // Vehicle 4 stops at t = 2 s for 3 s, then turns away from the ego's paths: it holds the ego
  // until it goes, not after.
  AllWayStop away;
  const auto turning_away = [](double t) { return std::vector{driver(4, t, 2.0, 3.0, false)}; };
  const std::optional<double> go_away = ego_turn_s(away, 4.0, turning_away);
  ASSERT_TRUE(go_away.has_value());
  EXPECT_GE(*go_away, 5.0 - 1e-9);
  EXPECT_LT(*go_away, 5.0 + 1.5 * kStep_s);
}

TEST(AllWayStop, TheHoldEndsAtTheMaximumWait) {
  // Vehicle 5 stops first (t = 2 s) and stays at its line for 20 s: the ego stopped at t = 4 s is
  // held until it goes, or max_hold_s after its stop.
  const auto at = [](double t) { return std::vector{driver(5, t, 2.0, 20.0)}; };
  AllWayStop bounded(AllWayStopParams{.max_hold_s = 5.0});
  const std::optional<double> go = ego_turn_s(bounded, 4.0, at);
  ASSERT_TRUE(go.has_value());
  EXPECT_NEAR(*go, 9.0, 1.5 * kStep_s);
  AllWayStop patient(AllWayStopParams{.max_hold_s = 30.0});
  const std::optional<double> late = ego_turn_s(patient, 4.0, at);
  ASSERT_TRUE(late.has_value());
  EXPECT_GE(*late, 22.0 - 1e-9);
}

TEST(AllWayStop, NoTurnIsCountedBeforeTheEgoHasStopped) {
  AllWayStop rule;
  const std::vector<AllWayStopVehicle> waiting{{7, 0.0, 0.0, kNever_s}};
  rule.update(0.0, false, waiting);
  EXPECT_FALSE(rule.yield_to().has_value());
  EXPECT_FALSE(rule.ego_arrival_s().has_value());
  rule.update(0.1, true, waiting);
  EXPECT_EQ(rule.yield_to(), 7);
  EXPECT_DOUBLE_EQ(rule.ego_arrival_s().value(), 0.1);
}

}  // namespace
}  // namespace ctp::scene
