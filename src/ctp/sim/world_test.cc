#include "ctp/sim/world.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <optional>
#include <vector>

#include "ctp/common/error.h"
#include "ctp/scene/kinematics.h"

namespace ctp::sim {
namespace {

/// The paper's controller: the command at once.
scene::EgoLimits instant() {
  scene::EgoLimits l;
  l.jerk_mps3 = scene::kNoJerkLimit;
  return l;
}

TEST(World, ConstantSpeedVehicleAndEgoKinematics) {
  const intersection::Intersection x{intersection::IntersectionSpec{}};
  OncomingSpec o;
  o.distance_m = 30.0;
  o.speed_mps = 8.0;
  World w(x, scene::PathFamily::ctp, {20.0, 5.0, {}}, {o}, WorldParams{}, 1, instant());
  w.advance(1.0, false, -1, 1.0);
  EXPECT_NEAR(w.ego_s_m(), -20.0 + 5.0 + 0.5, 1e-9);
  EXPECT_NEAR(w.ego_v_mps(), 6.0, 1e-9);
  EXPECT_NEAR(w.vehicles()[0].s_m, -22.0, 1e-9);
  EXPECT_EQ(w.outcome(), Outcome::running);
  EXPECT_EQ(w.ego_path(), -1);
}

// With its jerk limit the ego's controller moves its acceleration gradually, and the world's
// physics steps give what the planner's model computes for the whole decision step.
TEST(World, TheEgosAccelerationFollowsTheCommandAtItsJerk) {
  const intersection::Intersection x{intersection::IntersectionSpec{}};
  const scene::EgoLimits limits;  // 4 m/s^3
  World w(x, scene::PathFamily::ctp, {40.0, 5.0, {}}, {}, WorldParams{}, 1, limits);
  scene::LonState model{5.0, 0.0};
  double model_s = -40.0;
  for (double command : {2.0, 2.0, -3.0, -3.0, 0.0, 1.0}) {
    w.advance(command, false, -1, 0.5);
    const scene::LonMotion m = scene::ramp_motion(model, command, limits.jerk_mps3, 0.5, 20.0);
    model_s += m.ds_m;
    model = m.end;
    EXPECT_NEAR(w.ego_s_m(), model_s, 1e-9);
    EXPECT_NEAR(w.ego_v_mps(), model.v_mps, 1e-9);
    EXPECT_NEAR(w.ego_a_mps2(), model.a_mps2, 1e-9);
  }
  const ComfortReport c = comfort_report(w.ego_trajectory(), World::kSample_s);
  EXPECT_TRUE(c.comfortable) << c.first_violation;
  // An emergency stop builds up at its own jerk to the physical limit, beyond the comfort bound.
  w.advance(0.0, false, -1, 0.5, true);
  EXPECT_NEAR(w.ego_a_mps2(), -limits.emergency_brake_mps2, 1e-9);
  EXPECT_EQ(comfort_report(w.ego_trajectory(), World::kSample_s).first_violation, "lon_accel_min");
}

// Braking to a standstill inside a physics step ends exactly where v^2 / (2 b) says, as in the
// planner's model (the trapezoid rule overshot by about a millimetre, enough to put an ego that
// the model stopped at a conflict region's edge past it).
TEST(World, BrakingToAStandstillStopsWhereTheModelSays) {
  const intersection::Intersection x{intersection::IntersectionSpec{}};
  for (double v0 : {0.281, 0.9, 1.37, 2.0}) {
    for (double a : {-4.0, -3.0, -1.5}) {
      World w(x, scene::PathFamily::ctp, {20.0, v0, {}}, {}, WorldParams{}, 1, instant());
      w.advance(a, false, -1, 0.5);
      const double t_stop = v0 / -a;
      const double expected = t_stop <= 0.5 ? v0 * v0 / (-2.0 * a) : v0 * 0.5 + 0.5 * a * 0.25;
      EXPECT_NEAR(w.ego_s_m(), -20.0 + expected, 1e-12) << v0 << " " << a;
      EXPECT_GE(w.ego_v_mps(), 0.0);
    }
  }
}

TEST(World, SlowToTurnBrakesBeforeItsArc) {
  const intersection::Intersection x{intersection::IntersectionSpec{}};
  OncomingSpec o;
  o.intention = intersection::Intention::right;
  o.behaviour = Behaviour::slow_to_turn;
  o.distance_m = 20.0;
  o.speed_mps = 10.0;
  World w(x, scene::PathFamily::ctp, {40.0, 0.0, {}}, {o}, WorldParams{}, 1);
  double min_v = 1e9;
  for (int k = 0; k < 20; ++k) {
    w.advance(0.0, false, -1, 0.5);
    min_v = std::min(min_v, w.vehicles()[0].v_mps);
  }
  EXPECT_LT(min_v, 6.0);                        // sqrt(2.5 * 9.25) = 4.8 m/s on the arc
  EXPECT_GT(w.vehicles()[0].v_mps, min_v + 1.0);  // and speeds up again after it
}

// A world with the ego parked far from the intersection.
World parked_ego(const intersection::Intersection& x, std::vector<OncomingSpec> others, WorldParams params = {}) {
  return World(x, scene::PathFamily::ctp, EgoStart{80.0, 0.0, {}}, std::move(others), params, 7);
}

// The smallest footprint distance between any two other vehicles over the next `seconds`.
double closest_between_vehicles(World& w, double seconds) {
  double closest = 1e9;
  for (int k = 0; k < static_cast<int>(seconds / 0.05); ++k) {
    w.advance(0.0, false, -1, 0.05);
    const auto& vs = w.vehicles();
    for (std::size_t i = 0; i < vs.size(); ++i) {
      for (std::size_t j = i + 1; j < vs.size(); ++j) {
        const auto f = [&](const WorldVehicle& v) {
          return geometry::Footprint{v.route.point_at(v.s_m), geometry::unit(v.route.heading_at(v.s_m)), v.spec.size.length_m,
                                 v.spec.size.width_m};
        };
        closest = std::min(closest, geometry::distance(f(vs[i]), f(vs[j])));
      }
    }
  }
  return closest;
}

// A vehicle behind another in its lane keeps clear of it whatever the leader does (slows for its
// turn, drives noisily); without car following the same traffic overlaps.
TEST(World, AFollowerNeverRunsIntoItsLeader) {
  const intersection::Intersection x{intersection::IntersectionSpec{}};
  struct Case {
    intersection::Intention lead_intention;
    Behaviour lead_behaviour;
    intersection::Intention follow_intention;
  };
  const Case cases[] = {{intersection::Intention::right, Behaviour::slow_to_turn, intersection::Intention::straight},
                        {intersection::Intention::right, Behaviour::slow_to_turn, intersection::Intention::right},
                        {intersection::Intention::left, Behaviour::slow_to_turn, intersection::Intention::left},
                        {intersection::Intention::straight, Behaviour::noisy, intersection::Intention::straight}};
  for (const Case& c : cases) {
    OncomingSpec lead;
    lead.intention = c.lead_intention;
    lead.behaviour = c.lead_behaviour;
    lead.style = DrivingStyle::aggressive;
    lead.distance_m = 20.0;
    lead.speed_mps = 12.0;
    OncomingSpec follow;
    follow.intention = c.follow_intention;
    follow.distance_m = 35.0;  // 15 m behind
    follow.speed_mps = 12.0;
    World with_following = parked_ego(x, {lead, follow});
    const double with = closest_between_vehicles(with_following, 12.0);
    EXPECT_GE(with, 0.9) << static_cast<int>(c.lead_intention) << " " << static_cast<int>(c.follow_intention);
    if (c.lead_behaviour == Behaviour::slow_to_turn && c.follow_intention == c.lead_intention) {
      WorldParams off;
      off.car_following = false;
      World without = parked_ego(x, {lead, follow}, off);
      EXPECT_LT(closest_between_vehicles(without, 12.0), 0.01);  // they overlap
    }
  }
}

// A follower released by a leader that turns off its route (once the leader's rear is 3 m past
// the stop line) does not clip it: over leaders turning left, right or going straight, slowing to
// turn or at constant speed (3 to 12 m/s), followers on the other routes at 8 or 12 m/s, 5 to 15 m
// behind, wherever the same follower keeps 0.9 m from a leader that stays on its route at the
// same speed, it keeps 0.5 m from the one that leaves. (Closer starts, which neither case can
// survive at 6 m/s^2 of braking, are left out.)
TEST(World, AFollowerReleasedByALeaderLeavingItsRouteDoesNotClipIt) {
  const intersection::Intersection x{intersection::IntersectionSpec{}};
  const intersection::Intention intentions[] = {intersection::Intention::left, intersection::Intention::straight, intersection::Intention::right};
  int feasible = 0;
  for (const intersection::Intention li : intentions) {
    for (const intersection::Intention fi : intentions) {
      if (li == fi) continue;
      for (const Behaviour beh : {Behaviour::slow_to_turn, Behaviour::constant_speed}) {
        for (const double lead_v : {3.0, 6.0, 9.0, 12.0}) {
          for (const double headway : {5.0, 6.0, 8.0, 10.0, 12.0, 15.0}) {
            for (const double follow_v : {8.0, 12.0}) {
              OncomingSpec lead;
              lead.intention = li;
              lead.behaviour = beh;
              lead.distance_m = 15.0;
              lead.speed_mps = lead_v;
              OncomingSpec follow;
              follow.intention = fi;
              follow.distance_m = 15.0 + headway;
              follow.speed_mps = follow_v;
              OncomingSpec staying = lead;
              staying.intention = fi;
              staying.behaviour = Behaviour::constant_speed;
              World same = parked_ego(x, {staying, follow});
              if (closest_between_vehicles(same, 15.0) < 0.9) continue;
              ++feasible;
              World w = parked_ego(x, {lead, follow});
              EXPECT_GE(closest_between_vehicles(w, 15.0), 0.5)
                  << "leader " << intersection::to_string(li) << " at " << lead_v << " m/s, behaviour " << static_cast<int>(beh)
                  << ", follower " << intersection::to_string(fi) << " at " << follow_v << " m/s, " << headway << " m behind";
            }
          }
        }
      }
    }
  }
  EXPECT_GT(feasible, 150);  // most of the grid is a start the follower can survive
}

// A platoon of four behind a leader slowing for its turn, with a late vehicle appearing close
// behind and one changing its mind, keeps clear bumper to bumper all along.
TEST(World, APlatoonBehindASlowingLeaderKeepsClear) {
  const intersection::Intersection x{intersection::IntersectionSpec{}};
  for (const intersection::Intention turn : {intersection::Intention::right, intersection::Intention::left}) {
    std::vector<OncomingSpec> v(5);
    v[0].intention = turn;
    v[0].behaviour = Behaviour::slow_to_turn;
    v[0].distance_m = 10.0;
    v[0].speed_mps = 12.0;
    for (std::size_t i = 1; i < v.size(); ++i) {
      v[i].distance_m = 10.0 + 11.0 * static_cast<double>(i);  // 11 m headways at 12 m/s
      v[i].speed_mps = 12.0;
      v[i].intention = i % 2 == 1 ? turn : intersection::Intention::straight;
    }
    v[2].change_at_s = 0.5;  // straight, then the leader's turn
    v[2].change_to = turn;
    v[4].appear_s = 1.0;  // appears 11 m behind the one ahead of it, wherever that is by then
    v[4].behaviour = Behaviour::noisy;
    World w = parked_ego(x, v);
    EXPECT_GE(closest_between_vehicles(w, 15.0), 0.5) << static_cast<int>(turn);
    WorldParams off;
    off.car_following = false;
    World without = parked_ego(x, v, off);
    EXPECT_LT(closest_between_vehicles(without, 15.0), 0.01) << static_cast<int>(turn);  // they overlap
  }
}

// Car following leaves a platoon alone that drives at one speed with room to stop, and a vehicle
// that had to slow behind a turning leader takes its cruise speed again once the leader has left
// its route.
TEST(World, CarFollowingLeavesFreeTrafficAloneAndLetsAFollowerResume) {
  const intersection::Intersection x{intersection::IntersectionSpec{}};
  std::vector<OncomingSpec> platoon(3);
  for (std::size_t i = 0; i < platoon.size(); ++i) {
    platoon[i].intention = i == 1 ? intersection::Intention::right : intersection::Intention::straight;
    platoon[i].distance_m = 20.0 + 15.0 * static_cast<double>(i);
    platoon[i].speed_mps = 10.0;
  }
  World w = parked_ego(x, platoon);
  EXPECT_GT(closest_between_vehicles(w, 3.0), 10.0);
  for (std::size_t i = 0; i < platoon.size(); ++i) {
    EXPECT_NEAR(w.vehicles()[i].s_m, -platoon[i].distance_m + 30.0, 1e-6) << i;
    EXPECT_NEAR(w.vehicles()[i].v_mps, 10.0, 1e-9) << i;
  }
  OncomingSpec lead;
  lead.intention = intersection::Intention::right;
  lead.behaviour = Behaviour::slow_to_turn;
  lead.distance_m = 15.0;
  lead.speed_mps = 10.0;
  OncomingSpec follow;
  follow.distance_m = 27.0;
  follow.speed_mps = 10.0;
  double slowest = 1e9;
  World v = parked_ego(x, {lead, follow});
  for (int k = 0; k < 200; ++k) {
    v.advance(0.0, false, -1, 0.05);
    slowest = std::min(slowest, v.vehicles()[1].v_mps);
  }
  EXPECT_LT(slowest, 8.0);                         // it slowed behind the turning leader
  EXPECT_NEAR(v.vehicles()[1].v_mps, 10.0, 1e-6);  // and is back at its cruise speed
}

TEST(World, CollisionIsAnOverlapAndEndsTheEpisode) {
  const intersection::Intersection x{intersection::IntersectionSpec{}};
  // The ego parked on ctp1 across the oncoming lane; a straight-going vehicle runs into it.
  OncomingSpec o;
  o.distance_m = 45.0;
  o.speed_mps = 10.0;
  scene::EgoLimits at_once;  // commands applied at once, so that the ego stops where the test puts it
  at_once.jerk_mps3 = 0.0;
  World w(x, scene::PathFamily::ctp, {0.0, 0.0, {}}, {o}, WorldParams{}, 1, at_once);
  w.advance(1.0, true, 0, 4.0);   // drive onto the arc...
  w.advance(-4.0, false, 0, 1.0);  // ...and stop in the oncoming lane (s = 10 m)
  EXPECT_NEAR(w.ego_s_m(), 10.0, 0.05);
  for (int k = 0; k < 20 && w.outcome() == Outcome::running; ++k) w.advance(-4.0, false, 0, 0.5);
  EXPECT_EQ(w.outcome(), Outcome::collision);
  EXPECT_DOUBLE_EQ(w.min_distance_m(), 0.0);
  EXPECT_TRUE(w.came_too_close());
}

TEST(World, LateVehicleIsInvisibleUntilItAppears) {
  const intersection::Intersection x{intersection::IntersectionSpec{}};
  OncomingSpec o;
  o.appear_s = 2.0;
  World w(x, scene::PathFamily::ctp, {20.0, 5.0, {}}, {o}, WorldParams{}, 1);
  EXPECT_TRUE(w.perceive().others.empty());
  w.advance(0.0, false, -1, 2.0);
  EXPECT_EQ(w.perceive().others.size(), 1U);
  EXPECT_NEAR(w.vehicles()[0].s_m, -30.0, 1e-9);  // it appears where it was specified
}

TEST(World, TheSharedRulesOfTheEgoAndTheFollowers) {
  // Time to collision: closing head-on, at the distance less the radius over the closing speed.
  for (double d : {3.0, 10.0, 40.0}) {
    for (double v : {0.5, 2.0, 9.0}) {
      EXPECT_NEAR(time_to_collision_s({d, 0.0}, {-v, 0.0}, 1.0), (d - 1.0) / v, 1e-9);
      EXPECT_EQ(time_to_collision_s({d, 0.0}, {v, 0.0}, 1.0), std::numeric_limits<double>::infinity());  // parting
      EXPECT_EQ(time_to_collision_s({d, 5.0}, {-v, 0.0}, 1.0), std::numeric_limits<double>::infinity());  // passing beside
    }
  }
  EXPECT_EQ(time_to_collision_s({0.5, 0.0}, {1.0, 0.0}, 1.0), 0.0);
  // The committed path, else the first turn ahead, else the last.
  const std::vector<double> turns{2.0, 5.0, 9.0};
  EXPECT_EQ(path_to_commit(turns, 0.0, 2, 3), 2);
  EXPECT_EQ(path_to_commit(turns, 0.0, -1, 3), 0);
  EXPECT_EQ(path_to_commit(turns, 5.0, -1, 3), 1);
  EXPECT_EQ(path_to_commit(turns, 9.5, -1, 3), 2);
  // Car following: room to stop from the safe speed down to the leader's.
  const WorldParams p;
  for (double room : {0.0, 1.0, 12.0}) {
    for (double lead : {0.0, 3.0}) {
      const double v = follow_safe_speed_mps(room, lead, p.follow_brake_mps2);
      EXPECT_NEAR((v * v - lead * lead) / (2.0 * p.follow_brake_mps2), room, 1e-9);
    }
  }
  EXPECT_EQ(follow_safe_speed_mps(-50.0, 3.0, p.follow_brake_mps2), 0.0);
  EXPECT_EQ(follow_look_ahead_m(0.0, p), 10.0);
  EXPECT_NEAR(follow_look_ahead_m(15.0, p, 2.0), 15.0 * p.follow_reaction_s + 225.0 / (2.0 * p.follow_brake_mps2) + p.follow_min_gap_m + 2.0, 1e-9);
}

// reserve_record holds the whole episode, whatever its decision period against the physics step,
// and the avoidability check's extension: the simulation loop never reallocates the record.
TEST(World, TheReservedRecordHoldsTheEpisodeAndItsExtension) {
  const intersection::Intersection x{intersection::IntersectionSpec{}};
  OncomingSpec o;
  o.distance_m = 60.0;
  WorldParams p;
  p.time_limit_s = 3.0;
  for (double decision_s : {0.02, 0.05, 0.074, 0.075, 0.076, 0.3, 0.5, 0.7}) {
    World w(x, scene::PathFamily::ctp, {40.0, 0.0, {}}, {o, o}, p, 1, instant());  // standing: a timeout
    w.reserve_record(decision_s, 4.0);
    const std::size_t record = w.record_times_s().capacity(), ego = w.ego_record().capacity(), samples = w.ego_trajectory().capacity();
    const auto* first = w.record_times_s().data();
    while (w.outcome() == Outcome::running) w.advance(0.0, false, -1, decision_s);
    w.extend_vehicle_record(w.time_s() + 4.0);
    EXPECT_EQ(w.outcome(), Outcome::timeout);
    EXPECT_EQ(w.record_times_s().capacity(), record) << decision_s;
    EXPECT_EQ(w.record_times_s().data(), first) << decision_s;
    EXPECT_EQ(w.ego_record().capacity(), ego) << decision_s;
    EXPECT_EQ(w.ego_trajectory().capacity(), samples) << decision_s;
    EXPECT_LE(w.record_times_s().size(), record);
  }
}

TEST(World, BadSpecsAreErrors) {
  const intersection::Intersection x{intersection::IntersectionSpec{}};
  OncomingSpec o;
  o.approach = intersection::Arm::south;
  EXPECT_THROW(World(x, scene::PathFamily::ctp, {}, {o}, WorldParams{}, 1), InvalidInputError);
  o = {};
  o.lane = 5;
  EXPECT_THROW(World(x, scene::PathFamily::ctp, {}, {o}, WorldParams{}, 1), InvalidInputError);
  o = {};
  o.speed_mps = -1;
  EXPECT_THROW(World(x, scene::PathFamily::ctp, {}, {o}, WorldParams{}, 1), InvalidInputError);
}

}  // namespace
}  // namespace ctp::sim

