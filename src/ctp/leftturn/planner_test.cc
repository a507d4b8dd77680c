#include "ctp/leftturn/planner.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "ctp/common/error.h"
#include "ctp/leftturn/policies.h"
#include "ctp/leftturn/profile.h"
#include "ctp/scene/kinematics.h"

namespace ctp::leftturn {
namespace {

/// Moves the ego over one decision step as the model and the world do (scene::travel: exact when it
/// stops inside the step).
void move_ego(double& s_m, double& v_mps, double a_mps2) {
  const PlannerParams p;
  s_m += scene::travel(v_mps, a_mps2, p.model.step_s, p.model.max_speed_mps);
  v_mps = scene::speed_after(v_mps, a_mps2, p.model.step_s, p.model.max_speed_mps);
}

scene::Perception input(double ego_s, double ego_v, int path, const scene::Scene* scene_for_routes, double other_s, int intention) {
  scene::Perception in;
  in.ego_s_m = ego_s;
  in.ego_v_mps = ego_v;
  in.ego_path = path;
  if (scene_for_routes != nullptr) {
    scene::PerceivedVehicle v;
    v.id = 7;
    v.approach = intersection::Arm::north;
    v.lane = 0;
    v.position = scene_for_routes->other(0).routes[static_cast<std::size_t>(intention)].point_at(other_s);
    v.speed_mps = 8.0;
    in.others.push_back(v);
  }
  return in;
}

TEST(Planner, SameSeedAndIterationsGiveTheSameDecisions) {
  const intersection::Intersection x{intersection::IntersectionSpec{}};
  scene::Scene probe(x, scene::PathFamily::ctp);
  probe.add_vehicle(intersection::Arm::north, 0);
  auto run = [&] {
    PlannerParams p;
    p.seed = 5;
    Planner planner(x, p);
    std::vector<double> out;
    double ego_s = -20.0;
    double v = 6.0;
    int path = -1;
    for (int k = 0; k < 4; ++k) {
      const PlannerDecision d = planner.step(input(ego_s, v, path, &probe, -40.0 + 4.0 * k, 1), {300, 0.0});
      out.push_back(d.accel_mps2 + (d.turn ? 100.0 : 0.0));
      out.push_back(d.stats.root_value);
      path = d.path;
      move_ego(ego_s, v, d.accel_mps2);
    }
    return out;
  };
  EXPECT_EQ(run(), run());
}

// A vehicle appears fast and close while the ego is already at its stop line, committed: no action
// keeps every intention avoidable. The shield then takes the action safe under the largest share
// of the belief, and reports that share.
TEST(Planner, WhenNothingIsSafeForEveryIntentionTheShieldMaximisesTheSafeShare) {
  const intersection::Intersection x{intersection::IntersectionSpec{}};
  scene::Scene probe(x, scene::PathFamily::ctp);
  probe.add_vehicle(intersection::Arm::north, 0);
  int trapped = 0;
  for (double ego_s : {-3.0, -1.0, 1.0, 3.0}) {
    for (double ego_v : {6.0, 8.0}) {
      for (double other_s : {-22.0, -16.0, -10.0}) {
        PlannerParams p;
        Planner planner(x, p);
        scene::Perception in = input(ego_s, ego_v, 0, &probe, other_s, 1);
        in.others[0].speed_mps = 12.0;
        const PlannerDecision d = planner.step(in, {300, 0.0});
        EXPECT_GE(d.safe_share, 0.0);
        EXPECT_LE(d.safe_share, 1.0);
        if (!d.no_safe_action) {
          EXPECT_EQ(d.safe_share, 1.0);
          continue;
        }
        ++trapped;
        EXPECT_TRUE(d.shielded);
        // Braking at the physical limit (the default car has it) is an action of its own.
        const pomdp::Action chosen = d.emergency_brake ? planner.model().emergency_action()
                                                       : planner.model().encode(planner.model().accel_index(d.accel_mps2), false);
        EXPECT_DOUBLE_EQ(planner.shield().safe_share(chosen), d.safe_share);
        for (const RootActionValue& av : d.root_actions) {
          if (av.visits == 0) continue;
          const pomdp::Action a = planner.model().encode(planner.model().accel_index(av.accel_mps2), av.turn);
          EXPECT_LE(planner.shield().safe_share(a), d.safe_share + 1e-12) << av.accel_mps2;
        }
      }
    }
  }
  EXPECT_GT(trapped, 0) << "no configuration trapped the ego: the test checks nothing";
}

// The shield's third motion (PlannerParams::shield_speeding_mps2): an action the shield passes
// with it on it also passes with it off (one more motion every continuation must survive), and for
// some configurations of a vehicle that could reach the conflict sooner by speeding up, an action
// passes only with it off.
TEST(Planner, TheSpeedingCheckOnlyEverRemovesActionsFromTheSafeOnes) {
  const intersection::Intersection x{intersection::IntersectionSpec{}};
  scene::Scene probe(x, scene::PathFamily::ctp);
  probe.add_vehicle(intersection::Arm::north, 0);
  int removed = 0;
  for (double ego_s : {-4.0, -1.0, 2.0}) {
    for (double other_s : {-30.0, -24.0, -18.0}) {
      for (double other_v : {5.0, 8.0}) {
        PlannerParams off;
        PlannerParams on;
        on.shield.speeding_mps2 = 1.0;
        on.shield.speeding_gain_mps = 3.0;
        Planner a(x, off);
        Planner b(x, on);
        scene::Perception in = input(ego_s, 7.0, -1, &probe, other_s, 1);
        in.others[0].speed_mps = other_v;
        (void)a.step(in, {50, 0.0});
        (void)b.step(in, {50, 0.0});
        for (int k = 0; k < a.model().params().num_accels(); ++k) {
          for (bool turn : {false, true}) {
            const pomdp::Action act = a.model().encode(k, turn);
            if (b.shield().is_safe(act)) {
              EXPECT_TRUE(a.shield().is_safe(act)) << ego_s << " " << other_s << " " << other_v << " " << k << " " << turn;
            }
            removed += a.shield().is_safe(act) && !b.shield().is_safe(act) ? 1 : 0;
          }
        }
      }
    }
  }
  EXPECT_GT(removed, 0) << "the speeding check removed no action: the test checks nothing";
  PlannerParams bad;
  bad.shield.speeding_mps2 = -1.0;
  EXPECT_THROW(bad.validate(), InvalidInputError);
}

// Traced from the `full` sweep (a vehicle appearing late, 15 m before its stop line at 10 m/s,
// while the ego on the baseline path is 1.8 m before its stop line at 7.3 m/s): no action is safe
// for every intention. The share the shield reports must be that of one plan kept whatever the
// other vehicle's motion; when it took the best plan under each motion separately, it claimed 2/3,
// then found only 1/3 one step later although the vehicle did exactly what was predicted, and the
// ego alternated between braking hard and speeding up. Among plans of equal share it keeps the one
// it chose (it alternated between a yielding and a going plan of the same share, in the way of both).
// The paper's planner (no emergency braking: with it, braking at the limit is safe here).
TEST(Planner, ATrappedEgosSafeShareHoldsWhileTheVehicleDoesWhatWasPredicted) {
  intersection::IntersectionSpec spec;
  PlannerParams p;
  apply_profile(Profile::paper, p, spec.paths);
  const intersection::Intersection x{spec};
  scene::Scene probe(x, scene::PathFamily::baseline);
  probe.add_vehicle(intersection::Arm::north, 0);
  p.paths = scene::PathFamily::baseline;
  p.seed = 3;
  Planner planner(x, p);
  double ego_s = -1.792;
  double ego_v = 7.336;
  double other_s = -15.0;
  std::vector<double> shares;
  std::vector<pomdp::Action> plan;  // the plan of the last trapped decision
  int kept = 0;
  for (int k = 0; k < 4; ++k) {
    scene::Perception in = input(ego_s, ego_v, 0, &probe, other_s, 1);
    in.others[0].speed_mps = 10.0;
    const PlannerDecision d = planner.step(in, {1000, 0.0});
    shares.push_back(d.safe_share);
    if (d.no_safe_action) {
      const pomdp::Action a = planner.model().encode(planner.model().accel_index(d.accel_mps2), d.turn);
      ASSERT_FALSE(planner.shield().trapped_plan().empty());
      EXPECT_EQ(planner.shield().trapped_plan().front(), a);
      // A plan is given up only for one with a larger share.
      if (plan.size() > 1 && shares.size() > 1 && d.safe_share <= shares[shares.size() - 2] + 1e-12) {
        EXPECT_EQ(a, plan[1]) << "step " << k << ": left a plan for another of the same share";
        ++kept;
      }
      plan = planner.shield().trapped_plan();
    } else {
      EXPECT_TRUE(planner.shield().trapped_plan().empty());
      plan.clear();
    }
    move_ego(ego_s, ego_v, d.accel_mps2);
    other_s += 5.0;
  }
  ASSERT_EQ(shares.size(), 4U);
  EXPECT_LT(shares[0], 1.0) << "the ego is not trapped: the test checks nothing";
  for (std::size_t k = 1; k < shares.size(); ++k) EXPECT_GE(shares[k], shares[k - 1] - 1e-12) << "step " << k;
  EXPECT_GT(kept, 0) << "no trapped decision followed another: the plan check checks nothing";
}

// The comfort profile's car (emergency braking): a vehicle appearing close and fast while the
// ego approaches too fast to stop comfortably. Whenever no comfortable action is safe but braking
// at the limit is, the shield brakes at the limit; when nothing is safe, the plan it takes is
// safe under at least the share of braking at the limit (weighed among the compromises).
TEST(Planner, ALateVehicleThatOnlyBrakingAtTheLimitAvoidsMakesTheShieldBrakeHard) {
  intersection::IntersectionSpec spec;
  PlannerParams p;
  apply_profile(Profile::comfort, p, spec.paths);
  const intersection::Intersection x{spec};
  scene::Scene probe(x, scene::PathFamily::ctp);
  probe.add_vehicle(intersection::Arm::north, 0);
  int hard = 0;
  for (double ego_s : {-14.0, -11.0, -8.0}) {
    for (double other_s : {-22.0, -16.0, -10.0}) {
      Planner planner(x, p);
      scene::Perception in = input(ego_s, 11.0, -1, &probe, other_s, 1);
      in.others[0].speed_mps = 12.0;
      const PlannerDecision d = planner.step(in, {100, 0.0});
      const Shield& sh = planner.shield();
      const pomdp::Action e = planner.model().emergency_action();
      if (d.override_rule == scene::Override::emergency) {
        EXPECT_TRUE(d.emergency_brake);
        EXPECT_TRUE(sh.emergency_stop_safe());
        ++hard;
      }
      if (d.no_safe_action) {
        EXPECT_GE(d.safe_share, sh.safe_share(e) - 1e-12) << ego_s << " " << other_s;
      }
      bool comfortable_safe = false;
      for (const RootActionValue& av : d.root_actions) {
        comfortable_safe = comfortable_safe || (av.visits > 0 && sh.is_safe(planner.model().encode(planner.model().accel_index(av.accel_mps2), av.turn)));
      }
      if (!comfortable_safe && sh.emergency_stop_safe()) {
        EXPECT_TRUE(d.emergency_brake) << ego_s << " " << other_s;
      }
    }
  }
  EXPECT_GT(hard, 0) << "no configuration needed braking at the limit: the test checks nothing";
}

// The comfort profile's car, committed to its path, before or inside the conflict region of a
// straight-going vehicle: where braking to a stop (even at the limit) leaves it in the vehicle's
// way and going on clears the region whatever the vehicle intends, the shield does not brake at
// the limit, and the action it takes leaves a plan that avoids the vehicle (it clears).
TEST(Planner, WhereClearingIsSafeAndStoppingIsNotTheShieldClears) {
  intersection::IntersectionSpec spec;
  PlannerParams p;
  apply_profile(Profile::comfort, p, spec.paths);
  const intersection::Intersection x{spec};
  scene::Scene probe(x, scene::PathFamily::ctp);
  probe.add_vehicle(intersection::Arm::north, 0);
  const int path = 0;
  const auto& regions = probe.other(0).conflicts[static_cast<std::size_t>(path)][1];
  ASSERT_FALSE(regions.empty());
  int cleared = 0;
  for (double offset : {-2.0, 0.5, 3.0}) {
    for (double other_s : {-38.0, -30.0, -24.0}) {
      Planner planner(x, p);
      scene::Perception in = input(regions.front().ego_s.begin_m + offset, 8.0, path, &probe, other_s, 1);
      in.others[0].speed_mps = 10.0;
      const PlannerDecision d = planner.step(in, {100, 0.0});
      const Shield& sh = planner.shield();
      const pomdp::Action go = go_action(planner.model(), sh.base_state());
      if (sh.emergency_stop_safe() || !sh.clear_whatever_intended(go)) continue;
      EXPECT_FALSE(d.emergency_brake) << offset << " " << other_s;
      const pomdp::Action taken = planner.model().encode(planner.model().accel_index(d.accel_mps2), false);
      EXPECT_TRUE(sh.is_safe(taken) || sh.clear_whatever_intended(taken)) << offset << " " << other_s;
      ++cleared;
    }
  }
  EXPECT_GT(cleared, 0) << "no configuration had clearing safe and stopping not: the test checks nothing";
}

TEST(Planner, PrecomputedLanesChangeNothingButTheTiming) {
  const intersection::Intersection x{intersection::IntersectionSpec{}};
  scene::Scene probe(x, scene::PathFamily::ctp);
  probe.add_vehicle(intersection::Arm::north, 0);
  auto run = [&](bool precompute) {
    PlannerParams p;
    p.precompute_lanes = precompute;
    Planner planner(x, p);
    std::vector<double> out;
    for (int k = 0; k < 3; ++k) {
      const PlannerDecision d = planner.step(input(-20.0 + 3.0 * k, 6.0, -1, &probe, -40.0 + 4.0 * k, 1), {300, 0.0});
      out.push_back(d.accel_mps2);
      out.push_back(d.stats.root_value);
    }
    return out;
  };
  EXPECT_EQ(run(true), run(false));
}

// The paper's planner: the ego below moves at the commanded acceleration at once (move_ego).
TEST(Planner, HysteresisTakesTheNearEqualActionNearestTheLastAcceleration) {
  intersection::IntersectionSpec spec;
  PlannerParams paper;
  apply_profile(Profile::paper, paper, spec.paths);
  const intersection::Intersection x{spec};
  scene::Scene probe(x, scene::PathFamily::ctp);
  probe.add_vehicle(intersection::Arm::north, 0);
  int acted = 0;
  // Over a few seeded episodes: in one of them the best value may always be the nearest.
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    PlannerParams p = paper;
    p.accel_hysteresis = 4.0e5;
    p.shield.enabled = false;  // the property is about the choice among the search's values
    p.seed = seed;
    Planner planner(x, p);
    double ego_s = -20.0;
    double v = 6.0;
    double last = 0.0;
    for (int k = 0; k < 10; ++k) {
      const PlannerDecision d = planner.step(input(ego_s, v, -1, &probe, -40.0 + 4.0 * k, 1), {300, 0.0});
      if (d.path >= 0) break;
      if (k > 0 && !d.turn && !d.fallback) {
        const RootActionValue* best = nullptr;
        for (const auto& r : d.root_actions) {
          if (r.visits > 0 && (best == nullptr || r.q > best->q)) best = &r;
        }
        ASSERT_NE(best, nullptr);
        if (!best->turn) {
          // Compared as carried out: the representative of each command (braking at a standstill
          // is holding, a command above a speed cap is the cap).
          State now;
          now.ego_s_m = ego_s;
          now.ego_v_mps = v;
          const Model& m = planner.model();
          double nearest = 1e9;
          for (const auto& r : d.root_actions) {
            if (r.visits > 0 && !r.turn && r.q >= best->q - p.accel_hysteresis) {
              const double carried =
                  m.decode(m.canonical_action(now, m.encode(m.accel_index(r.accel_mps2), false))).accel_mps2;
              nearest = std::min(nearest, std::abs(carried - last));
            }
          }
          EXPECT_DOUBLE_EQ(std::abs(d.accel_mps2 - last), nearest) << "seed " << seed << ", step " << k;
          acted +=
              d.accel_mps2 !=
                      m.decode(m.canonical_action(now, m.encode(m.accel_index(best->accel_mps2), false))).accel_mps2
                  ? 1
                  : 0;
        }
      }
      last = d.accel_mps2;
      move_ego(ego_s, v, d.accel_mps2);
    }
  }
  EXPECT_GT(acted, 0);  // the hysteresis changed at least one decision
  PlannerParams q;
  q.accel_hysteresis = -1.0;
  EXPECT_THROW(q.validate(), InvalidInputError);
}

// An ego waiting at a standstill for a straight-going vehicle: braking there is holding, so the
// decision reports holding (never a braking command it cannot carry out), and that action is the
// one the tree knows: each next step moves the root to a kept child.
TEST(Planner, AWaitingEgoReportsHoldingAndKeepsItsTree) {
  const intersection::Intersection x{intersection::IntersectionSpec{}};
  scene::Scene probe(x, scene::PathFamily::ctp);
  probe.add_vehicle(intersection::Arm::north, 0);
  PlannerParams p;
  p.seed = 3;
  Planner planner(x, p);
  double ego_s = 3.0;  // stopped past the stop line, on the approach line
  double v = 0.0;
  int held = 0;
  for (int k = 0; k < 6; ++k) {
    const double other_s = -14.0 + 4.0 * k;  // 8 m/s towards the ego's path, going straight
    const PlannerDecision d = planner.step(input(ego_s, v, -1, &probe, other_s, 1), {400, 0.0});
    if (k > 0) {
      EXPECT_TRUE(d.update.reused_child) << k;
    }
    if (v == 0.0) {
      EXPECT_GE(d.accel_mps2, 0.0) << k;
      held += d.accel_mps2 == 0.0 ? 1 : 0;
    }
    if (d.turn || d.path >= 0) break;
    move_ego(ego_s, v, d.accel_mps2);
  }
  EXPECT_GT(held, 0);  // it did wait
}

// An oracle of limited foresight: told the true intention from `told_within_m` before the stop
// line on, and until then believing exactly what a planner told nothing believes.
TEST(Planner, AnOracleOfLimitedForesightIsToldOnlyWithinItsDistance) {
  const intersection::Intersection x{intersection::IntersectionSpec{}};
  scene::Scene probe(x, scene::PathFamily::ctp);
  probe.add_vehicle(intersection::Arm::north, 0);
  for (double within : {0.0, 12.0, 25.0}) {
    for (int truth = 0; truth < scene::kNumIntentions; ++truth) {
      PlannerParams told;
      told.told_within_m = within;
      Planner a(x, told);
      Planner b(x, PlannerParams{});
      int told_steps = 0;
      for (double other_s = -40.0; other_s <= 4.0; other_s += 4.0) {
        scene::Perception in = input(-30.0, 0.0, -1, &probe, other_s, truth);
        in.others[0].true_intention = intersection::kIntentions[static_cast<std::size_t>(truth)];
        const PlannerDecision da = a.step(in, {50, 0.0});
        const PlannerDecision db = b.step(in, {50, 0.0});
        if (other_s >= -within) {
          ++told_steps;
          EXPECT_EQ(da.beliefs[0][static_cast<std::size_t>(truth)], 1.0) << within << " " << truth << " " << other_s;
        } else {
          EXPECT_EQ(da.beliefs[0], db.beliefs[0]) << within << " " << truth << " " << other_s;
          EXPECT_LT(da.beliefs[0][static_cast<std::size_t>(truth)], 0.5) << within << " " << truth << " " << other_s;
        }
      }
      EXPECT_GT(told_steps, 0);
    }
  }
  // It needs the true intentions, and is no oracle of its own.
  PlannerParams p;
  p.told_within_m = 10.0;
  Planner a(x, p);
  EXPECT_THROW(a.step(input(-30.0, 0.0, -1, &probe, -5.0, 1), {50, 0.0}), InvalidInputError);
  p.oracle = true;
  EXPECT_THROW(Planner(x, p), InvalidInputError);
  p.oracle = false;
  p.told_within_m = -1.0;
  EXPECT_THROW(Planner(x, p), InvalidInputError);
}

TEST(Planner, ReportsBeliefsAndRootValues) {
  const intersection::Intersection x{intersection::IntersectionSpec{}};
  scene::Scene probe(x, scene::PathFamily::ctp);
  probe.add_vehicle(intersection::Arm::north, 0);
  const PlannerParams params;
  Planner planner(x, params);
  const PlannerDecision d = planner.step(input(-20.0, 6.0, -1, &probe, -30.0, 1), {500, 0.0});
  ASSERT_EQ(d.beliefs.size(), 1U);
  EXPECT_EQ(d.vehicle_ids[0], 7);
  EXPECT_NEAR(d.beliefs[0][0] + d.beliefs[0][1] + d.beliefs[0][2], 1.0, 1e-12);
  // Each acceleration with and without the turn flag, still uncommitted.
  EXPECT_EQ(d.root_actions.size(), static_cast<std::size_t>(2 * params.model.num_accels()));
  EXPECT_EQ(d.stats.iterations, 500U);
  EXPECT_FALSE(d.fallback);
}

TEST(Planner, TinyTimeBudgetStillAnswers) {
  const intersection::Intersection x{intersection::IntersectionSpec{}};
  scene::Scene probe(x, scene::PathFamily::ctp);
  probe.add_vehicle(intersection::Arm::north, 0);
  const PlannerParams params;
  Planner planner(x, params);
  const PlannerDecision d = planner.step(input(-20.0, 6.0, -1, &probe, -30.0, 1), {0, 0.01});
  EXPECT_TRUE(std::isfinite(d.accel_mps2));
  EXPECT_LT(d.planning_ms, 50.0);
}

TEST(Planner, RepairsTheTreeWhenAVehicleAppears) {
  const intersection::Intersection x{intersection::IntersectionSpec{}};
  scene::Scene probe(x, scene::PathFamily::ctp);
  probe.add_vehicle(intersection::Arm::north, 0);
  const PlannerParams params;
  Planner planner(x, params);
  PlannerDecision d = planner.step(input(-25.0, 6.0, -1, nullptr, 0.0, 0), {800, 0.0});
  EXPECT_TRUE(d.beliefs.empty());
  double ego_s = -25.0 + 3.0 + 0.125 * d.accel_mps2;
  const double v = std::max(0.0, 6.0 + 0.5 * d.accel_mps2);
  d = planner.step(input(ego_s, v, d.path, &probe, -45.0, 1), {800, 0.0});
  ASSERT_TRUE(d.repair.has_value());
  EXPECT_GT(d.repair->histories_checked, 0U);
  EXPECT_GT(d.repair->histories_affected, 0U);
  EXPECT_EQ(d.beliefs.size(), 1U);
}

// The capacity rule (scene::kMaxOthers slots). Vehicles on the north arm's lane, `s_m` along its
// straight route (s = 0 at its stop line), at 8 m/s.
scene::PerceivedVehicle north_vehicle(const scene::Scene& probe, int id, double s_m, double v_mps = 8.0) {
  scene::PerceivedVehicle v;
  v.id = id;
  v.approach = intersection::Arm::north;
  v.lane = 0;
  v.position = probe.other(0).routes[1].point_at(s_m);
  v.speed_mps = v_mps;
  return v;
}

bool holds(const PlannerDecision& d, int id) { return std::find(d.vehicle_ids.begin(), d.vehicle_ids.end(), id) != d.vehicle_ids.end(); }

// A stream of more vehicles than the capacity, three perceived at a time: the ones no longer
// perceived are forgotten as slots are needed, every arriving one is held, none is counted.
TEST(PlannerCapacity, AStreamOfMoreVehiclesThanSlotsKeepsTheArrivingOnes) {
  const intersection::Intersection x{intersection::IntersectionSpec{}};
  scene::Scene probe(x, scene::PathFamily::ctp);
  probe.add_vehicle(intersection::Arm::north, 0);
  Planner planner(x, PlannerParams{});
  const int n = 2 * scene::kMaxOthers;
  for (int k = 0; k < n; ++k) {
    scene::Perception in = input(-40.0, 6.0, -1, nullptr, 0.0, 0);
    for (int id = std::max(0, k - 2); id <= k; ++id) in.others.push_back(north_vehicle(probe, id, -60.0 + 4.0 * (k - id)));
    const PlannerDecision d = planner.step(in, {50, 0.0});
    for (const auto& pv : in.others) EXPECT_TRUE(holds(d, pv.id)) << "step " << k << " vehicle " << pv.id;
    EXPECT_EQ(d.vehicles_replaced, 0);
    EXPECT_EQ(d.vehicles_not_held, 0);
    EXPECT_LE(planner.scene().num_others(), scene::kMaxOthers);
  }
  EXPECT_EQ(planner.vehicles_replaced(), 0);
}

// Vehicles still perceived but past every conflict region (gone through the junction) are the
// ones forgotten, before any that is still approaching.
TEST(PlannerCapacity, AVehiclePastEveryConflictIsForgottenFirst) {
  const intersection::Intersection x{intersection::IntersectionSpec{}};
  scene::Scene probe(x, scene::PathFamily::ctp);
  probe.add_vehicle(intersection::Arm::north, 0);
  Planner planner(x, PlannerParams{});
  const double end_m = probe.other(0).routes[1].length_m() - 1.0;
  scene::Perception in = input(-40.0, 6.0, -1, nullptr, 0.0, 0);
  for (int id = 0; id < scene::kMaxOthers; ++id) in.others.push_back(north_vehicle(probe, id, -70.0 + 6.0 * id));
  planner.step(in, {50, 0.0});
  // Vehicle 7 drives on through the junction to the end of its straight route, still perceived.
  for (double s = -28.0; s < end_m; s += 4.0) {
    in.others[7] = north_vehicle(probe, 7, std::min(s, end_m));
    planner.step(in, {50, 0.0});
  }
  in.others[7] = north_vehicle(probe, 7, end_m);
  in.others.push_back(north_vehicle(probe, 8, -75.0));
  const PlannerDecision d = planner.step(in, {50, 0.0});
  EXPECT_TRUE(holds(d, 8));
  EXPECT_FALSE(holds(d, 7));
  for (int id = 0; id < 7; ++id) EXPECT_TRUE(holds(d, id)) << id;
  EXPECT_EQ(d.vehicles_replaced, 0);  // the one forgotten had left: not an event
}

// A full house of approaching vehicles: a nearer newcomer takes the slot of the farthest in time
// from a conflict (counted); a farther one than all is not held (counted), and asked again.
TEST(PlannerCapacity, AFullHouseReplacesTheLeastRelevantAndCountsIt) {
  const intersection::Intersection x{intersection::IntersectionSpec{}};
  scene::Scene probe(x, scene::PathFamily::ctp);
  probe.add_vehicle(intersection::Arm::north, 0);
  auto run = [&] {
    Planner planner(x, PlannerParams{});
    std::vector<double> trace;
    scene::Perception in = input(-40.0, 6.0, -1, nullptr, 0.0, 0);
    for (int id = 0; id < scene::kMaxOthers; ++id) in.others.push_back(north_vehicle(probe, id, -10.0 - 6.0 * id));
    PlannerDecision d = planner.step(in, {50, 0.0});
    EXPECT_EQ(d.vehicle_ids.size(), static_cast<std::size_t>(scene::kMaxOthers));
    in.others.push_back(north_vehicle(probe, 8, -5.0));
    d = planner.step(in, {50, 0.0});
    EXPECT_TRUE(holds(d, 8));
    EXPECT_FALSE(holds(d, scene::kMaxOthers - 1));  // the farthest: at -52 m
    EXPECT_EQ(d.vehicles_replaced, 1);
    EXPECT_EQ(d.vehicles_not_held, 0);
    trace.push_back(d.accel_mps2 + (d.turn ? 100.0 : 0.0));
    in.others.push_back(north_vehicle(probe, 9, -79.0, 1.0));
    d = planner.step(in, {50, 0.0});
    EXPECT_FALSE(holds(d, 9));
    EXPECT_EQ(d.vehicles_replaced, 0);
    EXPECT_EQ(d.vehicles_not_held, 2);  // 9, and 7 (still perceived, less relevant than every held one)
    EXPECT_EQ(planner.vehicles_replaced(), 1);
    EXPECT_EQ(planner.vehicles_not_held(), 2);
    trace.push_back(d.accel_mps2 + (d.turn ? 100.0 : 0.0));
    trace.push_back(d.stats.root_value);
    for (int id : d.vehicle_ids) trace.push_back(id);
    return trace;
  };
  EXPECT_EQ(run(), run());  // deterministic
}

}  // namespace
}  // namespace ctp::leftturn
