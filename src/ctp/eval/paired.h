#pragma once
/// The paired comparison of a sweep (or a replay): each POMDP planner against its baseline-path
/// twin (the same planner with `paths: baseline`, the single quarter circle of the road geometry),
/// scenario by scenario. Every planner of a sweep meets the same world in scenario k (sweep.h), so
/// the difference of their times to pass in scenario k is free of the scenario's own spread.
/// Appended to summary.md and summary.csv; the figure is figures::write_paired_figure.

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "ctp/eval/results.h"
#include "ctp/eval/summary.h"

namespace ctp::eval {

/// A planner and its baseline-path twin, by their names in the rows, and the twin's `paths`
/// (one of kTwinPaths).
struct Twin {
  std::string ours;
  std::string baseline;
  std::string paths;
};

/// The single-path families a planner may have a twin in, in the order summary.md and summary.csv
/// list them: the road-geometry baseline, then the paper's stop-line one.
inline constexpr std::array<const char*, 2> kTwinPaths = {"baseline", "stop_line"};
/// What begins the names of a twin family's summary.csv columns and figures: `paired_` for the
/// road-geometry baseline, `stop_line_paired_` for the stop-line one.
std::string twin_prefix(const std::string& paths);

/// Twins from a sweep's resolved description (DIR/sweep.json, sweep_fingerprint): each POMDP
/// planner with `paths: ctp` with the POMDP planner whose first episode is the same but for its
/// name and `planner.paths: baseline`, then likewise with `paths: stop_line` (the paper's
/// baseline, waiting at its stop line); one twin per such planner found. Throws
/// InvalidInputError naming `where` when the text is not such a description.
std::vector<Twin> twins_from_fingerprint(const std::string& sweep_json, const std::string& where);
/// twins_from_fingerprint of DIR/sweep.json; none when the file does not exist.
std::vector<Twin> twins_in(const std::string& dir);

/// Ties: differences within this many seconds count for neither (the simulator steps 0.05 s, a
/// decision 0.5 s).
inline constexpr double kTie_s = 0.1;

/// One scenario both planners ran: what it was and how each did.
struct PairedScenario {
  std::size_t scenario = 0;
  int oncoming = 0;
  std::string intention;  ///< the first oncoming vehicle's
  double speed_mps = 0.0;
  double gap_m = 0.0;
  std::string intersection;
  std::optional<double> ours_ttp_s, baseline_ttp_s;  ///< set when it reached the goal
  bool ours_collided = false, baseline_collided = false;
  /// ours minus the baseline's time to pass; set when both reached the goal.
  std::optional<double> diff_s() const;
};

/// The scenarios both planners of `t` ran, by scenario index.
std::vector<PairedScenario> pair_rows(const std::vector<EpisodeRow>& rows, const Twin& t);

struct PairedComparison {
  Twin twin;
  std::size_t scenarios = 0;  ///< scenarios both ran
  std::size_t pairs = 0;      ///< of which both reached the goal: the differences
  double diff_mean_s = 0.0;   ///< mean of ours minus the baseline's time to pass
  Interval diff_ci;           ///< 95% percentile bootstrap interval of that mean (kBootstrapResamples)
  std::size_t ours_wins = 0, ties = 0, baseline_wins = 0;  ///< |d| <= kTie_s is a tie
  std::size_t ours_collisions = 0, baseline_collisions = 0;
  std::size_t ours_only_failed = 0, baseline_only_failed = 0;  ///< the other reached the goal
  /// Share of the pairs where ours is no more than kTie_s slower.
  double not_slower_rate() const { return pairs ? static_cast<double>(ours_wins + ties) / static_cast<double>(pairs) : 0.0; }
};

inline constexpr int kBootstrapResamples = 2000;

/// The 95% percentile bootstrap interval of the mean of `d` (resampled with a fixed seed, so the
/// same differences give the same interval); {0, 0} when empty.
Interval bootstrap_mean_ci(const std::vector<double>& d, int resamples = kBootstrapResamples);

PairedComparison compare_paired(const std::vector<PairedScenario>& scenarios, const Twin& t);

/// One twin's paired scenarios and their comparison, computed once for summary.md and summary.csv.
struct TwinPairing {
  std::vector<PairedScenario> scenarios;  ///< pair_rows(rows, all.twin)
  PairedComparison all;                   ///< compare_paired(scenarios, twin)
};
/// The pairing of each twin, in the twins' order.
std::vector<TwinPairing> pair_twins(const std::vector<EpisodeRow>& rows, const std::vector<Twin>& twins);

/// The scenarios where the ego must wait for a straight-going vehicle: the first vehicle goes
/// straight and the baseline path passed at least 1 s after the quickest baseline pass of the
/// same intersection in `scenarios` (the free run's time, when some scenario lets the ego go
/// first).
std::vector<PairedScenario> waiting_for_straight(const std::vector<PairedScenario>& scenarios);

/// summary.md's section: per twin the comparison, the waiting-for-straight subset and, for each
/// of number of vehicles, first intention, speed and gap with more than one value, where each
/// wins. Empty without twins.
std::string paired_markdown(const std::vector<TwinPairing>& pairings);

/// The columns summary.csv appends per planner: a group per family of kTwinPaths (`paired_*` for
/// the `paths: baseline` twin, `stop_line_paired_*` for the `paths: stop_line` one), empty cells
/// where the planner has no twin of that family.
std::string paired_csv_header();
std::string paired_csv_cells(const std::string& planner, const std::vector<TwinPairing>& pairings);

}  // namespace ctp::eval
