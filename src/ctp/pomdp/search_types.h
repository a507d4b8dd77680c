#pragma once
/// Budgets, parameters, statuses and statistics shared by the ABT and POMCP solvers.

#include <algorithm>
#include <chrono>
#include <limits>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "ctp/common/enum_names.h"
#include "ctp/common/params.h"
#include "ctp/pomdp/model.h"

namespace ctp::pomdp {

/// Budget of one search (one real step): whichever limit is reached first ends the search.
/// A zero field means "no limit of this kind"; at least one must be set.
/// With an iteration budget only, the same seed gives bit-identical results.
struct Budget {
  std::uint64_t iterations = 0;  ///< number of simulated histories (0: unlimited)
  double time_ms = 0.0;          ///< wall-clock limit in milliseconds, steady_clock (0: unlimited)

  /// The largest time budget accepted: a day per step (larger values are mistakes, and beyond
  /// about 9e12 ms the deadline would overflow the clock).
  static constexpr double kMaxBudgetMs = 86'400'000.0;

  template <typename V>
  void describe(V& v) {
    v.field(iterations, {.name = "iterations", .doc = "search iterations per decision (0: no limit); reproducible whatever the load"});
    v.field(time_ms, {.name = "time_ms", .unit = "ms", .doc = "wall-clock limit per decision (0: no limit)",
                      .range = params::between(0.0, kMaxBudgetMs)});
  }
  /// At least one limit set.
  void check_relations(const std::string& where) const;
  /// Throws ctp::FieldError naming the field if both are zero or time_ms is negative, NaN or
  /// above kMaxBudgetMs.
  void validate(const std::string& where = "budget") const { params::validate(*this, where); }
};

/// How a belief node's value V(b) is estimated from its action values Q(b, a).
enum class ValueEstimator : std::uint8_t {
  kMax,   ///< V(b) = max over visited actions of Q(b, a) (a sample-based Bellman backup)
  kMean,  ///< V(b) = visit-weighted mean of Q(b, a) and of the leaf values (Monte Carlo)
};

/// Which root action the solver recommends.
enum class Recommendation : std::uint8_t {
  kBestMean,     ///< the visited action with the highest mean Q
  kMostVisited,  ///< the action with the most visits (ties: highest mean Q)
};

/// How a new leaf is evaluated.
enum class LeafEvaluation : std::uint8_t {
  kHeuristic,  ///< the model's heuristic if it has one, else a rollout
  kRollout,    ///< always a rollout with the model's rollout policy (or uniform legal actions)
};

/// How ABT gives back the part of its tree that the root can no longer reach after a real step.
enum class PruneMode : std::uint8_t {
  /// A bounded share per step, never a pass over the whole tree: the unreachable nodes go to free
  /// lists that the search reuses (a walk of at most twice as many nodes as the last search made,
  /// at least 4,096), and the oldest live histories are moved to the end of the entry arena (about
  /// as many entries as were stored since the last step, at least 65,536) so that the chunks they
  /// leave can be freed, while the entries span more than twice what the root reaches.
  kIncremental,
  kAmortised,  ///< compact everything when the entry arena has doubled since the last prune
  kEveryStep,  ///< compact everything after every real step
  kNever,      ///< keep everything (memory grows for the whole episode)
};
inline constexpr NamedValue<ValueEstimator> kValueEstimatorNames[] = {{ValueEstimator::kMax, "max"}, {ValueEstimator::kMean, "mean"}};
constexpr std::span<const NamedValue<ValueEstimator>> enum_names(ValueEstimator) { return kValueEstimatorNames; }
inline constexpr NamedValue<Recommendation> kRecommendationNames[] = {{Recommendation::kBestMean, "best-mean"},
                                                                      {Recommendation::kMostVisited, "most-visited"}};
constexpr std::span<const NamedValue<Recommendation>> enum_names(Recommendation) { return kRecommendationNames; }
inline constexpr NamedValue<LeafEvaluation> kLeafEvaluationNames[] = {{LeafEvaluation::kHeuristic, "heuristic"},
                                                                      {LeafEvaluation::kRollout, "rollout"}};
constexpr std::span<const NamedValue<LeafEvaluation>> enum_names(LeafEvaluation) { return kLeafEvaluationNames; }
inline constexpr NamedValue<PruneMode> kPruneModeNames[] = {{PruneMode::kIncremental, "incremental"},
                                                            {PruneMode::kAmortised, "amortised"},
                                                            {PruneMode::kEveryStep, "every-step"},
                                                            {PruneMode::kNever, "never"}};
constexpr std::span<const NamedValue<PruneMode>> enum_names(PruneMode) { return kPruneModeNames; }

[[nodiscard]] inline std::string_view to_string(PruneMode m) noexcept { return name_of(m); }
[[nodiscard]] inline std::optional<PruneMode> parse_prune_mode(std::string_view name) noexcept { return find_named<PruneMode>(name); }

/// Parameters of ABT (Kurniawati & Yadav 2013) as implemented in abt.h.
struct AbtParams {
  double ucb_c = 1.0;                 ///< UCB1 exploration constant, in reward units
  std::uint32_t max_depth = 90;       ///< histories stop this many steps below the current root
  std::uint32_t min_particles = 1000; ///< the root belief is replenished up to this count
  std::uint32_t max_replenish_attempts = 200000;  ///< bound on rejection-sampling attempts per step
  ValueEstimator estimator = ValueEstimator::kMean;  ///< TAPIR's default (measured better, docs/solvers.md)
  Recommendation recommendation = Recommendation::kBestMean;
  LeafEvaluation leaf = LeafEvaluation::kHeuristic;
  /// What happens to the part of the tree that the root cannot reach after a real step.
  PruneMode prune = PruneMode::kIncremental;
  /// Bound on the histories kept below the root after a real step (0: no bound). Beyond it those
  /// stored longest ago (the lowest in the entry arena: with kIncremental a moved history counts
  /// as stored when it was moved) are removed from the statistics and dropped.
  std::uint32_t max_root_histories = 0;

