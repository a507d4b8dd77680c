#include "ctp/pomdp/search_types.h"

#include <cmath>
#include <string>

#include "ctp/common/error.h"

namespace ctp::pomdp {
namespace {

[[noreturn]] void fail(const std::string& what) { throw InvalidInputError(what); }

void check_common(const char* who, double ucb_c, std::uint32_t max_depth, std::uint32_t min_particles,
                  std::uint32_t max_attempts) {
  const std::string w(who);
  if (!(ucb_c >= 0.0 && ucb_c <= 1e15)) fail(w + ".ucb_c must be 0 to 1e15, got " + std::to_string(ucb_c));
  if (max_depth == 0) fail(w + ".max_depth must be > 0");
  if (max_depth > 100000) fail(w + ".max_depth must be <= 100000, got " + std::to_string(max_depth));
  if (min_particles == 0) fail(w + ".min_particles must be > 0");
  if (max_attempts == 0) fail(w + ".max_replenish_attempts must be > 0");
}

}  // namespace

void Budget::validate() const {
  if (!(time_ms >= 0.0 && time_ms <= kMaxBudgetMs)) {
    fail("budget.time_ms must be 0 (none) to " + std::to_string(static_cast<long long>(kMaxBudgetMs)) + " ms, got " +
         std::to_string(time_ms));
  }
  if (iterations == 0 && time_ms == 0.0)
    fail("budget: set iterations > 0 or time_ms > 0 (both are zero, the search would never end)");
}

void AbtParams::validate() const {
  check_common("abt", ucb_c, max_depth, min_particles, max_replenish_attempts);
  if (max_root_histories != 0 && max_root_histories < min_particles)
    fail("abt.max_root_histories must be 0 (no bound) or >= min_particles (" + std::to_string(min_particles) +
         "), got " + std::to_string(max_root_histories));
}

void PomcpParams::validate() const {
  check_common("pomcp", ucb_c, max_depth, min_particles, max_replenish_attempts);
}

double checked_discount(double discount) {
  if (!(discount > 0.0 && discount <= 1.0)) fail("model.discount() must be in (0, 1], got " + std::to_string(discount));
  return discount;
}

void fill_storage_stats(SearchStats& st, std::uint64_t iterations, std::uint64_t tree_nodes,
                        std::uint64_t history_steps, std::uint64_t memory_bytes) {
  st.iterations = iterations;
  st.tree_nodes = tree_nodes;
  st.history_steps = history_steps;
  st.memory_bytes = memory_bytes;
  st.bytes_per_history_step =
      history_steps == 0 ? 0.0 : static_cast<double>(memory_bytes) / static_cast<double>(history_steps);
}

std::string_view to_string(SearchStatus s) noexcept {
  switch (s) {
    case SearchStatus::kOk: return "ok";
    case SearchStatus::kNoParticles: return "no_particles";
    case SearchStatus::kNoLegalActions: return "no_legal_actions";
  }
  return "unknown";
}

std::string_view to_string(PruneMode m) noexcept {
  switch (m) {
    case PruneMode::kIncremental: return "incremental";
    case PruneMode::kAmortised: return "amortised";
    case PruneMode::kEveryStep: return "every-step";
    case PruneMode::kNever: return "never";
  }
  return "unknown";
}

std::optional<PruneMode> parse_prune_mode(std::string_view name) noexcept {
  if (name == "incremental") return PruneMode::kIncremental;
  if (name == "amortised") return PruneMode::kAmortised;
  if (name == "every-step") return PruneMode::kEveryStep;
  if (name == "never") return PruneMode::kNever;
  return std::nullopt;
}

std::string_view to_string(ValueEstimator e) noexcept { return e == ValueEstimator::kMax ? "max" : "mean"; }

std::optional<ValueEstimator> parse_value_estimator(std::string_view name) noexcept {
  if (name == "max") return ValueEstimator::kMax;
  if (name == "mean") return ValueEstimator::kMean;
  return std::nullopt;
}

std::string_view to_string(Recommendation r) noexcept {
  return r == Recommendation::kMostVisited ? "most-visited" : "best-mean";
}

std::optional<Recommendation> parse_recommendation(std::string_view name) noexcept {
  if (name == "best-mean") return Recommendation::kBestMean;
  if (name == "most-visited") return Recommendation::kMostVisited;
  return std::nullopt;
}

std::string_view to_string(BeliefStatus s) noexcept {
  switch (s) {
    case BeliefStatus::kOk: return "ok";
    case BeliefStatus::kReplenished: return "replenished";
    case BeliefStatus::kLowParticles: return "low_particles";
    case BeliefStatus::kDepleted: return "depleted";
  }
  return "unknown";
}

}  // namespace ctp::pomdp
