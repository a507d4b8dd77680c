#include "ctp/leftturn/model.h"
#include "ctp/leftturn/planner.h"
#include "ctp/leftturn/policies.h"
#include "ctp/leftturn/profile.h"
#include "ctp/leftturn/shield.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <set>

#include "ctp/common/error.h"
#include "ctp/common/testing/error_message.h"

namespace ctp::leftturn {
namespace {

/// The paper's intersection: its three CTP paths, line, arc, line (no clothoid transitions, no
/// road-geometry path before them: what the paper profile sets).
intersection::IntersectionSpec paper_spec() {
  intersection::IntersectionSpec s;
  s.paths.transition_m = 0.0;
  s.paths.road_geometry_path = false;
  return s;
}

// Most tests check the paper's model (profile paper: its actions applied at once); the jerk-limited ego, the default, has its own.
struct Fixture {
  explicit Fixture(ModelParams p = paper_model())
      : scene{x, scene::PathFamily::ctp, {}, ego_limits(p)}, model{scene, std::move(p), &belief} {
    scene.add_vehicle(intersection::Arm::north, 0);
    // Mutating the scene after the model was built is fine: the model holds a pointer.
  }
  intersection::Intersection x{paper_spec()};
  scene::Scene scene;
  RootBelief belief{};
  Model model;

