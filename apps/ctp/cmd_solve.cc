// `ctp solve`: runs R episodes of a benchmark POMDP with ABT or POMCP and reports the mean
// discounted return (with its standard error), steps per episode, iterations per second, time per
// step (mean, p99) and bytes per stored history step; optionally writes them as JSON.

#include <CLI/CLI.hpp>
#include <fmt/core.h>
#include <vector>
#include <memory>
#include <string>

#include "commands.h"
#include "ctp/common/error.h"
#include "ctp/common/safe_file.h"
#include "ctp/common/text_file.h"
#include "ctp/problems/solve.h"

namespace ctp::app {

namespace {

/// The problem, the solver, the budget and the runs.
void add_run_options(CLI::App& app, problems::SolveOptions& o, std::string& json_path) {
  app.add_option("--problem", o.problem, "tiger | rocksample:N:K | tag")->required();
  add_named_option(app, "--solver", o.solver, "abt | pomcp")->required()->default_str("");  // no default to show
  app.add_option("--step-ms", o.step_ms, "wall-clock budget per step, milliseconds");
  app.add_option("--iterations", o.iterations, "iteration budget per step (bit-identical runs)")
      ->transform(unsigned_number());
  app.add_option("--runs", o.runs, "episodes")->default_val(100)->transform(integer_number());
  app.add_option("--seed", o.seed, "seed of every generator")->default_val(1)->transform(unsigned_number());
  app.add_option("--json", json_path, "write the report as JSON to this file")
      ->check(CLI::Validator(
          [](std::string& s) { return s.empty() ? std::string("expected a file name, got ''") : std::string(); },
          "FILE"));
  app.add_option("--max-steps", o.max_steps, "steps per episode (0: tiger 90, rocksample 150, tag 90)")
      ->transform(integer_number());
}

/// The solvers' parameters.
void add_search_options(CLI::App& app, problems::SolveOptions& o) {
  app.add_option("--ucb-c", o.ucb_c, "UCB1 exploration constant (default: tiger 110, rocksample 5, tag 10)")
      ->check(finite_number(0.0, 1e15));
  app.add_option("--max-depth", o.max_depth, "search depth below the root")
      ->default_val(90)
      ->transform(integer_number());
  app.add_option("--min-particles", o.min_particles, "root particles after each step (0: tag 5000, others 1000)")
      ->transform(integer_number());
  add_named_option(app, "--leaf", o.leaf, "heuristic | rollout (default: abt heuristic, pomcp rollout)");
  add_named_option(app, "--estimator", o.estimator, "abt belief value estimator: mean (TAPIR's) | max");
  app.add_option("--max-root-histories", o.max_root_histories,
                 "abt: histories kept below the root after a step (0: no bound)")
      ->transform(integer_number());
  add_named_option(
      app, "--prune", o.prune,
      "abt: incremental (a bounded share each step) | amortised (all at once when the entry arena doubled) | "
      "every-step | never");
  add_named_option(app, "--recommendation", o.recommendation, "root action: best-mean | most-visited");
}

/// The problems' domain knowledge: leaf values and searched actions.
void add_knowledge_options(CLI::App& app, problems::SolveOptions& o) {
  add_named_option(
      app, "--rocksample-heuristic", o.rocksample_heuristic,
      "RockSample heuristic: mdp (exact MDP, TAPIR's) | exit (walk east, DESPOT's lower bound) | "
      "belief (expected value of the MDP route through the likely good rocks) | belief-mix (its mean with mdp) | "
      "belief-check (the route also checks the even rocks on arrival)");
  add_named_option(app, "--rocksample-actions", o.rocksample_actions,
                   "RockSample searched actions: legal (TAPIR's) | preferred (Silver & Veness' smart knowledge) | "
                   "preferred-check (also Check of the rock under the rover while it is not known good)");
  add_named_option(app, "--tag-heuristic", o.tag_heuristic,
                   "Tag heuristic: tapir (chase estimate) | mdp (fully observable MDP, upper bound) | belief (expected "
                   "return of a search policy under the node's exact posterior, then the chase estimate; ABT)");
  add_named_option(app, "--tag-actions", o.tag_actions,
                   "Tag searched actions: legal (all five) | preferred (Tag only when the opponent is seen, else "
                   "the moves that change the cell)");
  app.add_option("--tag-heuristic-steps", o.tag_heuristic_steps,
                 "Tag heuristic: steps per cell of distance (default 5 = 1/0.2, TAPIR's)")
      ->check(finite_number(0.0, 1000.0));
  app.add_option("--tag-policy-steps", o.tag_policy_steps,
                 "with --tag-heuristic belief: steps of the search policy (default 12; 0: the chase estimate "
                 "averaged over the posterior)")
      ->transform(integer_number());
}

void print_report(const problems::SolveReport& rep) {
  const auto& o = rep.options;
  fmt::print("problem {}  solver {}  budget {}  runs {}  seed {}\n", o.problem, name_of(o.solver),
             o.iterations > 0 && o.step_ms > 0 ? fmt::format("{} it / {} ms", o.iterations, o.step_ms)
             : o.iterations > 0                ? fmt::format("{} iterations", o.iterations)
                                               : fmt::format("{} ms", o.step_ms),
             rep.runs, o.seed);
  fmt::print("mean discounted return   {:.3f} +- {:.3f} (standard error)\n", rep.mean_discounted_return,
             rep.stderr_discounted_return);
  fmt::print("mean steps per episode   {:.2f}\n", rep.mean_steps);
  fmt::print("iterations per second    {:.0f}  ({:.0f} per step)\n", rep.iterations_per_second,
             rep.mean_iterations_per_step);
  fmt::print("time per step            mean {:.3f} ms, p99 {:.3f} ms  (update: mean {:.3f} ms, p99 {:.3f} ms)\n",
             rep.step_ms_mean, rep.step_ms_p99, rep.update_ms_mean, rep.update_ms_p99);
  fmt::print("bytes per history step   mean {:.1f}, max {:.1f}  (peak memory {:.1f} MB, {} pages)\n",
             rep.bytes_per_history_step_mean, rep.bytes_per_history_step_max, rep.peak_memory_bytes / 1e6,
             rep.arena_pages == pomdp::ArenaPages::kHuge ? "huge" : "4 KiB");
  if (rep.lost_belief_runs > 0) fmt::print("episodes with a lost belief: {}\n", rep.lost_belief_runs);
}

}  // namespace

Runner register_solve(CLI::App& app) {
  auto opt = std::make_shared<problems::SolveOptions>();
  auto json_path = std::make_shared<std::string>();
  auto verbose = std::make_shared<bool>(false);
  add_run_options(app, *opt, *json_path);
  add_search_options(app, *opt);
  add_knowledge_options(app, *opt);
  app.add_flag("--verbose", *verbose, "print every episode");
  return [opt, json_path, verbose]() -> int {
    opt->validate();  // throws InvalidInputError: one line on stderr, exit status 2
    const auto progress = [&](int run, const problems::EpisodeResult& r) {
      if (*verbose) fmt::print("run {:4d}: return {:9.3f}  steps {:3d}{}\n", run, r.discounted_return, r.steps,
                               r.lost_belief ? "  (belief lost)" : "");
    };
    const problems::SolveReport rep = problems::run_solve(*opt, progress);
    print_report(rep);
    if (!json_path->empty()) {
      // Whole or not at all; a full disk ends the command with an error, never a cut report.
      write_file_atomic(*json_path, problems::report_json(rep) + "\n", Links::follow);
    }
    return 0;
  };
}

Runner register_pool(CLI::App& app) {
  auto files = std::make_shared<std::vector<std::string>>();
  app.add_option("reports", *files, "ctp solve --json reports of one configuration (seeds and run counts may differ)")
      ->required()
      ->check(CLI::ExistingFile);
  return [files]() -> int {
    std::vector<std::pair<std::string, std::string>> docs;
    for (const std::string& f : *files) {
      docs.emplace_back(f, read_text_file(f, "a ctp solve --json report", kMaxJsonBytes));
    }
    const problems::PooledReturns p = problems::pool_reports(docs);
    for (const auto& part : p.parts) fmt::print("{}: {} runs, mean discounted return {:.3f}\n", part.name, part.runs, part.mean_discounted_return);
    fmt::print("pooled: {} runs, mean discounted return {:.3f} +- {:.3f} (standard error)\n", p.runs, p.mean_discounted_return,
               p.stderr_discounted_return);
    return 0;
  };
}

}  // namespace ctp::app
