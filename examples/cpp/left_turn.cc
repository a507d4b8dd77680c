// A left turn planned by ctp and driven by a simulator of the caller's own: the high-level
// planner's geometry of the default intersection (critical zone, CTPs, candidate paths), then a
// loop in which this program moves the ego along its path and one oncoming vehicle along its route
// (both at the commanded or a constant speed), hands the planner what it observes
// (scene::Perception), and prints each decision. Exit status 0 when the ego reaches its goal.
//
//   left_turn [ITERATIONS]      search iterations per decision (default 500; 0: a 100 ms budget)

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>

#include "ctp/intersection/intersection.h"
#include "ctp/leftturn/planner.h"

using namespace ctp;

int main(int argc, char** argv) {
  try {
    const std::uint64_t iterations = argc > 1 ? std::strtoull(argv[1], nullptr, 10) : 500;
    const pomdp::Budget budget = iterations > 0 ? pomdp::Budget{iterations, 0.0} : pomdp::Budget{0, 100.0};

    // The high level: geometry only.
    const intersection::Intersection x{intersection::IntersectionSpec{}};
    const intersection::TurnPaths turn = x.ego_paths();
    std::printf("critical zone: L = %.2f m\n", turn.zone.L_m);
    for (const intersection::Ctp& c : turn.ctps) {
      std::printf("  ctp%d at %.2f m along the approach, radius %.2f m, path %.2f m long\n", c.index, c.distance_m,
                  c.radius_m, turn.candidates[static_cast<std::size_t>(c.index - 1)].length_m());
    }

    // The low level: the POMDP planner, stepped on this program's own observations.
    leftturn::PlannerParams params;
    params.seed = 1;
    leftturn::Planner planner(x, params);
    const scene::Scene& scene = planner.scene();
    const double dt = params.model.step_s;

    // This program's world: the ego 20 m before its stop line at 6 m/s; an oncoming vehicle from
    // the north going straight at 8 m/s, 28 m before its stop line.
    double ego_s = -20.0, ego_v = 6.0;
    int ego_path = -1;
    const intersection::Route other = x.route_from(intersection::Arm::north, 0, intersection::Intention::straight);
    double other_s = -28.0;
    const double other_v = 8.0;

    for (int k = 0; k < 80; ++k) {
      scene::Perception in;
      in.ego_s_m = ego_s;
      in.ego_v_mps = ego_v;
      in.ego_path = ego_path;
      scene::PerceivedVehicle v;
      v.id = 1;
      v.approach = intersection::Arm::north;
      v.lane = 0;
      v.position = other.path.point_at(other_s);
      v.speed_mps = other_v;
      in.others.push_back(v);

      const leftturn::PlannerDecision d = planner.step(in, budget);
      const auto& b = d.beliefs.at(0);
      std::printf("t %4.1f s  s %6.2f m  v %5.2f m/s  accel %+4.1f  %s  belief L/S/R %.2f %.2f %.2f  (%zu root actions)\n",
                  k * dt, ego_s, ego_v, d.accel_mps2, d.turn ? "turn" : "    ", b[0], b[1], b[2], d.root_actions.size());

      // Carry the decision out: commit to the path the planner turned onto, move at constant
      // acceleration for one decision period, speed within [0, top speed].
      if (ego_path < 0 && d.path >= 0) ego_path = d.path;
      const double a = d.accel_mps2;
      const double v1 = std::clamp(ego_v + a * dt, 0.0, params.model.max_speed_mps);
      ego_s += a < 0.0 && v1 == 0.0 ? 0.5 * ego_v * (ego_v / -a) : 0.5 * (ego_v + v1) * dt;
      ego_v = v1;
      if (ego_path < 0 && ego_s > scene.ego_path(scene.num_paths() - 1).turn_s_m) ego_path = scene.num_paths() - 1;
      other_s += other_v * dt;

      if (ego_path >= 0 && ego_s >= scene.ego_path(ego_path).goal_s_m) {
        std::printf("goal reached via %s at t = %.1f s\n", scene.ego_path(ego_path).name.c_str(), (k + 1) * dt);
        return 0;
      }
    }
    std::printf("no goal within 40 s\n");
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "left_turn: %s\n", e.what());
    return 2;
  }
}
