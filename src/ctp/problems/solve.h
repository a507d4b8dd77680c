#pragma once
/// Runs episodes of a benchmark problem with ABT or POMCP and measures them: the engine of
/// `ctp solve`. Problems: "tiger", "rocksample:N:K" (or "rocksample" for 7:8), "tag".

#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "ctp/common/enum_names.h"
#include "ctp/pomdp/arena_allocator.h"
#include "ctp/pomdp/search_types.h"
#include "ctp/problems/tag.h"

namespace ctp::problems {

/// Steps of TagBelief's search policy behind the belief leaf value when not given.
inline constexpr int kDefaultTagPolicySteps = TagBelief::Knowledge{}.policy_steps;

/// The solver a benchmark run uses.
enum class Solver : std::uint8_t { kAbt, kPomcp };
/// RockSample's leaf value: the exact MDP (upper bound, TAPIR's), walking east to the exit (lower
/// bound, DESPOT's), or RockSampleKnowledge's belief values (docs/solvers.md): the expected value
/// of the MDP route through the likely good rocks, its mean with the MDP value, or the route that
/// also checks the even rocks on arrival.
enum class RockSampleHeuristic : std::uint8_t { kMdp, kExit, kBelief, kBeliefMix, kBeliefCheck };
/// RockSample's searched actions: the legal ones (TAPIR's), Silver & Veness' preferred ones, or
/// those and Check of the rock under the rover while it is not known good.
enum class RockSampleActions : std::uint8_t { kLegal, kPreferred, kPreferredCheck };
/// Tag's leaf value: TAPIR's chase estimate, the fully observable MDP (upper bound), or TagBelief's
/// expected return of a search policy under the node's exact posterior (ABT).
enum class TagHeuristic : std::uint8_t { kTapir, kMdp, kBelief };
/// Tag's searched actions: all five, or TagKnowledge's (Tag only when the opponent is seen).
enum class TagActions : std::uint8_t { kLegal, kPreferred };

inline constexpr NamedValue<Solver> kSolverNames[] = {{Solver::kAbt, "abt"}, {Solver::kPomcp, "pomcp"}};
constexpr std::span<const NamedValue<Solver>> enum_names(Solver) { return kSolverNames; }
inline constexpr NamedValue<RockSampleHeuristic> kRockSampleHeuristicNames[] = {
    {RockSampleHeuristic::kMdp, "mdp"},
    {RockSampleHeuristic::kExit, "exit"},
    {RockSampleHeuristic::kBelief, "belief"},
    {RockSampleHeuristic::kBeliefMix, "belief-mix"},
    {RockSampleHeuristic::kBeliefCheck, "belief-check"}};
constexpr std::span<const NamedValue<RockSampleHeuristic>> enum_names(RockSampleHeuristic) {
  return kRockSampleHeuristicNames;
}
inline constexpr NamedValue<RockSampleActions> kRockSampleActionsNames[] = {
    {RockSampleActions::kLegal, "legal"},
    {RockSampleActions::kPreferred, "preferred"},
    {RockSampleActions::kPreferredCheck, "preferred-check"}};
constexpr std::span<const NamedValue<RockSampleActions>> enum_names(RockSampleActions) {
  return kRockSampleActionsNames;
}
inline constexpr NamedValue<TagHeuristic> kTagHeuristicNames[] = {
    {TagHeuristic::kTapir, "tapir"}, {TagHeuristic::kMdp, "mdp"}, {TagHeuristic::kBelief, "belief"}};
constexpr std::span<const NamedValue<TagHeuristic>> enum_names(TagHeuristic) { return kTagHeuristicNames; }
inline constexpr NamedValue<TagActions> kTagActionsNames[] = {{TagActions::kLegal, "legal"},
                                                              {TagActions::kPreferred, "preferred"}};
constexpr std::span<const NamedValue<TagActions>> enum_names(TagActions) { return kTagActionsNames; }

/// Bounds of a benchmark run's options (docs/solvers.md), checked before any episode runs: each is
/// far above what a study needs and keeps the report's memory bounded.
inline constexpr int kMaxRuns = 1000000;
inline constexpr int kMaxDepth = 10000;
inline constexpr int kMaxParticles = 10000000;

/// Options of a benchmark run. Zero / negative fields mean "the problem's default" where noted.
struct SolveOptions {
  std::string problem = "tag";   ///< tiger | rocksample:N:K | tag
  Solver solver = Solver::kAbt;
  double step_ms = 0.0;          ///< wall-clock budget per step, ms (0: none)
  std::uint64_t iterations = 0;  ///< iteration budget per step (0: none); at least one budget is required
  int runs = 100;                ///< episodes
  std::uint64_t seed = 1;        ///< every episode's generators derive from it
  int max_steps = 0;             ///< steps per episode (0: tiger 90, rocksample 150, tag 90)
  double ucb_c = -1.0;           ///< UCB1 constant (< 0: tiger 110, rocksample 5, tag 10)
  int max_depth = 90;            ///< search depth below the root
  int min_particles = 0;         ///< root particles after a step (0: tag 5000, others 1000)
  std::optional<pomdp::LeafEvaluation> leaf;                       ///< unset: abt heuristic, pomcp rollout
  pomdp::ValueEstimator estimator = pomdp::ValueEstimator::kMean;  ///< abt belief value (mean: TAPIR's default)
  int max_root_histories = 0;    ///< abt: bound on histories kept below the root (0: none)
  pomdp::PruneMode prune = pomdp::PruneMode::kIncremental;  ///< abt
  pomdp::Recommendation recommendation = pomdp::Recommendation::kBestMean;
  RockSampleHeuristic rocksample_heuristic = RockSampleHeuristic::kMdp;
  RockSampleActions rocksample_actions = RockSampleActions::kLegal;
  TagHeuristic tag_heuristic = TagHeuristic::kTapir;
  TagActions tag_actions = TagActions::kLegal;
  double tag_heuristic_steps = -1.0;  ///< Tag heuristic steps per cell of distance (< 0: 5, TAPIR's)
  /// With TagHeuristic::kBelief: steps of TagBelief's search policy behind the leaf value (< 0:
  /// kDefaultTagPolicySteps; 0: the chase estimate averaged over the node's posterior)
  int tag_policy_steps = -1;
  /// Throws ctp::InvalidInputError naming the offending option.
  void validate() const;
};

/// One episode.
struct EpisodeResult {
  double discounted_return = 0.0;
  double undiscounted_return = 0.0;
  int steps = 0;
  bool lost_belief = false;  ///< the belief was depleted before the episode ended
};

/// Aggregates over all episodes (time figures are wall-clock, steady_clock).
struct SolveReport {
  SolveOptions options;  ///< with defaults resolved
  int runs = 0;
  double mean_discounted_return = 0.0;
  double stderr_discounted_return = 0.0;  ///< sample standard deviation / sqrt(runs)
  double mean_undiscounted_return = 0.0;
  double mean_steps = 0.0;
  double iterations_per_second = 0.0;  ///< sum of iterations / sum of search time
  double mean_iterations_per_step = 0.0;
  double step_ms_mean = 0.0;  ///< belief update of the previous observation + search, per real step
  double step_ms_p99 = 0.0;
  double update_ms_mean = 0.0;  ///< belief update alone (move the root, replenish, prune)
  double update_ms_p99 = 0.0;
  double bytes_per_history_step_mean = 0.0;  ///< memory held / stored history steps, at the end of each search
  double bytes_per_history_step_max = 0.0;
  double peak_memory_bytes = 0.0;  ///< largest memory held by the solver after a search
  pomdp::ArenaPages arena_pages = pomdp::ArenaPages::kSmall;  ///< the pages of the arenas' large blocks
  int lost_belief_runs = 0;
  std::vector<EpisodeResult> episodes;
};

/// Runs `options.runs` episodes. `progress(run, result)` is called after each (may be empty).
/// Throws ctp::InvalidInputError on bad options (unknown problem, no budget, ...).
SolveReport run_solve(const SolveOptions& options,
                      const std::function<void(int, const EpisodeResult&)>& progress = {});

/// The report as a JSON document (one object).
std::string report_json(const SolveReport& report);

/// Episodes of several reports (report_json documents) of one configuration, pooled: the same
/// problem, solver, budget and options but for the seed and the number of runs (for instance
/// seeds run side by side or on a cluster).
struct PooledReturns {
  struct Part {
    std::string name;
    std::size_t runs = 0;
    double mean_discounted_return = 0.0;
  };
  std::vector<Part> parts;
  std::size_t runs = 0;
  double mean_discounted_return = 0.0;
  double stderr_discounted_return = 0.0;  ///< of the pooled per-episode returns
};

/// `documents` are (name, JSON text) pairs. Throws ctp::InvalidInputError naming the document
/// that is not a report, or that differs from the first in more than its seed and run count.
PooledReturns pool_reports(const std::vector<std::pair<std::string, std::string>>& documents);

}  // namespace ctp::problems
