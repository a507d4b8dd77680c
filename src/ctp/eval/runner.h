#pragma once
/// Running a sweep: episodes in parallel on std::threads, each appended (and flushed) to
/// DIR/episodes.csv as it finishes; a rerun skips the episodes already there; a shard I/N runs the
/// episodes whose index is I modulo N. Then DIR/summary.csv, summary.md and the figures are
/// recomputed from episodes.csv.

#include <functional>
#include <string>

#include "ctp/eval/results.h"
#include "ctp/eval/summary.h"

namespace ctp::eval {

struct RunOptions {
  std::string out_dir;
  int jobs = 1;
  std::size_t shard = 0;
  std::size_t shards = 1;
  /// Called (under a lock) after every finished episode: done, total to run this time, seconds so far.
  std::function<void(std::size_t, std::size_t, double)> progress;
  /// Stop after this many new episodes (0: all); for tests of resumption.
  std::size_t max_new = 0;
  void validate() const;
};

struct RunStats {
  std::size_t total = 0;      ///< episodes in this shard
  std::size_t skipped = 0;    ///< already in episodes.csv
  std::size_t ran = 0;
  double seconds = 0.0;
  double episodes_per_minute() const { return seconds > 0 ? 60.0 * static_cast<double>(ran) / seconds : 0.0; }
};

/// Runs (or resumes) the sweep into options.out_dir and writes the summaries; the folder is locked
/// (DirLock) meanwhile. Throws InvalidInputError when the directory holds episodes of a different
/// sweep (every row is checked against this sweep: index, planner, scenario, seed, scenario
/// parameters) or two different results for one episode; a cut last row is cut off, never a
/// finished one. A write that fails (a full disk) throws WriteError naming the file.
RunStats run_sweep(const SweepSpec& sweep, const RunOptions& options);

/// Writes summary.csv and summary.md of `dir` from its episodes.csv; returns the summaries (the
/// figures are figures::write_sweep_figures).
std::vector<PlannerSummary> write_summaries(const std::string& dir, const std::string& title, std::size_t expected);

struct MergeStats {
  std::size_t episodes = 0;  ///< distinct episodes merged
  std::size_t expected = 0;  ///< the sweep's size
  /// Shards whose episodes.csv ended in a cut line (a run stopped while writing it): that
  /// episode is not in the merge; running the shard again completes it.
  std::vector<std::string> cut_shards;
};

/// A merge read and checked, not yet written: its stats, the merged episodes.csv and the shards'
/// sweep.json (the first one's text and file; empty when no shard has one).
struct MergePlan {
  MergeStats stats;
  std::string csv;
  std::string fingerprint;
  std::string fingerprint_file;
};

/// Reads the shards' episodes.csv and sweep.json and checks them against `sweep` (the sweep the
/// shards ran, read from `sweep_file`, which errors name): every shard's sweep.json of that sweep
/// (its size, seed and planners) and all of them the same text; every row episode r.episode of
/// the sweep, by the check a resume makes (index in range, planner, scenario, seed and the
/// scenario's own columns: intersection, vehicles, intention, speed, gap, behaviour); one result
/// per episode (a row repeated across shards counts once; two different results are refused,
/// naming both files). Throws InvalidInputError naming the file, its line and the episode; writes
/// nothing.
MergePlan plan_merge(const SweepSpec& sweep, const std::string& sweep_file, const std::vector<std::string>& shard_dirs);

/// Writes the plan into out_dir (locked while it is written; sweep.json, episodes.csv sorted by
/// episode, the summaries; each file replaced whole).
void write_merge(const MergePlan& plan, const std::string& out_dir);

/// plan_merge, then write_merge.
MergeStats merge_shards(const SweepSpec& sweep, const std::string& sweep_file, const std::vector<std::string>& shard_dirs,
                        const std::string& out_dir);

/// The resolved sweep (planners, parameters, budget, seed, size) as written to DIR/sweep.json.
std::string sweep_fingerprint(const SweepSpec& sweep);

/// A text progress bar: "[#####.....] 120/400 episodes  5.2/s  ETA 0:53".
std::string progress_line(std::size_t done, std::size_t total, double seconds, int width = 30);

}  // namespace ctp::eval