  template <typename V>
  void describe(V& v) {
    using params::between;
    v.field(ucb_c, {.name = "ucb_c", .unit = "reward", .doc = "UCB1 exploration constant", .range = between(0.0, 1e15)});
    v.field(max_depth, {.name = "max_depth", .doc = "histories stop this many steps below the current root", .range = between(1, 100000)});
    v.field(min_particles, {.name = "min_particles", .doc = "the root belief is replenished up to this count", .range = between(1, 10000000)});
    v.field(max_replenish_attempts,
            {.name = "max_replenish_attempts", .doc = "bound on rejection-sampling attempts per step", .range = between(1, 1000000000)});
    v.field(estimator, {.name = "estimator", .doc = "a belief node's value: the visit-weighted mean of its action values, or their max"});
    v.field(recommendation, {.name = "recommendation", .doc = "the root action recommended"});
    v.field(leaf, {.name = "leaf", .doc = "how a new leaf is valued: the model's heuristic, or a rollout"});
    v.field(prune, {.name = "prune", .doc = "how the part of the tree the root cannot reach after a step is given back"});
    v.field(max_root_histories, {.name = "max_root_histories",
                                 .doc = "bound on the histories kept below the root after a step (0: none; else >= min_particles)"});
  }
  void check_relations(const std::string& where) const;
  /// Throws ctp::FieldError naming the offending field.
  void validate(const std::string& where = "abt") const { params::validate(*this, where); }
};

/// Parameters of POMCP (Silver & Veness 2010) as implemented in pomcp.h.
struct PomcpParams {
  double ucb_c = 1.0;                 ///< UCB1 exploration constant, in reward units
  std::uint32_t max_depth = 90;       ///< simulations (and rollouts) stop this deep below the root
  std::uint32_t min_particles = 1000; ///< particle reinvigoration up to this count after a step
  std::uint32_t max_replenish_attempts = 200000;  ///< bound on rejection-sampling attempts per step
  Recommendation recommendation = Recommendation::kBestMean;
  LeafEvaluation leaf = LeafEvaluation::kRollout;

