#include "episode_output.h"

#include <fmt/format.h>

#include "ctp/figures/sim_figures.h"
#include "ctp/eval/scenario.h"
#include "ctp/intersection/turn.h"
#include "ctp/pomdp/arena_allocator.h"
#include "output.h"
#include "replay_html.h"

namespace ctp::app {

namespace {

/// DIR/steps.csv: one row per decision, with the oncoming vehicles' states and beliefs.
void write_steps_csv(const std::filesystem::path& dir, const eval::Scenario& s, const sim::EpisodeResult& r) {
  const std::size_t nv = s.oncoming.size();
  std::string header =
      "t_s,ego_x_m,ego_y_m,ego_s_m,ego_v_mps,ego_a_mps2,turn,path,march_ratio,planning_ms,iterations,fallback,shielded,safe_share,search_a_mps2,search_turn,emergency_brake,override";
  for (std::size_t i = 0; i < nv; ++i) {
    header += fmt::format(",o{0}_present,o{0}_x_m,o{0}_y_m,o{0}_v_mps,o{0}_intention,o{0}_p_left,o{0}_p_straight,o{0}_p_right", i);
  }
  CsvFile csv(dir / "steps.csv", header);
  for (const sim::StepRecord& st : r.steps) {
    const scene::Decision& d = st.decision;
    const std::string path = d.path < 0 ? "none" : scene::is_single_path(s.planner.paths) ? "baseline" : intersection::ctp_path_name(d.path);
    std::string line = fmt::format("{:.2f},{:.3f},{:.3f},{:.3f},{:.3f},{:.1f},{},{},{:.4f},{:.3f},{},{},{},{:.3f},{:.1f},{},{},{}", st.t_s,
                                   st.ego_x_m, st.ego_y_m, st.ego_s_m, st.ego_v_mps, d.accel_mps2, d.turn ? 1 : 0, path,
                                   st.march_ratio, d.planning_ms, d.iterations, d.fallback ? 1 : 0, d.shielded ? 1 : 0,
                                   d.safe_share, d.search_accel_mps2, d.search_turn ? 1 : 0, d.emergency_brake ? 1 : 0,
                                   name_of(d.override_rule));
    for (const sim::VehicleRecord& v : st.vehicles) {
      line += fmt::format(",{},{:.3f},{:.3f},{:.3f},{},{:.4f},{:.4f},{:.4f}", v.present ? 1 : 0, v.x_m, v.y_m, v.v_mps,
                          intersection::to_string(v.intention), v.belief[0], v.belief[1], v.belief[2]);
    }
    csv.row(line);
  }
  csv.close();
}

/// DIR/trajectory.csv: the ego's motion at 10 Hz, with the measures comfort is judged on (sim/comfort.h).
void write_trajectory_csv(const std::filesystem::path& dir, const sim::EpisodeResult& r) {
  CsvFile csv(dir / "trajectory.csv",
              "t_s,x_m,y_m,heading_rad,v_mps,lon_accel_mps2,lat_accel_mps2,lon_jerk_mps3,jerk_mps3,yaw_rate_rps,yaw_accel_rps2");
  const sim::ComfortSeries cs = sim::comfort_series(r.trajectory, sim::World::kSample_s);
  for (std::size_t i = 0; i < r.trajectory.size(); ++i) {
    const sim::MotionSample& ms = r.trajectory[i];
    csv.row(fmt::format("{:.2f},{:.3f},{:.3f},{:.4f},{:.3f},{:.3f},{:.3f},{:.3f},{:.3f},{:.4f},{:.4f}", ms.t_s, ms.x_m, ms.y_m,
                        ms.heading_rad, ms.v_mps, ms.lon_accel_mps2, ms.lat_accel_mps2, cs.lon_jerk_mps3[i], cs.jerk_mps3[i],
                        cs.yaw_rate_rps[i], cs.yaw_accel_rps2[i]));
  }
  csv.close();
}

/// summary.json's "comfort": the report, each measure's worst value and the bounds they are judged by.
nlohmann::json comfort_json(const sim::ComfortReport& c) {
  const sim::ComfortBounds bounds;
  nlohmann::json comfort = {{"comfortable", c.comfortable}, {"first_violation", c.first_violation}};
  sim::for_each_worst(c, [&](const char* name, double value) { comfort[name] = value; });
  comfort["bounds"] = {{"lon_accel_mps2", {bounds.min_lon_accel_mps2, bounds.max_lon_accel_mps2}},
                       {"lat_accel_mps2", bounds.max_abs_lat_accel_mps2},
                       {"lon_jerk_mps3", bounds.max_abs_lon_jerk_mps3},
                       {"jerk_mps3", bounds.max_abs_jerk_mps3},
                       {"yaw_rate_rps", bounds.max_abs_yaw_rate_rps},
                       {"yaw_accel_rps2", bounds.max_abs_yaw_accel_rps2}};
  return comfort;
}

/// summary.json's "overrides": how often each safety rule overrode the planner.
nlohmann::json overrides_json(const sim::EpisodeMetrics& m) {
  nlohmann::json overrides = nlohmann::json::object();
  for (const auto& [rule, name] : scene::kOverrideNames) {
    if (rule != scene::Override::none) overrides[std::string(name)] = m.overrides[static_cast<std::size_t>(rule)];
  }
  return overrides;
}

/// DIR/summary.json: the episode's measures, `extra`'s keys and the scenario's parameters.
nlohmann::json summary_json(const eval::Scenario& s, const sim::EpisodeResult& r, const nlohmann::json& extra) {
  nlohmann::json j;
  j["scenario"] = s.name;
  const sim::EpisodeMetrics& m = r.metrics;
  const auto maybe = [](const std::optional<double>& v) { return v ? nlohmann::json(*v) : nlohmann::json(nullptr); };
  j["outcome"] = std::string(sim::to_string(m.outcome));
  j["time_to_pass_s"] = maybe(m.time_to_pass_s);
  j["duration_s"] = m.duration_s;
  j["min_distance_m"] = maybe(m.min_distance_m);
  j["min_ttc_s"] = maybe(m.min_ttc_s);
  j["closer_than_safe_distance"] = m.too_close;
  j["path"] = m.path_name;
  j["comfort"] = comfort_json(m.comfort);
  j["emergency_brakes"] = m.emergency_brakes;
  j["overrides"] = overrides_json(m);
  j["max_lateral_accel_mps2"] = r.max_lateral_accel_mps2;
  j["planning_mean_ms"] = m.planning_mean_ms;
  j["planning_p99_ms"] = m.planning_p99_ms;
  j["planning_max_ms"] = r.planning_max_ms;
  j["arena_pages"] = pomdp::to_string(pomdp::BlockCache::instance().pages());
  j["decisions"] = m.decisions;
  j["fallbacks"] = m.fallbacks;
  for (const auto& [k, v] : extra.items()) j[k] = v;
  j["parameters"] = eval::to_json(s);
  return j;
}

}  // namespace

void write_episode_outputs(const std::filesystem::path& dir, const eval::Scenario& s, const sim::EpisodeResult& r,
                           bool figures, const nlohmann::json& extra) {
  write_steps_csv(dir, s, r);
  write_trajectory_csv(dir, r);
  write_text(dir / "summary.json", summary_json(s, r, extra).dump(2) + "\n");
  write_replay_html(dir, s, r);
  if (figures) {
    figures::write_trajectory_figure(s, r, (dir / "trajectory.png").string());
    figures::write_belief_figure(s, r, (dir / "belief.png").string());
    figures::write_speed_figure(s, r, (dir / "speed.png").string());
  }
}

std::vector<std::string> episode_file_names() {
  return {"steps.csv", "trajectory.csv", "summary.json", "replay.html", "trajectory.png", "belief.png", "speed.png"};
}

std::string episode_files_line(const std::filesystem::path& dir, bool figures) {
  return "wrote " + dir.string() + "/{steps.csv, trajectory.csv, summary.json, replay.html" + (figures ? ", trajectory.png, belief.png, speed.png" : "") + "}";
}

std::string episode_headline(const sim::Scenario& s, const sim::EpisodeResult& r) {
  const sim::EpisodeMetrics& m = r.metrics;
  std::string line = fmt::format("{}: {} via {}", s.name, sim::to_string(m.outcome), m.path_name);
  if (m.time_to_pass_s) line += fmt::format(", passed the intersection at {:.1f} s", *m.time_to_pass_s);
  if (m.min_distance_m) line += fmt::format(", min distance {:.2f} m", *m.min_distance_m);
  line += fmt::format(", planning {:.1f} ms mean / {:.1f} ms p99 over {} decisions", m.planning_mean_ms, m.planning_p99_ms,
                      m.decisions);
  return line;
}

}  // namespace ctp::app