  State state(double ego_s, double ego_v, double other_s, double other_v, int intention) const {
    State s;
    s.ego_s_m = ego_s;
    s.ego_v_mps = ego_v;
    s.n_others = 1;
    s.others[0] = {static_cast<float>(other_s), static_cast<float>(other_v), static_cast<std::uint8_t>(intention)};
    return s;
  }
};

constexpr int kLeft = 0;
constexpr int kStraight = 1;
constexpr int kRight = 2;

TEST(LeftTurnModel, KinematicsFollowTheTransitionEquation) {
  Fixture f;
  pomdp::Rng rng(1);
  const State s = f.state(-20.0, 5.0, -60.0, 8.0, kStraight);
  for (int i = 0; i < f.model.params().num_accels(); ++i) {
    const double a = f.model.params().accelerations_mps2[static_cast<std::size_t>(i)];
    const State n = f.model.next_state(s, f.model.encode(i, false), rng);
    const double dt = 0.5;
    EXPECT_NEAR(n.ego_s_m, -20.0 + 5.0 * dt + 0.5 * a * dt * dt, 1e-12) << a;
    EXPECT_NEAR(n.ego_v_mps, 5.0 + a * dt, 1e-12);
    EXPECT_NEAR(n.others[0].s_m, -60.0 + 8.0 * dt, 1e-12);  // constant speed
    EXPECT_DOUBLE_EQ(n.others[0].v_mps, 8.0);
  }
}

// The comfort profile's ego: its acceleration moves towards the command at jerk_mps3, carried in the state,
// so that consecutive steps compose into one continuous motion (as the world moves it).
TEST(LeftTurnModel, TheEgosAccelerationMovesTowardsTheCommandAtTheJerkLimit) {
  Fixture f{comfort_model()};
  pomdp::Rng rng(1);
  const ModelParams& p = f.model.params();
  ASSERT_GT(p.jerk_mps3, 0.0);
  State s = f.state(-30.0, 5.0, -60.0, 8.0, kStraight);
  const int top = p.num_accels() - 1;
  const double a_top = p.accelerations_mps2[static_cast<std::size_t>(top)];
  scene::LonState expect{5.0, 0.0};
  double s_expect = -30.0;
  for (int k = 0; k < 3; ++k) {
    s = f.model.next_state(s, f.model.encode(top, false), rng);
    const scene::LonMotion m = scene::ramp_motion(expect, a_top, p.jerk_mps3, p.step_s, p.max_speed_mps);
    s_expect += m.ds_m;
    expect = m.end;
    EXPECT_NEAR(s.ego_s_m, s_expect, 1e-4) << k;
    EXPECT_NEAR(s.ego_v_mps, expect.v_mps, 1e-4) << k;
    EXPECT_NEAR(s.ego_a_mps2, expect.a_mps2, 1e-5) << k;
    EXPECT_LE(s.ego_a_mps2, a_top + 1e-6);
  }
  // After one step the acceleration has moved by at most jerk x step from 0.
  const State one = f.model.next_state(f.state(-30.0, 5.0, -60.0, 8.0, kStraight), f.model.encode(top, false), rng);
  EXPECT_LE(one.ego_a_mps2, p.jerk_mps3 * p.step_s + 1e-6);
  // The braking command ramps down the same way, and emergency braking ramps at its own jerk.
  const State brake = f.model.next_state(f.state(-30.0, 5.0, -60.0, 8.0, kStraight), f.model.encode(0, false), rng);
  EXPECT_GE(brake.ego_a_mps2, -p.jerk_mps3 * p.step_s - 1e-6);
  const pomdp::Action e = f.model.emergency_action();
  ASSERT_NE(e, pomdp::kNoAction);
  EXPECT_TRUE(f.model.decode(e).emergency);
  const State hard = f.model.next_state(f.state(-30.0, 5.0, -60.0, 8.0, kStraight), e, rng);
  EXPECT_LT(hard.ego_v_mps, brake.ego_v_mps);
}

TEST(LeftTurnModel, SpeedStaysWithinPhysicalLimits) {
  Fixture f;
  pomdp::Rng rng(1);
  const State slow = f.state(-20.0, 1.0, -60.0, 8.0, kStraight);
  const State n = f.model.next_state(slow, f.model.encode(0, false), rng);  // -4 m/s^2 from 1 m/s
  EXPECT_DOUBLE_EQ(n.ego_v_mps, 0.0);
  EXPECT_NEAR(n.ego_s_m, -20.0 + 1.0 * 0.25 / 2.0, 1e-12);  // stops after 0.25 s, never reverses
  EXPECT_LT(f.model.reward(slow, f.model.encode(0, false), n), -2.9e4);  // the paper's backwards penalty
  const State fast = f.state(-40.0, 13.5, -60.0, 8.0, kStraight);
  EXPECT_DOUBLE_EQ(f.model.next_state(fast, f.model.encode(8, false), rng).ego_v_mps, 14.0);
}

TEST(LeftTurnModel, LegalActionsDependOnCommitment) {
  Fixture f;
  pomdp::ActionList list;
  State s = f.state(-10.0, 5.0, -60.0, 8.0, kStraight);
  f.model.legal_actions(s, list);
  EXPECT_EQ(list.size(), 18U);
  std::set<pomdp::Action> distinct(list.begin(), list.end());
  EXPECT_EQ(distinct.size(), 18U);
  s.path = 1;
  f.model.legal_actions(s, list);
  EXPECT_EQ(list.size(), 9U);  // once committed the turn flag is gone: no duplicate actions
  // The baseline has one path: never a turn flag.
  scene::Scene base(f.x, scene::PathFamily::baseline);
  RootBelief b;
  Model m(base, paper_model(), &b);
  pomdp::Rng rng(0);
  const State s0 = m.sample_initial(rng);
  EXPECT_EQ(s0.path, 0);
  m.legal_actions(s0, list);
  EXPECT_EQ(list.size(), 9U);
}

// Commands that move the ego alike (braking at a standstill, more than a speed cap allows) have
// one representative, which moves the ego exactly as each of them and is rewarded at least as
// well; the search still offers every command.
TEST(LeftTurnModel, EachCommandHasARepresentativeThatMovesTheEgoAlike) {
  Fixture f;
  const int na = f.model.params().num_accels();
  int states = 0, collapsed = 0;
  for (int path : {-1, 0, 1, 2}) {
    for (double ego_s : {-30.0, -6.0, -0.5, 2.0, 4.0, 7.0, 10.0, 16.0, 25.0}) {
      for (double ego_v : {0.0, 0.4, 1.0, 3.0, 4.2, 6.0, 6.7, 9.0, 13.9, 14.0}) {
        State s = f.state(ego_s, ego_v, -40.0, 9.0, kStraight);
        s.path = static_cast<std::int8_t>(path);
        pomdp::ActionList list;
        f.model.legal_actions(s, list);
        const bool turn_flag = path < 0;
        ASSERT_EQ(list.size(), static_cast<std::size_t>(turn_flag ? 2 * na : na));
        std::set<pomdp::Action> reps;
        for (int t = 0; t < 2; ++t) {
          for (int i = 0; i < na; ++i) {
            const pomdp::Action a = f.model.encode(i, t == 1);
            const pomdp::Action c = f.model.canonical_action(s, a);
            reps.insert(c);
            EXPECT_EQ(f.model.decode(c).turn, t == 1 && turn_flag);
            EXPECT_EQ(f.model.canonical_action(s, c), c);
            pomdp::Rng r1(3), r2(3);
            const State next_a = f.model.next_state(s, a, r1);
            const State next_c = f.model.next_state(s, c, r2);
            EXPECT_EQ(next_a, next_c) << path << " " << ego_s << " " << ego_v << " " << a;
            EXPECT_GE(f.model.reward(s, c, next_c), f.model.reward(s, a, next_a));
            // At a standstill braking is holding: the representative never brakes.
            if (ego_v == 0.0) {
              EXPECT_GE(f.model.decode(c).accel_mps2, 0.0);
            }
          }
        }
        // Representatives are distinct motions (with the same turn flag).
        for (const pomdp::Action a : reps) {
          for (const pomdp::Action b : reps) {
            if (a < b && f.model.decode(a).turn == f.model.decode(b).turn) {
              EXPECT_FALSE(f.model.ego_motion(s, a) == f.model.ego_motion(s, b)) << path << " " << ego_s << " " << ego_v;
            }
          }
        }
        ++states;
        collapsed += reps.size() < list.size() ? 1 : 0;
      }
    }
  }
  EXPECT_EQ(states, 4 * 9 * 10);
  EXPECT_GT(collapsed, 40);      // standstills and speed caps
  EXPECT_LT(collapsed, states);  // but most states keep every command distinct
}

TEST(LeftTurnModel, TurningCommitsToTheNextCtpAhead) {
  Fixture f;
  pomdp::Rng rng(1);
  // CTPs at 2.55, 5.1 and 7.65 m.
  EXPECT_EQ(f.model.commit_path(-5.0), 0);
  EXPECT_EQ(f.model.commit_path(2.55), 0);
  EXPECT_EQ(f.model.commit_path(3.0), 1);
  EXPECT_EQ(f.model.commit_path(6.0), 2);
  EXPECT_EQ(f.model.commit_path(9.0), 2);
  const int keep = f.model.accel_index(0.0);
  State s = f.state(3.0, 2.0, -80.0, 8.0, kStraight);
  EXPECT_EQ(f.model.next_state(s, f.model.encode(keep, true), rng).path, 1);
  EXPECT_EQ(f.model.next_state(s, f.model.encode(keep, false), rng).path, -1);
  // Past the last CTP without turning: the last path is taken.
  s.ego_s_m = 7.0;
  EXPECT_EQ(f.model.next_state(s, f.model.encode(keep, false), rng).path, 2);
  // Once committed the flag is ignored.
  s.path = 0;
  EXPECT_EQ(f.model.next_state(s, f.model.encode(keep, true), rng).path, 0);
}

TEST(LeftTurnModel, GoalIsTerminalAndRewarded) {
  Fixture f;
  pomdp::Rng rng(1);
  State s = f.state(0.0, 5.0, -200.0, 0.0, kStraight);
  s.path = 0;
  s.ego_s_m = f.scene.ego_path(0).goal_s_m - 1.0;
  const auto r = f.model.step(s, f.model.encode(f.model.accel_index(0.0), false), rng);
  EXPECT_TRUE(r.terminal);
  EXPECT_EQ(r.next.status, Status::goal);
  EXPECT_GT(r.reward, 3.9e6);
  EXPECT_DOUBLE_EQ(f.model.heuristic(r.next), 0.0);
}

TEST(LeftTurnModel, CrossingAStraightVehicleIsACollision) {
  Fixture f;
  pomdp::Rng rng(1);
  // The ego on ctp1 in the middle of the oncoming lane, the oncoming vehicle arriving there.
  const auto& regions = f.scene.other(0).conflicts[0][kStraight];
  ASSERT_FALSE(regions.empty());
  const double ego_mid = 0.5 * (regions[0].ego_s.begin_m + regions[0].ego_s.end_m);
  const double other_mid = 0.5 * (regions[0].other_s.begin_m + regions[0].other_s.end_m);
  State s = f.state(ego_mid, 0.0, other_mid - 2.0, 8.0, kStraight);
  s.path = 0;
  const auto r = f.model.step(s, f.model.encode(f.model.accel_index(0.0), false), rng);
  EXPECT_EQ(r.next.status, Status::collision);
  EXPECT_LT(r.reward, -3.9e6);
  // The same vehicle turning right never comes near the ego's path.
  State t = s;
  t.others[0].intention = kRight;
  EXPECT_EQ(f.model.step(t, f.model.encode(f.model.accel_index(0.0), false), rng).next.status, Status::running);
}

TEST(LeftTurnModel, StepIsTheCompositionOfTheSplitParts) {
  Fixture f;
  ModelParams p;
  p.obs_noise_m = 0.3;
  p.obs_noise_mps = 0.2;
  Model noisy(f.scene, p, &f.belief);
  for (int k = 0; k < 50; ++k) {
    const State s = f.state(-10.0 + 0.4 * k, 3.0, -10.0 + 0.3 * k, 7.0, k % 3);
    const pomdp::Action a = static_cast<pomdp::Action>(k % 18);
    pomdp::Rng r1(k), r2(k);
    const auto whole = noisy.step(s, a, r1);
    const State n = noisy.next_state(s, a, r2);
    const Observation o = noisy.observation(s, a, n, r2);
    EXPECT_EQ(whole.next, n);
    EXPECT_EQ(whole.observation, o);
    EXPECT_DOUBLE_EQ(whole.reward, noisy.reward(s, a, n));
    EXPECT_EQ(whole.terminal, noisy.is_terminal(n));
  }
}

TEST(LeftTurnModel, ObservationKeyIgnoresVehiclesBehindTheirStopLine) {
  Fixture f;
  const State a = f.state(-10.0, 3.0, -30.0, 8.0, kLeft);
  State b = a;
  b.others[0] = {-25.0, 9.0, kStraight};
  EXPECT_EQ(f.model.obs_key(f.model.observe(a)), f.model.obs_key(f.model.observe(b)));
  // Inside the intersection the routes part, and so do the keys.
  State c = a;
  State d = a;
  c.others[0] = {6.0, 8.0, kLeft};
  d.others[0] = {6.0, 8.0, kRight};
  EXPECT_NE(f.model.obs_key(f.model.observe(c)), f.model.obs_key(f.model.observe(d)));
  // 1 m cells: a few centimetres do not change the branch, two metres do.
  State e = c;
  e.others[0].s_m += 0.01F;
  State g = c;
  g.others[0].s_m += 2.0F;
  const auto kc = f.model.obs_key(f.model.observe(c));
  EXPECT_TRUE(kc == f.model.obs_key(f.model.observe(e)) || std::floor(f.model.observe(c).others[0].x_m) !=
                                                                    std::floor(f.model.observe(e).others[0].x_m));
  EXPECT_NE(kc, f.model.obs_key(f.model.observe(g)));
}

TEST(LeftTurnModel, HeuristicSeesTheGoalAndTheDanger) {
  Fixture f;
  // Nobody around: the heuristic reaches the goal, worth about the goal reward.
  const State free_road = f.state(-15.0, 6.0, -500.0, 0.0, kStraight);
  EXPECT_GT(f.model.heuristic(free_road), 2.0e6);
  // A straight-going vehicle about to cross: the heuristic's yielding policy avoids the collision,
  // so the value stays well above the collision penalty.
  const State blocked = f.state(-3.0, 4.0, -10.0, 9.0, kStraight);
  EXPECT_GT(f.model.heuristic(blocked), 0.0);
  pomdp::Rng rng(0);
  State x = blocked;
  for (int k = 0; k < 40 && x.status == Status::running; ++k) x = f.model.next_state(x, yield_action(f.model, x), rng);
  EXPECT_NE(x.status, Status::collision);
}

TEST(LeftTurnModel, AnUncommittedEgoWaitsOnTheApproachLineBeyondTheEarlierCtps) {
  Fixture f;
  State s = f.state(-10.0, 5.0, -40.0, 6.0, kStraight);
  EXPECT_EQ(f.model.wait_path(s), f.scene.num_paths() - 1);  // uncommitted: the approach line's path
  s.path = 0;
  EXPECT_EQ(f.model.wait_path(s), 0);
  // A straight-going vehicle that blocks for a long time: yielding, the uncommitted ego creeps
  // past ctp1 and ctp2 uncommitted (it can still turn at ctp3) and stops before ctp3's conflict
  // region.
  pomdp::Rng rng(0);
  State x = f.state(-10.0, 5.0, -30.0, 8.0, kStraight);
  for (int k = 0; k < 7 && x.status == Status::running; ++k) x = f.model.next_state(x, yield_action(f.model, x), rng);
  ASSERT_EQ(x.status, Status::running);
  EXPECT_LT(x.ego_v_mps, 2.5);  // braking to a stop
  EXPECT_EQ(x.path, -1);
  EXPECT_GT(x.ego_s_m, f.scene.ego_path(1).turn_s_m);
  double first_conflict = 1e9;
  for (const auto& c : f.scene.other(0).conflicts[2][kStraight]) first_conflict = std::min(first_conflict, c.ego_s.begin_m);
  EXPECT_LT(x.ego_s_m, first_conflict);
}

TEST(LeftTurnModel, ClearToGoOnlyWhenEveryPlausibleIntentionLeavesTheWayFree) {
  Fixture f;
  const int go = f.model.accel_index(2.0);
  const IntentionMask all{0b111};
  // The oncoming vehicle far away and slow: going now is clear whatever it intends.
  EXPECT_TRUE(clear_to_go(f.model, f.state(-2.0, 6.0, -120.0, 5.0, kStraight), f.model.encode(go, true), all, 24));
  // Close and fast: going now is not clear if it goes straight (the mask allows it) ...
  EXPECT_FALSE(clear_to_go(f.model, f.state(-2.0, 6.0, -12.0, 9.0, kStraight), f.model.encode(go, true), all, 24));
  // ... but is if it can only take a route that never meets ctp1 (where the turn commits to).
  for (int k = 0; k < scene::kNumIntentions; ++k) {
    if (!f.scene.other(0).conflicts[0][static_cast<std::size_t>(k)].empty()) continue;
    const IntentionMask only{static_cast<std::uint8_t>(1U << k)};
    EXPECT_TRUE(clear_to_go(f.model, f.state(-2.0, 6.0, -12.0, 9.0, k), f.model.encode(go, true), only, 24)) << k;
  }
}

TEST(LeftTurnModel, AContinuationPlanIsTheYieldingPolicyAndFixedAcrossHypotheses) {
  Fixture f;
  const IntentionMask all{0b111};
  std::vector<pomdp::Action> plan(25);
  int checked = 0, trapped_somewhere = 0;
  for (double ego_s : {-12.0, -4.0, 0.0, 3.0}) {
    for (double ego_v : {2.0, 6.0, 9.0}) {
      for (double other_s : {-40.0, -25.0, -12.0, -5.0}) {
        const State s = f.state(ego_s, ego_v, other_s, 11.0, kStraight);
        pomdp::ActionList list;
        f.model.legal_actions(s, list);
        for (const pomdp::Action act : list) {
          // The yielding plan replayed against every intention is avoidable() itself.
          const int n = continuation(f.model, s, act, all, 24, false, plan.data());
          ASSERT_GE(n, 1);
          EXPECT_EQ(plan[0], act);
          const bool safe_all = survives(f.model, s, plan.data(), n, all);
          EXPECT_EQ(safe_all, avoidable(f.model, s, act, all, 24)) << ego_s << " " << ego_v << " " << other_s << " " << act;
          // A plan that avoids every route avoids each one alone.
          int survived = 0;
          for (int k = 0; k < scene::kNumIntentions; ++k) {
            State h = s;
            h.others[0].intention = static_cast<std::uint8_t>(k);
            const bool ok = survives(f.model, h, plan.data(), n, IntentionMask{static_cast<std::uint8_t>(1U << k)});
            if (safe_all) {
              EXPECT_TRUE(ok) << k;
            }
            survived += ok ? 1 : 0;
          }
          trapped_somewhere += (!safe_all && survived > 0) ? 1 : 0;
          ++checked;
        }
      }
    }
  }
  EXPECT_GT(checked, 100);
  // Some plans fail against the union yet survive some intentions: what the shield's best effort ranks.
  EXPECT_GT(trapped_somewhere, 0);
}
// An ego that stopped exactly where the yielding policy stops it, at a conflict region's edge, can
// stop there: it must wait for the vehicle about to cross, not be taken as committed and sent on.
TEST(LeftTurnModel, AnEgoStoppedAtARegionsEdgeWaitsThere) {
  Fixture f;
  const auto& regions = f.scene.other(0).conflicts[0][static_cast<std::size_t>(kStraight)];
  ASSERT_FALSE(regions.empty());
  const intersection::ConflictRegion& c = regions.front();
  for (double gap : {0.05, 0.0505, 0.0495, 0.045, 0.041}) {  // at the stop point, and within its tolerance either side
    State s = f.state(c.ego_s.begin_m - gap, 0.0, c.other_s.begin_m - 6.0, 10.0, kStraight);
    s.path = 0;
    const ActionParts a = f.model.decode(yield_action(f.model, s));
    EXPECT_LE(a.accel_mps2, 0.0) << gap;
    // And it stays clear of the vehicle while it passes.
    EXPECT_TRUE(avoidable(f.model, s, yield_action(f.model, s), IntentionMask{1U << kStraight}, 24)) << gap;
  }
}

/// Calls `check(s, a, other_v)` for a grid of one straight-going vehicle's speed and distance and
/// of the ego's distance (7 m/s), and every legal action `a` from the state `s`.
template <typename Check>
void for_each_configuration(Fixture& f, Check check) {
  for (double other_v : {3.0, 6.0, 11.0}) {
    for (double other_s : {-30.0, -15.0, -6.0}) {
      for (double ego_s : {-8.0, -2.0, 2.0}) {
        const State s = f.state(ego_s, 7.0, other_s, other_v, kStraight);
        pomdp::ActionList list;
        f.model.legal_actions(s, list);
        for (const pomdp::Action a : list) check(s, a, other_v);
      }
    }
  }
}

TEST(LeftTurnModel, SlowingOtherVehiclesMoveLessAndTheChecksSeeIt) {
  Fixture f;
  const IntentionMask all{0b111};
  const double floor_mps = 4.0;
  int differs = 0;
  for_each_configuration(f, [&](const State& s, pomdp::Action a, double other_v) {
    const OtherMotion slow = OtherMotion::slowing(s, 2.0, floor_mps);
    // The slowed vehicle never overtakes the constant-speed one, never drops below the floor
    // (or its own speed, if slower), and the ego moves the same either way.
    State c = s, w = s;
    for (int k = 0; k < 12 && c.status == Status::running && w.status == Status::running; ++k) {
      c = f.model.move(c, a, nullptr);
      w = f.model.move(w, a, nullptr, &slow);
      EXPECT_LE(w.others[0].s_m, c.others[0].s_m + 1e-4F);
      EXPECT_GE(w.others[0].v_mps, std::min(other_v, floor_mps) - 1e-5);
      EXPECT_LE(w.others[0].v_mps, other_v + 1e-5);
      EXPECT_EQ(w.ego_s_m, c.ego_s_m);
    }
    const bool constant = avoidable(f.model, s, a, all, 24);
    const bool slowing = avoidable(f.model, s, a, all, 24, &slow);
    differs += constant != slowing ? 1 : 0;
    // Slowing changes nothing for a vehicle already at or below the floor speed.
    if (other_v <= floor_mps) {
      EXPECT_EQ(constant, slowing) << s.ego_s_m << " " << s.others[0].s_m << " " << a;
    }
  });
  // Some actions are safe only if the vehicle keeps its speed (or only if it slows): the second check matters.
  EXPECT_GT(differs, 0);
}

// Speeding up (the shield's third motion): the vehicle is never behind the constant-speed one,
// never faster than its speed plus the gain, reaches that ceiling at the given acceleration, and
// the check sees it: some actions are avoidable at constant speed and not when it speeds up.
TEST(LeftTurnModel, SpeedingOtherVehiclesMoveFurtherAndTheChecksSeeIt) {
  Fixture f;
  const IntentionMask all{0b111};
  int differs = 0;
  for_each_configuration(f, [&](const State& s, pomdp::Action a, double other_v) {
    const OtherMotion fast = OtherMotion::speeding(s, 1.0, 3.0);
    State c = s, w = s;
    for (int k = 0; k < 12 && c.status == Status::running && w.status == Status::running; ++k) {
      c = f.model.move(c, a, nullptr);
      w = f.model.move(w, a, nullptr, &fast);
      EXPECT_GE(w.others[0].s_m, c.others[0].s_m - 1e-4F);
      EXPECT_LE(w.others[0].v_mps, other_v + 3.0 + 1e-5);
      EXPECT_NEAR(w.others[0].v_mps, std::min(other_v + 3.0, other_v + 1.0 * 0.5 * (k + 1)), 1e-4);
      EXPECT_EQ(w.ego_s_m, c.ego_s_m);
    }
    differs += avoidable(f.model, s, a, all, 24) != avoidable(f.model, s, a, all, 24, &fast) ? 1 : 0;
  });
  EXPECT_GT(differs, 0);
}

TEST(ModelParams, BadValuesNameTheField) {
  ModelParams p;
  p.discount = 1.5;
  EXPECT_THROW(p.validate(), InvalidInputError);
  p = {};
  p.accelerations_mps2 = {1, 0};
  EXPECT_THROW(p.validate(), InvalidInputError);
  p = {};
  p.step_s = 0;
  try {
    p.validate();
    FAIL();
  } catch (const InvalidInputError& e) {
    EXPECT_NE(std::string(e.what()).find("planner.model.step_s = 0: expected 0.01 to 5 s"), std::string::npos) << e.what();
  }
  // Values no vehicle or sensor can mean are refused, not run (a 1e6 s step collided at once).
  auto refused = [](const std::function<void(ModelParams&)>& set, const std::string& what) {
    ModelParams q;
    set(q);
    const std::string m = ctp::testing::error_message([&] { q.validate(); });
    EXPECT_NE(m.find(what), std::string::npos) << m;
  };
  refused([](ModelParams& q) { q.step_s = 1e6; }, "step_s = 1e+06");
  refused([](ModelParams& q) { q.max_speed_mps = 1e-9; }, "max_speed_mps");
  refused([](ModelParams& q) { q.obs_cell_m = 1e-300; }, "obs_cell_m");
  refused([](ModelParams& q) { q.reward.goal = 1e308; }, "reward.goal");
  refused([](ModelParams& q) { q.stop_margin_m = 1e9; }, "stop_margin_m");
  EXPECT_NO_THROW(ModelParams{}.validate());
}

}  // namespace
}  // namespace ctp::leftturn

