// The C++ twin of bench/bench_python.py: the same hand-written closed loop (the ego at the
// commanded acceleration, each oncoming vehicle at constant speed on its route), the same planner
// and budget, timed the same way: wall time of each decision from building the observation to
// the planner's answer. Prints one JSON object per episode on stdout.
//
//   build/release/bench/bench_python_twin SCENARIO.yaml [--iterations N | --time-ms T] [--episodes K]
//
// With --iterations the decisions are deterministic, and bench_python.py checks that the two
// languages took the same ones.

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <stdexcept>
#include <string>
#include <vector>

#include "ctp/io/scenario_file.h"
#include "ctp/leftturn/planner.h"

using namespace ctp;

namespace {

struct Other {
  int id = 0;
  intersection::Arm approach = intersection::Arm::north;
  int lane = 0;
  geometry::Path route;
  double s = 0.0, v = 0.0, appear_s = 0.0;
};

void run_episode(const eval::Scenario& s) {
  const intersection::Intersection x{s.intersection};
  leftturn::Planner planner(x, eval::planner_params(s));
  const double dt = planner.params().model.step_s;
  const double vmax = planner.params().model.max_speed_mps;
  const std::vector<scene::EgoPath>& paths = planner.scene().ego_paths();
  double ego_s = -s.ego.distance_m, ego_v = s.ego.speed_mps;
  int ego_path = -1;
  std::vector<Other> others;
  for (std::size_t i = 0; i < s.oncoming.size(); ++i) {
    const sim::OncomingSpec& o = s.oncoming[i];
    others.push_back({static_cast<int>(i), o.approach, o.lane, x.route_from(o.approach, o.lane, o.intention).path, -o.distance_m,
                      o.speed_mps, o.appear_s});
  }
  std::string decisions, times, iterations;
  bool goal = false;
  double t = 0.0;
  while (t < s.world.time_limit_s) {
    const auto t0 = std::chrono::steady_clock::now();
    scene::Perception in;
    in.ego_s_m = ego_s;
    in.ego_v_mps = ego_v;
    in.ego_path = ego_path;
    for (const Other& o : others) {
      if (t < o.appear_s) continue;
      scene::PerceivedVehicle v;
      v.id = o.id;
      v.approach = o.approach;
      v.lane = o.lane;
      v.position = o.route.point_at(o.s);
      v.speed_mps = o.v;
      in.others.push_back(v);
    }
    const leftturn::PlannerDecision d = planner.step(in, s.budget);
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    char buf[96];
    std::snprintf(buf, sizeof buf, "%s[%.17g,%d,%d]", decisions.empty() ? "" : ",", d.accel_mps2, d.turn ? 1 : 0, d.path);
    decisions += buf;
    std::snprintf(buf, sizeof buf, "%s%.4f", times.empty() ? "" : ",", ms);
    times += buf;
    std::snprintf(buf, sizeof buf, "%s%llu", iterations.empty() ? "" : ",", static_cast<unsigned long long>(d.iterations));
    iterations += buf;

    // The same kinematics, operation for operation, as bench_python.py.
    if (ego_path < 0 && d.path >= 0) ego_path = d.path;
    const double a = d.accel_mps2;
    const double v1 = std::min(std::max(ego_v + a * dt, 0.0), vmax);
    ego_s += a < 0 && v1 == 0.0 ? 0.5 * ego_v * (ego_v / -a) : 0.5 * (ego_v + v1) * dt;
    ego_v = v1;
    if (ego_path < 0 && ego_s > paths.back().turn_s_m) ego_path = static_cast<int>(paths.size()) - 1;
    for (Other& o : others) {
      if (t >= o.appear_s) o.s += o.v * dt;
    }
    t += dt;
    if (ego_path >= 0 && ego_s >= paths[static_cast<std::size_t>(ego_path)].goal_s_m) {
      goal = true;
      break;
    }
  }
  std::printf("{\"goal\": %s, \"decisions\": [%s], \"step_ms\": [%s], \"iterations\": [%s]}\n", goal ? "true" : "false", decisions.c_str(),
              times.c_str(), iterations.c_str());
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  try {
    if (argc < 2) {
      std::fprintf(stderr, "usage: bench_python_twin SCENARIO.yaml [--iterations N | --time-ms T] [--episodes K]\n");
      return 2;
    }
    eval::Scenario s = io::load_scenario_file(argv[1]);
    int episodes = 1;
    for (int i = 2; i + 1 < argc; i += 2) {
      if (std::strcmp(argv[i], "--iterations") == 0) s.budget = {std::strtoull(argv[i + 1], nullptr, 10), 0.0};
      else if (std::strcmp(argv[i], "--time-ms") == 0) s.budget = {0, std::strtod(argv[i + 1], nullptr)};
      else if (std::strcmp(argv[i], "--episodes") == 0) episodes = std::atoi(argv[i + 1]);
      else throw std::runtime_error(std::string("unknown option ") + argv[i]);
    }
    s.budget.validate("budget");
    for (int k = 0; k < episodes; ++k) run_episode(s);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_python_twin: %s\n", e.what());
    return 2;
  }
}
