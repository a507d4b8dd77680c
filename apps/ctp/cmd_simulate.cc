// ctp simulate: one closed-loop left turn (paper, Sections III and IV).

#include <fmt/format.h>

#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "ctp/common/error.h"
#include "ctp/figures/sim_figures.h"
#include "ctp/io/scenario_file.h"
#include "output.h"

namespace ctp::app {

namespace {

struct SimulateOptions {
  std::string scenario;
  std::string out;
  std::optional<std::uint64_t> seed;
  std::optional<double> step_ms;
  std::optional<std::uint64_t> iterations;
  std::string solver;
  std::string paths;
  bool no_figures = false;
};

int run_simulate(const SimulateOptions& o) {
  sim::Scenario s = io::load_scenario_file(o.scenario);
  if (o.seed) s.seed = *o.seed;
  if (o.step_ms || o.iterations) {
    s.budget = {o.iterations.value_or(0), o.step_ms.value_or(0.0)};
    s.budget.validate();
  }
  if (!o.solver.empty()) s.planner.solver = o.solver == "pomcp" ? lt::SolverKind::pomcp : lt::SolverKind::abt;
  if (!o.paths.empty()) s.planner.paths = o.paths == "baseline" ? lt::PathFamily::baseline : lt::PathFamily::ctp;
  const std::filesystem::path dir = prepare_out_dir(o.out);
  const sim::EpisodeResult r = sim::run_episode(s);

  const std::size_t nv = s.oncoming.size();
  std::string header =
      "t_s,ego_x_m,ego_y_m,ego_s_m,ego_v_mps,ego_a_mps2,turn,path,march_ratio,planning_ms,iterations,fallback";
  for (std::size_t i = 0; i < nv; ++i) {
    header += fmt::format(",o{0}_present,o{0}_x_m,o{0}_y_m,o{0}_v_mps,o{0}_intention,o{0}_p_left,o{0}_p_straight,o{0}_p_right", i);
  }
  {
    CsvFile csv(dir / "steps.csv", header);
    for (const sim::StepRecord& st : r.steps) {
      std::string line = fmt::format("{:.2f},{:.3f},{:.3f},{:.3f},{:.3f},{:.1f},{},{},{:.4f},{:.3f},{},{}", st.t_s,
                                     st.ego_x_m, st.ego_y_m, st.ego_s_m, st.ego_v_mps, st.accel_mps2, st.turn ? 1 : 0,
                                     st.path >= 0 ? (s.planner.paths == lt::PathFamily::baseline ? std::string("baseline")
                                                                                                 : "ctp" + std::to_string(st.path + 1))
                                                  : std::string("none"),
                                     st.march_ratio, st.planning_ms, st.iterations, st.fallback ? 1 : 0);
      for (const sim::VehicleRecord& v : st.vehicles) {
        line += fmt::format(",{},{:.3f},{:.3f},{:.3f},{},{:.4f},{:.4f},{:.4f}", v.present ? 1 : 0, v.x_m, v.y_m, v.v_mps,
                            ix::to_string(v.intention), v.belief[0], v.belief[1], v.belief[2]);
      }
      csv.row(line);
    }
  }
  nlohmann::json j;
  j["scenario"] = s.name;
  j["outcome"] = std::string(sim::to_string(r.outcome));
  j["time_to_pass_s"] = r.time_to_pass_s ? nlohmann::json(*r.time_to_pass_s) : nlohmann::json(nullptr);
  j["duration_s"] = r.duration_s;
  j["min_distance_m"] = r.min_distance_m >= 1e8 ? nlohmann::json(nullptr) : nlohmann::json(r.min_distance_m);
  j["min_ttc_s"] = r.min_ttc_s >= 1e8 ? nlohmann::json(nullptr) : nlohmann::json(r.min_ttc_s);
  j["closer_than_safe_distance"] = r.too_close;
  j["path"] = r.path_name;
  j["hardest_braking_mps2"] = r.hardest_braking_mps2;
  j["max_jerk_mps3"] = r.max_jerk_mps3;
  j["max_lateral_accel_mps2"] = r.max_lateral_accel_mps2;
  j["planning_mean_ms"] = r.planning_mean_ms;
  j["planning_p99_ms"] = r.planning_p99_ms;
  j["planning_max_ms"] = r.planning_max_ms;
  j["decisions"] = r.steps.size();
  j["fallbacks"] = r.fallbacks;
  j["parameters"] = io::to_json(s);
  write_text(dir / "summary.json", j.dump(2) + "\n");
  if (!o.no_figures) {
    figures::write_trajectory_figure(s, r, (dir / "trajectory.png").string());
    figures::write_belief_figure(s, r, (dir / "belief.png").string());
    figures::write_speed_figure(s, r, (dir / "speed.png").string());
  }
  std::cout << fmt::format("{}: {} via {}", s.name, sim::to_string(r.outcome), r.path_name);
  if (r.time_to_pass_s) std::cout << fmt::format(", passed the intersection at {:.1f} s", *r.time_to_pass_s);
  if (r.min_distance_m < 1e8) std::cout << fmt::format(", min distance {:.2f} m", r.min_distance_m);
  std::cout << fmt::format(", planning {:.1f} ms mean / {:.1f} ms p99 over {} decisions\n", r.planning_mean_ms,
                           r.planning_p99_ms, r.steps.size());
  std::cout << "wrote " << dir.string() << "/{steps.csv, summary.json" << (o.no_figures ? "" : ", trajectory.png, belief.png, speed.png")
            << "}\n";
  return 0;
}

}  // namespace

Runner register_simulate(CLI::App& app) {
  auto o = std::make_shared<SimulateOptions>();
  app.add_option("scenario", o->scenario, "Scenario file (YAML)")->required()->check(CLI::ExistingFile);
  app.add_option("--out", o->out, "Output directory")->required();
  app.add_option("--seed", o->seed, "Override the scenario's seed");
  app.add_option("--step-ms", o->step_ms, "Override the budget: milliseconds per decision");
  app.add_option("--iterations", o->iterations, "Override the budget: iterations per decision");
  app.add_option("--solver", o->solver, "Override the solver")->check(CLI::IsMember({"abt", "pomcp"}));
  app.add_option("--paths", o->paths, "Override the path family")->check(CLI::IsMember({"ctp", "baseline"}));
  app.add_flag("--no-figures", o->no_figures, "Skip the PNG figures");
  return [o] { return run_simulate(*o); };
}

}  // namespace ctp::app
