#include "ctp/problems/solve.h"

#include <gtest/gtest.h>

#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <set>

#include "ctp/common/error.h"
#include "ctp/common/testing/error_message.h"

namespace ctp::problems {
namespace {

SolveOptions tiny(const std::string& problem, Solver solver) {
  SolveOptions o;
  o.problem = problem;
  o.solver = solver;
  o.iterations = 150;
  o.runs = 3;
  o.max_steps = 10;
  o.min_particles = 200;
  o.seed = 5;
  return o;
}

TEST(Solve, ReportsEveryFigureAndIsDeterministicWithAnIterationBudget) {
  for (const char* problem : {"tiger", "rocksample:5:3", "tag"}) {
    for (const auto& [solver, name] : kSolverNames) {
      const SolveReport a = run_solve(tiny(problem, solver));
      const SolveReport b = run_solve(tiny(problem, solver));
      EXPECT_EQ(a.runs, 3);
      ASSERT_EQ(a.episodes.size(), 3U);
      EXPECT_EQ(a.mean_discounted_return, b.mean_discounted_return) << problem << " " << name;
      EXPECT_GT(a.mean_steps, 0.0);
      EXPECT_LE(a.mean_steps, 10.0);
      EXPECT_GT(a.iterations_per_second, 0.0);
      EXPECT_NEAR(a.mean_iterations_per_step, 150.0, 1e-9);
      EXPECT_GT(a.step_ms_mean, 0.0);
      EXPECT_GE(a.step_ms_p99, a.step_ms_mean * 0.0);
      EXPECT_GT(a.bytes_per_history_step_mean, 0.0);
      EXPECT_GE(a.stderr_discounted_return, 0.0);
      const auto j = nlohmann::json::parse(report_json(a));
      EXPECT_EQ(j["runs"], 3);
      EXPECT_EQ(j["problem"], problem);
      EXPECT_EQ(j["solver"], name);
      // The options by name, the leaf resolved to the solver's default.
      EXPECT_EQ(j["options"]["leaf"], solver == Solver::kAbt ? "heuristic" : "rollout");
      EXPECT_EQ(j["options"]["estimator"], "mean");
      EXPECT_EQ(j["options"]["prune"], "incremental");
      EXPECT_EQ(j["options"]["recommendation"], "best-mean");
      EXPECT_EQ(j["options"]["rocksample_heuristic"], "mdp");
      EXPECT_EQ(j["options"]["tag_actions"], "legal");
      EXPECT_DOUBLE_EQ(j["mean_discounted_return"].get<double>(), a.mean_discounted_return);
      EXPECT_TRUE(j.contains("stderr_discounted_return"));
      EXPECT_TRUE(j["step_ms"].contains("p99"));
      EXPECT_TRUE(j["bytes_per_history_step"].contains("mean"));
    }
  }
}

// Every domain-knowledge option of the problems runs deterministically, and each option reaches
// the search: the leaf values and the action sets give different episodes.
TEST(Solve, EveryKnowledgeOptionRunsDeterministically) {
  std::map<std::string_view, std::set<double>> by_heuristic;
  std::map<std::string_view, std::set<double>> by_actions;
  for (const auto& [heuristic, h] : kRockSampleHeuristicNames) {
    for (const auto& [actions, a] : kRockSampleActionsNames) {
      SolveOptions o = tiny("rocksample:7:8", Solver::kAbt);
      o.iterations = 400;
      o.max_steps = 25;
      o.runs = 4;
      o.rocksample_heuristic = heuristic;
      o.rocksample_actions = actions;
      const SolveReport x = run_solve(o);
      const SolveReport y = run_solve(o);
      EXPECT_EQ(x.mean_discounted_return, y.mean_discounted_return) << h << " " << a;
      EXPECT_EQ(x.episodes.size(), 4U);
      by_heuristic[a].insert(x.mean_discounted_return);
      by_actions[h].insert(x.mean_discounted_return);
    }
  }
  for (const auto& [a, returns] : by_heuristic) EXPECT_EQ(returns.size(), 5U) << "leaf values with actions " << a;
  for (const auto& [h, returns] : by_actions) EXPECT_EQ(returns.size(), 3U) << "action sets with heuristic " << h;
  std::set<double> tag_returns;
  for (const auto& [heuristic, h] : kTagHeuristicNames) {
    for (const auto& [actions, a] : kTagActionsNames) {
      SolveOptions o = tiny("tag", Solver::kAbt);
      o.max_steps = 30;
      o.tag_heuristic = heuristic;
      o.tag_actions = actions;
      const SolveReport x = run_solve(o);
      EXPECT_EQ(x.mean_discounted_return, run_solve(o).mean_discounted_return) << h << " " << a;
      tag_returns.insert(x.mean_discounted_return);
      // The belief leaf's policy length is resolved to its default, as the report records it.
      EXPECT_EQ(x.options.tag_policy_steps, heuristic == TagHeuristic::kBelief ? kDefaultTagPolicySteps : -1) << h;
    }
  }
  EXPECT_GE(tag_returns.size(), 5U);
  SolveOptions avg = tiny("tag", Solver::kAbt);
  avg.tag_heuristic = TagHeuristic::kBelief;
  avg.tag_policy_steps = 0;
  EXPECT_EQ(run_solve(avg).options.tag_policy_steps, 0);
}

// Reports of one configuration pool into the mean and standard error of all their episodes.
TEST(Solve, ReportsOfOneConfigurationPool) {
  SolveOptions a = tiny("tag", Solver::kAbt);
  SolveOptions b = a;
  b.seed = 6;
  b.runs = 4;
  const SolveReport ra = run_solve(a);
  const SolveReport rb = run_solve(b);
  const PooledReturns p = pool_reports({{"a", report_json(ra)}, {"b", report_json(rb)}});
  ASSERT_EQ(p.runs, 7U);
  ASSERT_EQ(p.parts.size(), 2U);
  EXPECT_NEAR(p.parts[0].mean_discounted_return, ra.mean_discounted_return, 1e-12);
  double sum = 0.0;
  for (const auto* r : {&ra, &rb}) {
    for (const auto& e : r->episodes) sum += e.discounted_return;
  }
  EXPECT_NEAR(p.mean_discounted_return, sum / 7.0, 1e-9);
  // One report alone pools into itself.
  const PooledReturns one = pool_reports({{"a", report_json(ra)}});
  EXPECT_NEAR(one.stderr_discounted_return, ra.stderr_discounted_return, 1e-9);
  // Another budget is another configuration; a document that is no report is refused.
  SolveOptions c = a;
  c.iterations = 151;
  EXPECT_THROW(pool_reports({{"a", report_json(ra)}, {"c", report_json(run_solve(c))}}), InvalidInputError);
  EXPECT_THROW(pool_reports({{"x", "{\"runs\": 1}"}}), InvalidInputError);
  EXPECT_THROW(pool_reports({{"x", "not json"}}), InvalidInputError);
  EXPECT_THROW(pool_reports({}), InvalidInputError);
  // The same report twice (or two of one seed: the same episodes) would count its episodes twice.
  EXPECT_THROW(pool_reports({{"a", report_json(ra)}, {"a again", report_json(ra)}}), InvalidInputError);
}

/// run_solve(o) throws InvalidInputError whose message contains `needle`.
void expect_error(const SolveOptions& o, const std::string& needle) {
  const std::string m = ctp::testing::error_message([&] { return run_solve(o); });
  EXPECT_NE(m.find(needle), std::string::npos) << m;
}

TEST(Solve, BadOptionsGiveClearErrors) {
  SolveOptions o = tiny("tag", Solver::kAbt);
  o.iterations = 0;
  expect_error(o, "budget");
  expect_error(tiny("chess", Solver::kAbt), "unknown problem");
  expect_error(tiny("tiger:1", Solver::kAbt), "unknown problem");
  expect_error(tiny("rocksample:7", Solver::kAbt), "rocksample:N:K");
  expect_error(tiny("rocksample:7:x", Solver::kAbt), "not an integer");
  expect_error(tiny("rocksample:7:20", Solver::kAbt), "rocksample.k");
  EXPECT_NO_THROW(tiny("rocksample", Solver::kAbt).validate());
  o = tiny("tag", Solver::kAbt);
  o.runs = 0;
  expect_error(o, "--runs");
  // Bounded before anything runs, with the value given.
  o.runs = 2147483647;
  expect_error(o, "--runs must be 1 to 1000000, got 2147483647");
  o = tiny("tag", Solver::kAbt);
  o.max_depth = 100000;
  expect_error(o, "--max-depth must be 1 to 10000, got 100000");
  o = tiny("tag", Solver::kAbt);
  o.min_particles = 2000000000;
  expect_error(o, "--min-particles must be 0 to 10000000, got 2000000000");
}

// A report with a key twice (nlohmann would keep one of them without a word) is refused, naming it.
TEST(Solve, PoolRefusesDuplicateKeys) {
  const std::string r = report_json(run_solve(tiny("tiger", Solver::kAbt)));
  const std::string twice = "{\"runs\": 2," + r.substr(r.find('{') + 1);
  ASSERT_NE(twice.find("\"runs\": 2,"), std::string::npos);
  try {
    (void)pool_reports({{"r.json", twice}});
    ADD_FAILURE() << "expected an error";
  } catch (const InvalidInputError& e) {
    EXPECT_EQ(std::string(e.what()), "r.json: key \"runs\" given twice in one object; expected each key once");
  }
}

TEST(Solve, OptionsTheRunWouldNotUseAreRefusedNotIgnored) {
  struct Unused {
    const char* problem;
    Solver solver;
    std::function<void(SolveOptions&)> set;
    const char* expect;
  };
  const Unused unused[] = {
      {"tag", Solver::kAbt, [](SolveOptions& x) { x.rocksample_actions = RockSampleActions::kPreferred; },
       "apply to --problem rocksample:N:K only"},
      {"tag", Solver::kAbt, [](SolveOptions& x) { x.rocksample_heuristic = RockSampleHeuristic::kExit; },
       "apply to --problem rocksample:N:K only"},
      {"rocksample:5:3", Solver::kAbt, [](SolveOptions& x) { x.tag_heuristic_steps = 2.0; },
       "apply to --problem tag only"},
      {"rocksample:5:3", Solver::kAbt, [](SolveOptions& x) { x.tag_heuristic = TagHeuristic::kMdp; },
       "apply to --problem tag only"},
      {"tiger", Solver::kAbt, [](SolveOptions& x) { x.tag_actions = TagActions::kPreferred; },
       "apply to --problem tag only"},
      {"tag", Solver::kPomcp, [](SolveOptions& x) { x.estimator = pomdp::ValueEstimator::kMax; }, "are ABT's"},
      {"tag", Solver::kPomcp, [](SolveOptions& x) { x.prune = pomdp::PruneMode::kNever; }, "are ABT's"},
      {"tag", Solver::kPomcp, [](SolveOptions& x) { x.max_root_histories = 100; }, "are ABT's"},
      {"tag", Solver::kPomcp, [](SolveOptions& x) { x.tag_actions = TagActions::kPreferred; },
       "--solver pomcp searches the legal actions"},
      // POMCP's leaves are rollouts by default, and --leaf rollout makes ABT's so: no heuristic used.
      {"tag", Solver::kPomcp, [](SolveOptions& x) { x.tag_heuristic_steps = 2.0; }, "this run's leaves are rollouts"},
      {"rocksample:5:3", Solver::kAbt,
       [](SolveOptions& x) {
         x.leaf = pomdp::LeafEvaluation::kRollout;
         x.rocksample_heuristic = RockSampleHeuristic::kExit;
       },
       "this run's leaves are rollouts"},
      {"rocksample:5:3", Solver::kPomcp,
       [](SolveOptions& x) {
         x.leaf = pomdp::LeafEvaluation::kHeuristic;
         x.rocksample_heuristic = RockSampleHeuristic::kBeliefCheck;
       },
       "needs ABT's node data"},
      {"tiger", Solver::kAbt, [](SolveOptions& x) { x.leaf = pomdp::LeafEvaluation::kHeuristic; },
       "Tiger has no heuristic"},
      {"rocksample:5:3", Solver::kAbt, [](SolveOptions& x) { x.tag_policy_steps = 4; }, "apply to --problem tag only"},
      {"tag", Solver::kAbt, [](SolveOptions& x) { x.tag_policy_steps = 4; }, "needs --tag-heuristic belief"},
      {"tag", Solver::kAbt,
       [](SolveOptions& x) {
         x.tag_heuristic = TagHeuristic::kBelief;
         x.tag_policy_steps = 1001;
       },
       "0 to 1000"},
      {"tag", Solver::kAbt,
       [](SolveOptions& x) {
         x.tag_heuristic = TagHeuristic::kBelief;
         x.tag_policy_steps = -3;
       },
       "0 to 1000"},
      {"tag", Solver::kAbt, [](SolveOptions& x) { x.tag_policy_steps = -3; }, "0 to 1000"},
      {"tag", Solver::kPomcp,
       [](SolveOptions& x) {
         x.leaf = pomdp::LeafEvaluation::kHeuristic;
         x.tag_heuristic = TagHeuristic::kBelief;
       },
       "needs ABT's node data"},
      {"tag", Solver::kAbt,
       [](SolveOptions& x) {
         x.leaf = pomdp::LeafEvaluation::kRollout;
         x.tag_heuristic = TagHeuristic::kBelief;
       },
       "this run's leaves are rollouts"},
  };
  for (const Unused& u : unused) {
    SolveOptions o = tiny(u.problem, u.solver);
    u.set(o);
    expect_error(o, u.expect);
  }
}

TEST(Solve, OptionsTheRunUsesAreAcceptedAndSoAreExplicitDefaults) {
  SolveOptions o = tiny("tag", Solver::kPomcp);
  o.tag_heuristic_steps = 2.0;
  o.leaf = pomdp::LeafEvaluation::kHeuristic;  // used with heuristic leaves: accepted
  EXPECT_NO_THROW(o.validate());
  o = tiny("tag", Solver::kPomcp);
  // A default given explicitly is accepted (the README's POMCP rows pass it).
  o.estimator = pomdp::ValueEstimator::kMean;
  EXPECT_NO_THROW(o.validate());
}

}  // namespace
}  // namespace ctp::problems
