#include "ctp/sim/episode.h"

#include <algorithm>
#include <cmath>

#include "ctp/common/stats.h"
#include "ctp/intersection/turn.h"

namespace ctp::sim {

namespace {

StepRecord record_step(const World& world, const scene::Decision& d) {
  StepRecord r;
  r.t_s = world.time_s();
  const geometry::Vec2 p = world.ego_position();
  r.ego_x_m = p.x;
  r.ego_y_m = p.y;
  r.ego_s_m = world.ego_s_m();
  r.ego_v_mps = world.ego_v_mps();
  const int shown = d.path >= 0 ? d.path : static_cast<int>(world.ego_paths().size()) - 1;
  r.march_ratio = world.ego_s_m() / world.ego_paths()[static_cast<std::size_t>(shown)].length_m();
  r.decision = d;
  r.vehicles.reserve(world.vehicles().size());
  for (const WorldVehicle& v : world.vehicles()) {
    VehicleRecord vr;
    vr.id = v.id;
    vr.present = v.present;
    const geometry::Vec2 q = world.vehicle_position(v);
    vr.x_m = q.x;
    vr.y_m = q.y;
    vr.v_mps = v.v_mps;
    vr.intention = v.intention;
    for (std::size_t k = 0; k < d.vehicle_ids.size(); ++k) {
      if (d.vehicle_ids[k] == v.id) vr.belief = d.beliefs[k];
    }
    r.vehicles.push_back(vr);
  }
  return r;
}

// The counts of the decisions (fallbacks, emergency braking) and the planning times, from the steps.
void decision_metrics(const std::vector<StepRecord>& steps, EpisodeResult& res) {
  std::vector<double> times;
  EpisodeMetrics& m = res.metrics;
  for (const StepRecord& st : steps) {
    times.push_back(st.decision.planning_ms);
    m.fallbacks += st.decision.fallback ? 1 : 0;
    m.emergency_brakes += st.decision.emergency_brake ? 1 : 0;
    if (st.decision.override_rule != scene::Override::none) ++m.overrides[static_cast<std::size_t>(st.decision.override_rule)];
  }
  m.decisions = steps.size();
  if (times.empty()) return;
  m.planning_mean_ms = mean(times);
  m.planning_p99_ms = percentile_nearest_rank(times, 0.99);
  res.planning_max_ms = *std::max_element(times.begin(), times.end());
}

}  // namespace

EpisodeResult run_episode(const Scenario& sc, scene::Agent& agent, const EgoControl& control) {
  const intersection::Intersection x{sc.intersection};
  World world(x, control.paths, sc.ego, sc.oncoming, sc.world, sc.seed ^ 0x5bd1e995ULL, control.limits);
  EpisodeResult res;
  const double dt = control.decision_step_s;
  world.reserve_record(dt, AvoidabilityParams{}.horizon_after_s);  // label_episode's horizon
  res.steps.reserve(static_cast<std::size_t>(std::ceil(sc.world.time_limit_s / dt)) + 1);
  while (world.outcome() == Outcome::running) {
    const scene::Decision d = agent.decide(world.perceive());
    res.steps.push_back(record_step(world, d));
    world.advance(d.accel_mps2, d.turn, d.path, dt, d.emergency_brake);
  }
  EpisodeMetrics& m = res.metrics;
  m.outcome = world.outcome();
  m.time_to_pass_s = world.time_to_pass_s();
  m.duration_s = world.time_s();
  if (world.min_distance_m() < 1e8) m.min_distance_m = world.min_distance_m();
  if (world.min_ttc_s() < 1e8) m.min_ttc_s = world.min_ttc_s();
  m.too_close = world.came_too_close();
  res.path = world.ego_path();
  m.path_name = res.path < 0 ? "none" : scene::is_single_path(control.paths) ? "baseline" : intersection::ctp_path_name(res.path);
  res.max_lateral_accel_mps2 = world.max_lateral_accel_mps2();
  res.trajectory = world.ego_trajectory();
  m.comfort = comfort_report(res.trajectory, World::kSample_s);
  decision_metrics(res.steps, res);
  m.avoidability = label_episode(world);
  return res;
}

}  // namespace ctp::sim
