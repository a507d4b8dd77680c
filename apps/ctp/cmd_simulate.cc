// ctp simulate: one closed-loop left turn (paper, Sections III and IV).

#include <fmt/format.h>

#include <filesystem>
#include <iostream>
#include <optional>

#include "commands.h"
#include "ctp/common/error.h"
#include "ctp/io/scenario_file.h"
#include "ctp/leftturn/profile.h"
#include "episode_output.h"
#include "output.h"

namespace ctp::app {

namespace {

struct SimulateOptions {
  std::string scenario;
  std::string out;
  std::optional<std::uint64_t> seed;
  std::optional<double> step_ms;
  std::optional<std::uint64_t> iterations;
  std::optional<leftturn::SolverKind> solver;
  std::optional<scene::PathFamily> paths;
  std::optional<leftturn::Profile> profile;
  bool no_figures = false;
};

int run_simulate(const SimulateOptions& o) {
  eval::Scenario s = io::load_scenario_file(o.scenario);
  if (o.seed) s.seed = *o.seed;
  if (o.step_ms || o.iterations) {
    s.budget = {o.iterations.value_or(0), o.step_ms.value_or(0.0)};
    try {
      s.budget.validate();
    } catch (const FieldError& e) {
      throw InvalidInputError(std::string(o.step_ms ? "--step-ms" : "--iterations") + ": " + e.what());
    }
  }
  if (o.solver) s.planner.solver = *o.solver;
  if (o.paths) s.planner.paths = *o.paths;
  if (o.profile) leftturn::apply_profile(*o.profile, s.planner, s.intersection.paths);
  const OutputDir out(o.out, episode_file_names(), {o.scenario});
  const std::filesystem::path& dir = out.path();
  const sim::EpisodeResult r = eval::run_scenario(s);

  write_episode_outputs(dir, s, r, !o.no_figures);
  std::cout << episode_headline(s, r) << "\n";
  std::cout << episode_files_line(dir, !o.no_figures) << "\n";
  return 0;
}

}  // namespace

Runner register_simulate(CLI::App& app) {
  auto o = std::make_shared<SimulateOptions>();
  app.add_option("scenario", o->scenario, "Scenario file (YAML)")->required()->check(CLI::ExistingFile);
  app.add_option("--out", o->out, "Output directory")->required();
  app.add_option("--seed", o->seed, "Override the scenario's seed")->transform(unsigned_number());
  app.add_option("--step-ms", o->step_ms, "Override the budget: milliseconds per decision");
  app.add_option("--iterations", o->iterations, "Override the budget: iterations per decision")->transform(unsigned_number());
  add_named_option(app, "--solver", o->solver, "Override the solver");
  add_named_option(app, "--paths", o->paths, "Override the path family");
  add_named_option(app, "--profile", o->profile, "Apply a planner profile over the scenario's planner (comfort, the defaults; paper: the paper's actions, controller and paths, docs/planner.md)");
  app.add_flag("--no-figures", o->no_figures, "Skip the PNG figures");
  return [o] { return run_simulate(*o); };
}

}  // namespace ctp::app
