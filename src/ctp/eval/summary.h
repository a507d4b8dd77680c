#pragma once
/// Per-planner statistics of a sweep, computed from its episode rows: outcome rates with Wilson
/// 95% intervals, time to pass (mean with a 95% interval, percentiles), regret against the oracle
/// on the scenarios both passed, and planning time. Written as summary.csv and summary.md.

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "ctp/eval/results.h"

namespace ctp::eval {

struct Interval {
  double lo = 0.0, hi = 0.0;
};

/// Wilson score interval of a binomial proportion (95% with z = 1.96); n = 0 gives [0, 1].
Interval wilson(std::size_t successes, std::size_t n, double z = 1.96);

struct Rate {
  std::size_t count = 0;
  double rate = 0.0;
  Interval ci;
};

struct PlannerSummary {
  std::string planner;
  std::string kind;
  bool oracle = false;
  std::size_t episodes = 0;
  Rate goal, collision, timeout, too_close;
  std::size_t passed = 0;  ///< episodes with a time to pass
  double ttp_mean_s = 0.0;
  Interval ttp_ci;         ///< 95% interval of the mean (normal approximation)
  double ttp_p10_s = 0.0, ttp_p50_s = 0.0, ttp_p90_s = 0.0;
  /// Against the oracle, on the scenarios both passed (unset without an oracle or pairs).
  std::size_t paired = 0;
  std::optional<double> regret_mean_s;
  std::optional<Interval> regret_ci;
  std::optional<double> regret_ratio;  ///< mean ttp / oracle's mean ttp - 1 on the pairs
  double min_distance_m = 0.0;         ///< smallest over the episodes
  Rate comfortable;                    ///< episodes whose motion kept every nuPlan comfort bound
  double hardest_braking_p90_mps2 = 0.0;  ///< of the episodes' strongest deceleration (from the motion)
  double lon_jerk_p90_mps3 = 0.0;      ///< of the episodes' largest longitudinal jerk
  std::size_t emergency_brakes = 0;    ///< decisions that braked at the physical limit
  /// Per rule of the safety layer (index: scene::Override), the decisions it changed.
  std::array<std::size_t, scene::kNumOverrides> overrides{};
  std::size_t decisions = 0;
  /// The omniscient avoidability check (sim/avoidability.h): collisions, and episodes that came
  /// closer than the safe distance without colliding, split by its verdict.
  std::size_t collisions_avoidable = 0, collisions_unavoidable = 0;
  std::size_t too_close_avoidable = 0, too_close_unavoidable = 0;
  double planning_mean_ms = 0.0;       ///< mean of the episodes' means
  double planning_p99_ms = 0.0;        ///< 99th percentile of the episodes' 99th percentiles
};

/// One summary per planner, in the order they first appear by episode index.
std::vector<PlannerSummary> summarize(const std::vector<EpisodeRow>& rows);

struct TwinPairing;  // paired.h
/// With `paired`, each line ends in the paired comparison's columns (paired_csv_header).
std::string summary_csv(const std::vector<PlannerSummary>& s, const std::vector<TwinPairing>* paired = nullptr);
/// The table a paper would print, with a note on where a planner falls short.
std::string summary_markdown(const std::vector<PlannerSummary>& s, const std::string& title, std::size_t expected_episodes);

/// Where the differences come from: per planner, time to pass (mean s), regret against the
/// oracle (%, on the scenarios both passed within the group) and collisions, for each number of
/// oncoming vehicles and for each behaviour (a table for each grouping with more than one value;
/// empty when neither has). `all` is summarize(rows): the planners, in its order. Appended to
/// summary.md.
std::string breakdown_markdown(const std::vector<EpisodeRow>& rows, const std::vector<PlannerSummary>& all);

}  // namespace ctp::eval