namespace ctp::sim {
namespace {

/// The speed of the only vehicle of a world after each of `times_s` (no ego in its way).
std::vector<double> speeds_of(const OncomingSpec& o, const std::vector<double>& times_s) {
  const intersection::Intersection x{intersection::IntersectionSpec{}};
  World w(x, scene::PathFamily::ctp, {30.0, 0.0, {}}, {o}, WorldParams{}, 3, scene::EgoLimits{});
  std::vector<double> out;
  for (double t : times_s) {
    w.advance(0.0, false, -1, t - w.time_s());
    out.push_back(w.vehicles()[0].v_mps);
  }
  return out;
}

TEST(WorldBehaviours, ACreepingVehicleHoldsItsCreepSpeedUntilItMovesOffThenReachesItsCruise) {
  OncomingSpec o;
  o.distance_m = 40.0;
  o.speed_mps = 9.0;
  o.start_speed_mps = 1.5;
  o.move_off_s = 3.0;
  const WorldParams p;
  const auto v = speeds_of(o, {1.0, 2.95, 3.5, 3.0 + 7.5 / p.comfort_accel_mps2 + 0.5});
  EXPECT_NEAR(v[0], 1.5, 1e-9);
  EXPECT_NEAR(v[1], 1.5, 1e-9);
  EXPECT_GT(v[2], 1.5);  // moving off, at the comfortable acceleration
  EXPECT_LE(v[2], 1.5 + 0.55 * p.comfort_accel_mps2 + 1e-9);
  EXPECT_NEAR(v[3], 9.0, 1e-6);
}

TEST(WorldBehaviours, AStoppedVehicleStandsStillUntilItMovesOff) {
  const intersection::Intersection x{intersection::IntersectionSpec{}};
  OncomingSpec o;
  o.distance_m = 1.0;
  o.start_speed_mps = 0.0;
  o.move_off_s = 2.0;
  World w(x, scene::PathFamily::ctp, {30.0, 0.0, {}}, {o}, WorldParams{}, 3, scene::EgoLimits{});
  w.advance(0.0, false, -1, 1.9);
  EXPECT_DOUBLE_EQ(w.vehicles()[0].s_m, -1.0);
  EXPECT_DOUBLE_EQ(w.vehicles()[0].v_mps, 0.0);
  w.advance(0.0, false, -1, 1.0);
  EXPECT_GT(w.vehicles()[0].s_m, -1.0);
  EXPECT_GT(w.vehicles()[0].v_mps, 0.0);
}

TEST(WorldBehaviours, ADriverSpeedsUpOrSlowsDownMidWay) {
  for (double to : {3.0, 14.0}) {
    OncomingSpec o;
    o.distance_m = 80.0;
    o.speed_mps = 8.0;
    o.speed_change_at_s = 1.0;
    o.speed_change_to_mps = to;
    const auto v = speeds_of(o, {0.95, 10.0});
    EXPECT_NEAR(v[0], 8.0, 1e-9) << to;
    EXPECT_NEAR(v[1], to, 1e-6) << to;
  }
}

TEST(WorldBehaviours, TheirFieldsComeInPairs) {
  OncomingSpec o;
  o.move_off_s = 2.0;
  EXPECT_THROW(o.validate(), FieldError);  // moving off from which speed?
  o.start_speed_mps = 0.0;
  EXPECT_NO_THROW(o.validate());
  o.speed_change_at_s = 1.0;
  EXPECT_THROW(o.validate(), FieldError);
  o.speed_change_to_mps = 4.0;
  EXPECT_NO_THROW(o.validate());
}

}  // namespace
}  // namespace ctp::sim