  template <typename V>
  void describe(V& v) {
    using params::between;
    v.field(ucb_c, {.name = "ucb_c", .unit = "reward", .doc = "UCB1 exploration constant", .range = between(0.0, 1e15)});
    v.field(max_depth, {.name = "max_depth", .doc = "simulations (and rollouts) stop this deep below the root", .range = between(1, 100000)});
    v.field(min_particles, {.name = "min_particles", .doc = "particle reinvigoration up to this count after a step", .range = between(1, 10000000)});
    v.field(max_replenish_attempts,
            {.name = "max_replenish_attempts", .doc = "bound on rejection-sampling attempts per step", .range = between(1, 1000000000)});
    v.field(recommendation, {.name = "recommendation", .doc = "the root action recommended"});
    v.field(leaf, {.name = "leaf", .doc = "how a new leaf is valued: the model's heuristic, or a rollout"});
  }
  /// Throws ctp::FieldError naming the offending field.
  void validate(const std::string& where = "pomcp") const { params::validate(*this, where); }
};

/// Outcome of a search.
enum class SearchStatus : std::uint8_t {
  kOk,              ///< an action was chosen
  kNoParticles,     ///< the root belief has no particle: nothing to search from (action: kNoAction)
  kNoLegalActions,  ///< the model gave no legal action at the root (action: kNoAction)
};

/// Outcome of a belief update after a real step.
enum class BeliefStatus : std::uint8_t {
  kOk,            ///< the child belief already had at least min_particles particles
  kReplenished,   ///< particles were added and the belief now has at least min_particles
  kLowParticles,  ///< bounded replenishment ended below min_particles (but above zero)
  kDepleted,      ///< no particle is consistent with the step: the belief is lost
};

inline constexpr NamedValue<SearchStatus> kSearchStatusNames[] = {{SearchStatus::kOk, "ok"},
                                                                  {SearchStatus::kNoParticles, "no_particles"},
                                                                  {SearchStatus::kNoLegalActions, "no_legal_actions"}};
constexpr std::span<const NamedValue<SearchStatus>> enum_names(SearchStatus) { return kSearchStatusNames; }
inline constexpr NamedValue<BeliefStatus> kBeliefStatusNames[] = {{BeliefStatus::kOk, "ok"},
                                                                  {BeliefStatus::kReplenished, "replenished"},
                                                                  {BeliefStatus::kLowParticles, "low_particles"},
                                                                  {BeliefStatus::kDepleted, "depleted"}};
constexpr std::span<const NamedValue<BeliefStatus>> enum_names(BeliefStatus) { return kBeliefStatusNames; }

[[nodiscard]] inline std::string_view to_string(SearchStatus s) noexcept { return name_of(s); }
[[nodiscard]] inline std::string_view to_string(BeliefStatus s) noexcept { return name_of(s); }
/// "max" | "mean", and back (nullopt for any other name).
inline std::string_view to_string(ValueEstimator e) noexcept { return name_of(e); }
inline std::optional<ValueEstimator> parse_value_estimator(std::string_view name) noexcept { return find_named<ValueEstimator>(name); }
/// "best-mean" | "most-visited", and back (nullopt for any other name).
inline std::string_view to_string(Recommendation r) noexcept { return name_of(r); }
inline std::optional<Recommendation> parse_recommendation(std::string_view name) noexcept { return find_named<Recommendation>(name); }

/// Statistics of one root action.
struct ActionValue {
  Action action = kNoAction;
  std::uint64_t visits = 0;
  double q = 0.0;  ///< mean Q estimate (0 if never visited)
};

/// Statistics of one search.
struct SearchStats {
  std::uint64_t iterations = 0;       ///< histories simulated in this search
  std::uint64_t tree_nodes = 0;       ///< belief nodes held after the search
  std::uint64_t history_steps = 0;    ///< stored history entries (ABT) or stored tree steps (POMCP)
  std::uint32_t max_depth = 0;        ///< deepest node reached in this search, below the root
  double time_ms = 0.0;               ///< wall-clock time of the search, steady_clock
  std::uint64_t memory_bytes = 0;     ///< bytes held by the solver's arenas (capacity)
  double bytes_per_history_step = 0;  ///< memory_bytes / history_steps
  double root_value = 0.0;            ///< V(root)
  std::vector<ActionValue> root_actions;  ///< every legal root action, in the model's order
};

/// Result of a search: the recommended action and the statistics.
struct Decision {
  SearchStatus status = SearchStatus::kOk;
  Action action = kNoAction;
  SearchStats stats;
};

/// Statistics of a belief update.
struct UpdateStats {
  BeliefStatus status = BeliefStatus::kOk;
  std::uint64_t particles = 0;        ///< particles of the new root after the update
  std::uint64_t added_particles = 0;  ///< particles added by replenishment
  bool reused_child = false;          ///< the new root existed in the tree (statistics kept)
  /// ABT, PruneMode::kIncremental: unreachable nodes freed, history entries moved, and entries
  /// whose memory was given back, in this update.
  std::uint64_t freed_nodes = 0;
  std::uint64_t moved_entries = 0;
  std::uint64_t released_entries = 0;
  double time_ms = 0.0;
};

/// `params` after params.validate(), which throws ctp::InvalidInputError naming a bad field.
template <class Params>
[[nodiscard]] Params validated(Params params) {
  params.validate();
  return params;
}

/// `discount` (a model's discount()) if it is in (0, 1]; else throws ctp::InvalidInputError.
double checked_discount(double discount);

/// Sets the fields of `st` that describe the search's size: iterations, tree_nodes,
/// history_steps, memory_bytes and bytes_per_history_step (0 without history steps).
void fill_storage_stats(SearchStats& st, std::uint64_t iterations, std::uint64_t tree_nodes,
                        std::uint64_t history_steps, std::uint64_t memory_bytes);

/// Deadline helper (steady_clock). A zero budget means no deadline.
class Deadline {
 public:
  /// `time_ms` <= 0: no limit. Limits beyond Budget::kMaxBudgetMs are taken as that (so that the
  /// end cannot overflow the clock and expire at once).
  explicit Deadline(double time_ms)
      : start_(std::chrono::steady_clock::now()),
        end_(time_ms > 0.0 ? start_ + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                          std::chrono::duration<double, std::milli>(std::min(time_ms, Budget::kMaxBudgetMs)))
                           : std::chrono::steady_clock::time_point::max()),
        limited_(time_ms > 0.0) {}
  [[nodiscard]] bool expired() const { return limited_ && std::chrono::steady_clock::now() >= end_; }
  [[nodiscard]] double elapsed_ms() const {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start_).count();
  }

 private:
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point end_;
  bool limited_;
};

}  // namespace ctp::pomdp
