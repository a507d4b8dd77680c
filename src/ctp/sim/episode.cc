#include "ctp/sim/episode.h"

#include <algorithm>
#include <cmath>

namespace ctp::sim {

EpisodeResult run_episode(const Scenario& sc) {
  const ix::Intersection x{sc.intersection};
  lt::PlannerParams pp = sc.planner;
  pp.seed = sc.seed;
  pp.ego_size = sc.ego.size;
  PomdpAgent agent(x, pp, sc.budget);
  return run_episode(sc, agent);
}

EpisodeResult run_episode(const Scenario& sc, Agent& agent) {
  const ix::Intersection x{sc.intersection};
  const lt::PlannerParams& pp = sc.planner;
  World world(x, pp.paths, sc.ego, sc.oncoming, sc.world, sc.seed ^ 0x5bd1e995ULL, lt::speed_limits(pp.model));
  EpisodeResult res;
  std::vector<double> times;
  double last_accel = 0.0;
  bool have_last = false;
  const double dt = pp.model.step_s;
  while (world.outcome() == Outcome::running) {
    const lt::PlannerInput in = world.perceive();
    const AgentDecision d = agent.decide(in);
    StepRecord r;
    r.t_s = world.time_s();
    const geom::Vec2 p = world.ego_position();
    r.ego_x_m = p.x;
    r.ego_y_m = p.y;
    r.ego_s_m = world.ego_s_m();
    r.ego_v_mps = world.ego_v_mps();
    r.accel_mps2 = d.accel_mps2;
    r.turn = d.turn;
    r.path = d.path;
    const int shown = d.path >= 0 ? d.path : static_cast<int>(world.ego_paths().size()) - 1;
    r.march_ratio = world.ego_s_m() / world.ego_paths()[static_cast<std::size_t>(shown)].length_m();
    r.planning_ms = d.planning_ms;
    r.iterations = d.iterations;
    r.fallback = d.fallback;
    r.shielded = d.shielded;
    r.safe_share = d.safe_share;
    r.search_accel_mps2 = d.search_accel_mps2;
    r.search_turn = d.search_turn;
    for (const WorldVehicle& v : world.vehicles()) {
      VehicleRecord vr;
      vr.id = v.id;
      vr.present = v.present;
      const geom::Vec2 q = world.vehicle_position(v);
      vr.x_m = q.x;
      vr.y_m = q.y;
      vr.v_mps = v.v_mps;
      vr.intention = v.intention;
      for (std::size_t k = 0; k < d.vehicle_ids.size(); ++k) {
        if (d.vehicle_ids[k] == v.id) vr.belief = d.beliefs[k];
      }
      r.vehicles.push_back(vr);
    }
    res.steps.push_back(r);
    times.push_back(d.planning_ms);
    res.fallbacks += d.fallback ? 1 : 0;
    res.hardest_braking_mps2 = std::max(res.hardest_braking_mps2, -d.accel_mps2);
    if (have_last) res.max_jerk_mps3 = std::max(res.max_jerk_mps3, std::abs(d.accel_mps2 - last_accel) / dt);
    last_accel = d.accel_mps2;
    have_last = true;
    world.advance(d.accel_mps2, d.turn, d.path, dt);
  }
  res.outcome = world.outcome();
  res.time_to_pass_s = world.time_to_pass_s();
  res.duration_s = world.time_s();
  res.min_distance_m = world.min_distance_m();
  res.min_ttc_s = world.min_ttc_s();
  res.too_close = world.came_too_close();
  res.path = world.ego_path();
  if (res.path >= 0) {
    res.path_name = pp.paths == lt::PathFamily::baseline ? "baseline" : "ctp" + std::to_string(res.path + 1);
  } else {
    res.path_name = "none";
  }
  res.max_lateral_accel_mps2 = world.max_lateral_accel_mps2();
  if (!times.empty()) {
    double sum = 0.0;
    for (double t : times) sum += t;
    res.planning_mean_ms = sum / static_cast<double>(times.size());
    std::vector<double> sorted = times;
    std::sort(sorted.begin(), sorted.end());
    const auto idx = static_cast<std::size_t>(std::ceil(0.99 * static_cast<double>(sorted.size()))) - 1;
    res.planning_p99_ms = sorted[std::min(idx, sorted.size() - 1)];
    res.planning_max_ms = sorted.back();
  }
  return res;
}

}  // namespace ctp::sim