namespace ctp::sim {
namespace {

/// Drives the world with a constant command (full speed ahead, turning onto path 0 at once) and
/// returns the ego's record.
std::vector<EgoRecord> drive_flat_out(bool stop_required, const scene::EgoLimits& limits, double start_speed_mps) {
  const intersection::Intersection x{intersection::IntersectionSpec{}};
  EgoStart ego{40.0, start_speed_mps, {}};  // room to stop at the envelope's braking from 12 m/s
  ego.stop_required = stop_required;
  World w(x, scene::PathFamily::ctp, ego, {}, WorldParams{}, 1, limits);
  while (w.outcome() == Outcome::running) w.advance(2.0, w.ego_path() < 0, 0, 0.5);
  EXPECT_EQ(w.outcome(), Outcome::goal);
  EXPECT_EQ(w.stop_line().made, stop_required);
  EXPECT_FALSE(w.stop_line().pending);
  return w.ego_record();
}

// ego.stop_required: however the planner commands, the controller brings the ego to a full stop
// with its front at the stop line (s = 0) before it passes it, then lets it go on; without it the
// same commands drive through without stopping.
TEST(World, AnOwedStopIsMadeAtTheLineBeforeTheEgoGoesOn) {
  const WorldParams p;
  for (const scene::EgoLimits& limits : {scene::EgoLimits{}, instant()}) {
    for (double v0 : {3.0, 8.0, 12.0}) {
      const double stop_at = -0.5 * scene::VehicleSize{}.length_m;
      const std::vector<EgoRecord> with = drive_flat_out(true, limits, v0);
      std::optional<std::size_t> stopped;
      for (std::size_t k = 0; k < with.size(); ++k) {
        if (!stopped && with[k].v_mps < p.stop_speed_mps) stopped = k;
        // Never past the line before the stop; the stop itself within the zone.
        if (!stopped) {
          EXPECT_LE(with[k].s_m, stop_at + 0.4) << v0 << " t " << with[k].t_s;
        }
      }
      ASSERT_TRUE(stopped.has_value()) << v0;
      EXPECT_NEAR(with[*stopped].s_m, stop_at, p.stop_zone_m) << v0;
      EXPECT_LE(with[*stopped].s_m, stop_at + 0.4) << v0;  // the jerk-limited controller runs at most 0.4 m past the cap
      EXPECT_GT(with.back().s_m, 10.0);                      // and then on through the junction
      const std::vector<EgoRecord> without = drive_flat_out(false, limits, v0);
      for (const EgoRecord& r : without) EXPECT_GT(r.v_mps, p.stop_speed_mps) << v0 << " t " << r.t_s;
    }
  }
}

}  // namespace
}  // namespace ctp::sim
