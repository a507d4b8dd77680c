#pragma once
/// A replay's summaries, recomputed from its rows: per planner, movement (and over all movements)
/// and episode kind (recorded turns, inserted egos, and both where both are present), with the
/// recorded human drivers as a reference row of the recorded turns. The paired comparisons with the
/// human use the recorded turns alone (an inserted ego has no human to compare with).

#include <optional>
#include <string>
#include <vector>

#include "ctp/replay/run.h"

namespace ctp::replay {

struct ReplaySummary {
  std::string planner;            ///< "human": the recorded drivers the ego replaced
  std::string movement;           ///< "all" or a movement
  std::string episode_kind;       ///< "all", "recorded_turn" or "inserted" (EpisodeKind)
  std::size_t episodes = 0;
  std::size_t goals = 0, at_fault = 0, not_at_fault = 0, timeouts = 0, too_close = 0;
  std::optional<double> time_to_pass_median_s;
  /// Paired with the human over the episodes where both passed: the median of (ours - human), and
  /// a 95 % bootstrap interval of that median.
  std::size_t pairs = 0;
  std::optional<double> vs_human_median_s, vs_human_lo_s, vs_human_hi_s;
  /// Paired with the oracle: the median of ours / oracle - 1 over episodes where both passed.
  std::optional<double> vs_oracle_median;
  double comfortable_share = 0.0;
  double drivable_share = 0.0;    ///< episodes whose footprint never left the map's lanes
  double planning_max_ms = 0.0;
  /// The map's stops: episodes whose approach requires a full stop at the line, those where the
  /// driver (the planner's ego, or the recorded human) made it, and the median time stopped there.
  std::size_t stop_required = 0, stopped = 0;
  std::optional<double> stop_median_s;
  /// Paired with the human as above, over the episodes where the recorded driver made the stop
  /// its approach requires (the comparison in which both obeyed the rule).
  std::size_t stopped_pairs = 0;
  std::optional<double> vs_stopped_human_median_s;
};

std::vector<ReplaySummary> summarize_replay(const std::vector<ReplayRow>& rows);
std::string replay_summary_csv(const std::vector<ReplaySummary>& s);
std::string replay_summary_markdown(const std::vector<ReplaySummary>& s, const std::vector<ReplayRow>& rows, const std::string& title,
                                    std::size_t unclassified);

}  // namespace ctp::replay
