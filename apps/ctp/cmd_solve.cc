// `ctp solve`: runs R episodes of a benchmark POMDP with ABT or POMCP and reports the mean
// discounted return (with its standard error), steps per episode, iterations per second, time per
// step (mean, p99) and bytes per stored history step; optionally writes them as JSON.

#include <CLI/CLI.hpp>
#include <fmt/core.h>
#include <fstream>
#include <vector>
#include <memory>
#include <string>

#include "commands.h"
#include "ctp/common/error.h"
#include "ctp/common/text_file.h"
#include "ctp/problems/solve.h"

namespace ctp::app {

Runner register_solve(CLI::App& app) {
  auto opt = std::make_shared<problems::SolveOptions>();
  auto json_path = std::make_shared<std::string>();
  auto verbose = std::make_shared<bool>(false);
  app.add_option("--problem", opt->problem, "tiger | rocksample:N:K | tag")->required();
  app.add_option("--solver", opt->solver, "abt | pomcp")->required();
  auto* ms = app.add_option("--step-ms", opt->step_ms, "wall-clock budget per step, milliseconds");
  auto* it = app.add_option("--iterations", opt->iterations, "iteration budget per step (bit-identical runs)")->transform(unsigned_number());
  (void)ms;
  (void)it;
  app.add_option("--runs", opt->runs, "episodes")->default_val(100)->transform(integer_number());
  app.add_option("--seed", opt->seed, "seed of every generator")->default_val(1)->transform(unsigned_number());
  app.add_option("--json", *json_path, "write the report as JSON to this file")
      ->check(CLI::Validator([](std::string& s) { return s.empty() ? std::string("expected a file name, got ''") : std::string(); }, "FILE"));
  app.add_option("--max-steps", opt->max_steps, "steps per episode (0: tiger 90, rocksample 150, tag 90)")
      ->transform(integer_number());
  app.add_option("--ucb-c", opt->ucb_c, "UCB1 exploration constant (default: tiger 110, rocksample 5, tag 10)")
      ->check(finite_number(0.0, 1e15));
  app.add_option("--max-depth", opt->max_depth, "search depth below the root")->default_val(90)->transform(integer_number());
  app.add_option("--min-particles", opt->min_particles, "root particles after each step (0: tag 5000, others 1000)")
      ->transform(integer_number());
  app.add_option("--leaf", opt->leaf, "heuristic | rollout (default: abt heuristic, pomcp rollout)");
  app.add_option("--estimator", opt->estimator, "abt belief value estimator: mean (TAPIR's) | max")->default_val("mean");
  app.add_option("--max-root-histories", opt->max_root_histories,
                 "abt: histories kept below the root after a step (0: no bound)")
      ->transform(integer_number());
  app.add_option("--prune", opt->prune,
                 "abt: incremental (a bounded share each step) | amortised (all at once when the entry arena doubled) | "
                 "every-step | never")
      ->default_val("incremental");
  app.add_option("--recommendation", opt->recommendation, "root action: best-mean | most-visited")
      ->default_val("best-mean");
  app.add_option("--rocksample-heuristic", opt->rocksample_heuristic,
                 "RockSample heuristic: mdp (exact MDP, TAPIR's) | exit (walk east, DESPOT's lower bound) | "
                 "belief (expected value of the MDP route through the likely good rocks) | belief-mix (its mean with mdp) | "
                 "belief-check (the route also checks the even rocks on arrival)")
      ->default_val("mdp");
  app.add_option("--rocksample-actions", opt->rocksample_actions,
                 "RockSample searched actions: legal (TAPIR's) | preferred (Silver & Veness' smart knowledge) | "
                 "preferred-check (also Check of the rock under the rover while it is not known good)")
      ->default_val("legal");
  app.add_option("--tag-heuristic", opt->tag_heuristic,
                 "Tag heuristic: tapir (chase estimate) | mdp (fully observable MDP, upper bound) | belief (expected "
                 "return of a search policy under the node's exact posterior, then the chase estimate; ABT)")
      ->default_val("tapir");
  app.add_option("--tag-actions", opt->tag_actions,
                 "Tag searched actions: legal (all five) | preferred (Tag only when the opponent is seen, else "
                 "the moves that change the cell)")
      ->default_val("legal");
  app.add_option("--tag-heuristic-steps", opt->tag_heuristic_steps,
                 "Tag heuristic: steps per cell of distance (default 5 = 1/0.2, TAPIR's)")
      ->check(finite_number(0.0, 1000.0));
  app.add_option("--tag-policy-steps", opt->tag_policy_steps,
                 "with --tag-heuristic belief: steps of the search policy (default 12; 0: the chase estimate "
                 "averaged over the posterior)")
      ->transform(integer_number());
  app.add_flag("--verbose", *verbose, "print every episode");
  return [opt, json_path, verbose]() -> int {
    opt->validate();  // throws InvalidInputError: one line on stderr, exit status 2
    const auto progress = [&](int run, const problems::EpisodeResult& r) {
      if (*verbose) fmt::print("run {:4d}: return {:9.3f}  steps {:3d}{}\n", run, r.discounted_return, r.steps,
                               r.lost_belief ? "  (belief lost)" : "");
    };
    const problems::SolveReport rep = problems::run_solve(*opt, progress);
    const auto& o = rep.options;
    fmt::print("problem {}  solver {}  budget {}  runs {}  seed {}\n", o.problem, o.solver,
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
    if (!json_path->empty()) {
      std::ofstream out(*json_path);
      if (!out) throw InvalidInputError("--json: cannot write " + *json_path);
      out << problems::report_json(rep) << "\n";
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
      docs.emplace_back(f, read_text_file(f, "a ctp solve --json report"));
    }
    const problems::PooledReturns p = problems::pool_reports(docs);
    for (const auto& part : p.parts) fmt::print("{}: {} runs, mean discounted return {:.3f}\n", part.name, part.runs, part.mean_discounted_return);
    fmt::print("pooled: {} runs, mean discounted return {:.3f} +- {:.3f} (standard error)\n", p.runs, p.mean_discounted_return,
               p.stderr_discounted_return);
    return 0;
  };
}

}  // namespace ctp::app