namespace ctp::leftturn {
namespace {

TEST(LeftTurnModel, AVehicleThatAppearsLaterIsImplicitInOlderStates) {
  intersection::Intersection x{intersection::IntersectionSpec{}};
  scene::Scene scene(x, scene::PathFamily::ctp);
  RootBelief belief;
  belief.ego_s_m = -20.0;
  belief.ego_v_mps = 5.0;
  Model model(scene, ModelParams{}, &belief);
  pomdp::Rng rng(3);
  std::vector<State> states;
  for (int i = 0; i < 300; ++i) states.push_back(model.sample_initial(rng));
  const State before = model.next_state(states[0], model.encode(4, false), rng);
  // A vehicle appears on the north arm at decision step 0, 30 m out at 8 m/s.
  const int id = scene.add_vehicle(intersection::Arm::north, 0);
  scene.set_appearance(id, 0, -30.0, 8.0, {1.0, 1.0, 1.0});
  // Stored states and transitions are unchanged...
  EXPECT_EQ(model.next_state(states[0], model.encode(4, false), rng), before);
  // ...the implicit vehicle moves at its first-seen speed from where it was first seen...
  const OtherState o = model.vehicle(before, id);
  EXPECT_NEAR(o.s_m, -30.0 + 8.0 * 0.5, 1e-12);
  EXPECT_EQ(model.observe(before).n_others, 1);
  // ...and its intention, fixed per particle, follows the prior over the particles.
  std::array<int, 3> counts{};
  for (const State& s : states) {
    const OtherState a = model.vehicle(s, id);
    EXPECT_EQ(a.intention, model.vehicle(model.next_state(s, 4, rng), id).intention);
    ++counts[a.intention];
  }
  for (int c : counts) EXPECT_GT(c, 60);
  // The repair predicate flags leaf values (it will reach the conflict zone within the look-ahead)
  // but not the transitions.
  const pomdp::ChangeMask m = model.change_for_new_vehicle(before, id);
  EXPECT_NE(m & pomdp::kChangeHeuristic, 0U);
  EXPECT_EQ(m & pomdp::kChangeTransition, 0U);
}

/// A scene with a vehicle on each other arm (the default intersection) and random states around
/// the junction, for the properties below.
struct Crowd {
  Crowd() : scene{x, scene::PathFamily::ctp}, model{scene, ModelParams{}, &belief} {
    for (intersection::Arm a : {intersection::Arm::north, intersection::Arm::east, intersection::Arm::west}) {
      scene.add_vehicle(a, 0);
      scene.add_vehicle(a, 0, {5.2, 2.1});
    }
  }
  State random_state(pomdp::Rng& rng) const {
    State s;
    s.ego_s_m = -30.0 + 40.0 * rng.uniform();
    s.ego_v_mps = 8.0 * rng.uniform();
    s.path = rng.uniform() < 0.3 ? static_cast<std::int8_t>(rng() % static_cast<std::uint64_t>(scene.num_paths())) : std::int8_t{-1};
    s.n_others = static_cast<std::uint8_t>(scene.num_others());
    for (int i = 0; i < scene.num_others(); ++i) {
      auto k = static_cast<std::uint8_t>(rng() % 3);
      while (!scene.other(i).possible[k]) k = static_cast<std::uint8_t>((k + 1) % 3);
      s.others[static_cast<std::size_t>(i)] = {static_cast<float>(-60.0 + 70.0 * rng.uniform()), static_cast<float>(10.0 * rng.uniform()), k};
    }
    return s;
  }
  intersection::Intersection x{intersection::IntersectionSpec{}};
  scene::Scene scene;
  RootBelief belief{};
  Model model;
};

// The clearance checks remembered along a chain of steps (the heuristic's look-ahead) decide
// every check as computing it afresh does: the same states, collisions included, bit for bit.
TEST(LeftTurnModel, RememberedClearanceChecksGiveTheSameSteps) {
  Crowd c;
  pomdp::Rng rng(7);
  const IntentionMask all{0b111, 0b111, 0b111, 0b111, 0b111, 0b111};
  pomdp::ActionList actions;
  int collisions = 0;
  for (int chain = 0; chain < 400; ++chain) {
    State x = c.random_state(rng);
    const IntentionMask* mask = chain % 2 == 0 ? nullptr : &all;
    const OtherMotion slow = OtherMotion::slowing(x, 2.0, 3.0);
    const OtherMotion* motion = chain % 3 == 0 ? &slow : nullptr;
    Model::Proximity near;
    for (int k = 0; k < 24 && x.status == Status::running; ++k) {
      c.model.legal_actions(x, actions);
      const pomdp::Action a = actions[static_cast<std::size_t>(rng() % actions.size())];
      const State fresh = c.model.move(x, a, mask, motion);
      x = c.model.move(x, a, mask, motion, near);
      ASSERT_EQ(x, fresh) << "chain " << chain << " step " << k;
    }
    collisions += x.status == Status::collision ? 1 : 0;
  }
  // Both outcomes are exercised: chains that end in a collision and chains that do not.
  EXPECT_GT(collisions, 40);
  EXPECT_LT(collisions, 360);
}

// The heuristic is the better of the going and the yielding policy's look-aheads, each step by
// step as next_state and reward define them (the shared part is computed once: the same value).
TEST(LeftTurnModel, TheHeuristicIsTheBetterOfTheTwoPoliciesLookAheads) {
  Crowd c;
  pomdp::Rng rng(11);
  pomdp::Rng unused(0);
  std::set<bool> policies_differ;
  for (int n = 0; n < 300; ++n) {
    const State s = c.random_state(rng);
    std::array<double, 2> value{};
    for (int policy = 0; policy < 2; ++policy) {
      State x = s;
      double g = 1.0;
      for (int k = 0; k < c.model.params().heuristic_steps && x.status == Status::running; ++k) {
        const pomdp::Action a = policy == 0 ? go_action(c.model, x) : yield_action(c.model, x);
        const State next = c.model.next_state(x, a, unused);
        value[static_cast<std::size_t>(policy)] += g * c.model.reward(x, a, next);
        g *= c.model.params().discount;
        x = next;
      }
    }
    policies_differ.insert(value[0] != value[1]);
    ASSERT_EQ(c.model.heuristic(s), std::max(value[0], value[1])) << n;
  }
  EXPECT_EQ(policies_differ.size(), 2U);  // states where the policies agree, and where they do not
}

}  // namespace
}  // namespace ctp::leftturn
