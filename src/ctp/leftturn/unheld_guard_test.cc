#include "ctp/leftturn/unheld_guard.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "ctp/leftturn/planner.h"
#include "ctp/scene/kinematics.h"

namespace ctp::leftturn {
namespace {

TEST(UnheldGuard, TimeToCoverIsTheRampThenTheTopSpeed) {
  EXPECT_DOUBLE_EQ(time_to_cover_s(0.0, 3.0, 1.0, 5.0), 0.0);
  EXPECT_DOUBLE_EQ(time_to_cover_s(10.0, 5.0, 0.0, 0.0), 2.0);  // constant speed
  EXPECT_DOUBLE_EQ(time_to_cover_s(4.0, 0.0, 2.0, 10.0), 2.0);  // 4 = 0.5 * 2 * 2^2
  EXPECT_DOUBLE_EQ(time_to_cover_s(4.0 + 24.0, 0.0, 2.0, 4.0), 2.0 + 6.0);  // 4 m to reach 4 m/s, then 24 m at 4
  EXPECT_TRUE(std::isinf(time_to_cover_s(1.0, 0.0, 0.0, 0.0)));
  // More acceleration is never slower (a property over a grid).
  for (double d = 0.5; d < 60.0; d += 3.7) {
    for (double v = 0.0; v < 12.0; v += 1.3) {
      EXPECT_LE(time_to_cover_s(d, v, 2.0, 8.0), time_to_cover_s(d, v, 1.0, 8.0) + 1e-12);
      EXPECT_LE(time_to_cover_s(d, v, 1.0, 8.0), d / std::max(v, 1e-9) + 1e-9);
    }
  }
}

const intersection::Intersection& plain() {
  static const intersection::Intersection x{intersection::IntersectionSpec{}};
  return x;
}

scene::PerceivedVehicle on_route(scene::Scene& probe, int id, intersection::Arm arm, double s_m, double v_mps) {
  scene::PerceivedVehicle pv;
  pv.id = id;
  pv.approach = arm;
  pv.position = probe.lane_template(arm, 0, {}).routes[1].point_at(s_m);
  pv.speed_mps = v_mps;
  return pv;
}

// A vehicle stopped at the oncoming line, not held: going now, the ego could not clear its way
// before it moved off, so the ego must stop; held (the shield's to judge), far, or past every
// region, it does not.
TEST(UnheldGuard, AStoppedVehicleAtItsLineThatIsNotHeldStopsTheEgo) {
  scene::Scene scene(plain(), scene::PathFamily::ctp);
  scene::Perception in;
  in.ego_s_m = -3.0;
  in.ego_v_mps = 0.0;
  in.others.push_back(on_route(scene, 9, intersection::Arm::north, -2.0, 0.0));
  const UnheldParams p;
  const std::vector<int> none, it{9};
  const std::optional<double> at = unheld_stop_at_s_m(scene, in, none, p, 1.0);
  ASSERT_TRUE(at.has_value());
  EXPECT_GE(*at, in.ego_s_m - 0.5);
  EXPECT_FALSE(unheld_stop_at_s_m(scene, in, it, p, 1.0).has_value());
  UnheldParams off = p;
  off.enabled = false;
  EXPECT_FALSE(unheld_stop_at_s_m(scene, in, none, off, 1.0).has_value());
  in.others[0] = on_route(scene, 9, intersection::Arm::north, -150.0, 0.0);  // far and standing
  EXPECT_FALSE(unheld_stop_at_s_m(scene, in, none, p, 1.0).has_value());
  const double end_m = scene.lane_template(intersection::Arm::north, 0, {}).routes[1].length_m() - 1.0;
  in.others[0] = on_route(scene, 9, intersection::Arm::north, end_m, 8.0);  // gone through
  EXPECT_FALSE(unheld_stop_at_s_m(scene, in, none, p, 1.0).has_value());
}

// The planner end to end: eight vehicles far on the crossing arms fill its capacity, so the one
// stopped at the oncoming line is left out (the latest to reach a conflict at a crawl). The guard
// keeps the ego before that vehicle's way; without it the ego goes.
// (Stopped 6 m before its line, it is the least relevant by its time to a conflict at a crawl.)
TEST(UnheldGuard, AVehicleOutsideTheCapacityStillBlocksTheGo) {
  scene::Scene probe(plain(), scene::PathFamily::ctp);
  auto run = [&](bool guard, double& max_s, bool& held_for_unheld) {
    PlannerParams p;
    p.unheld.enabled = guard;
    Planner planner(plain(), p);
    double s = -3.0, v = 0.0;
    int path = -1;
    max_s = s;
    held_for_unheld = false;
    for (int k = 0; k < 8; ++k) {
      scene::Perception in;
      in.ego_s_m = s;
      in.ego_v_mps = v;
      in.ego_path = path;
      for (int id = 0; id < scene::kMaxOthers; ++id) {
        const intersection::Arm arm = id % 2 == 0 ? intersection::Arm::east : intersection::Arm::west;
        in.others.push_back(on_route(probe, id, arm, -70.0 - 3.0 * id + 6.0 * k * 0.5, 6.0));
      }
      in.others.push_back(on_route(probe, 9, intersection::Arm::north, -6.0, 0.0));
      const PlannerDecision d = planner.step(in, {150, 0.0});
      EXPECT_EQ(std::count(d.vehicle_ids.begin(), d.vehicle_ids.end(), 9), 0) << "step " << k;
      held_for_unheld = held_for_unheld || d.held_for_unheld;
      path = d.path;
      s += scene::travel(v, d.accel_mps2, p.model.step_s, p.model.max_speed_mps);
      v = scene::speed_after(v, d.accel_mps2, p.model.step_s, p.model.max_speed_mps);
      max_s = std::max(max_s, s);
    }
  };
  double with_s = 0.0, without_s = 0.0;
  bool with_held = false, without_held = false;
  run(true, with_s, with_held);
  run(false, without_s, without_held);
  EXPECT_TRUE(with_held);
  EXPECT_FALSE(without_held);
  EXPECT_GT(without_s, 2.0);  // it went into the junction
  EXPECT_LT(with_s, without_s - 1.0);
}

}  // namespace
}  // namespace ctp::leftturn
