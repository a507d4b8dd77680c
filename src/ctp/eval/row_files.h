#pragma once
/// The layer of row files that ctp sweep and ctp replay share: an output folder holding
/// episodes.csv (one row per episode, each appended whole as it finishes) beside the resolved
/// description of the run that made them (sweep.json, replay.json). It runs the episodes on
/// threads, resumes a folder (its description and every row checked first, a cut last row cut
/// off) and merges shards (every shard of one run, every row an episode of it, one result per
/// episode), under the guarantees of docs/evaluation.md ("What a kill, a full disk or a second run
/// can do"). The row type and the words of the messages are the caller's.

#include <fmt/format.h>

#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

#include "ctp/common/safe_file.h"

namespace ctp::eval {

/// How a kind of run is named in messages.
struct RunWords {
  std::string run;            ///< "sweep", "replay": also its command (ctp sweep) and description file (sweep.json)
  std::string group;          ///< what episode k of P planners runs on, k / P: "scenario", "replay episode"
  std::string differs;        ///< resuming another run: "(planners, budget or parameters differ)"
  std::string merge_differs;  ///< merging shards of another run: "(planners, seed, budget or parameters differ)"
  std::string description_file() const { return run + ".json"; }
};

/// --out, --jobs and --shard of a run; InvalidInputError naming the option.
void check_run_options(const std::string& out_dir, int jobs, std::size_t shard, std::size_t shards);

/// DIR's description `file` against this run's (`mine`), before anything in DIR is touched:
/// whether there is one (an empty one, what a kill left in older versions, counts as none); a
/// different one is refused (InvalidInputError naming the file).
bool check_description(const std::string& mine, const std::filesystem::path& file, const RunWords& w);

/// The episodes whose index is `shard` modulo `shards`, those not in `done` to run.
struct ShardWork {
  std::vector<std::size_t> todo;
  std::size_t total = 0;    ///< episodes in the shard
  std::size_t skipped = 0;  ///< of them already done
};
ShardWork shard_work(std::size_t episodes, std::size_t shard, std::size_t shards, const std::set<std::size_t>& done);

using ProgressFn = std::function<void(std::size_t done, std::size_t total, double seconds)>;
/// Runs `todo` on up to `jobs` threads; each finished episode's row (`row_csv(index)`, without its
/// newline) is appended to `out` in one write, so that a kill leaves at most that row cut. The
/// first exception stops the other threads and is rethrown. Returns the episodes finished.
std::size_t run_rows(const std::vector<std::size_t>& todo, int jobs, AppendFile& out,
                     const std::function<std::string(std::size_t)>& row_csv, const ProgressFn& progress);

/// Opens DIR/episodes.csv for appending, written as `header` first when there is none (never an
/// empty file).
void create_rows_file(const std::filesystem::path& csv, const std::string& header);

/// A cut last row (a kill or a full disk while it was written) cut off by one ftruncate to the last
/// newline (`complete_bytes`; 0: not even the header was finished, the file is the header again):
/// the finished rows are never rewritten, so a kill during the repair leaves every one of them.
void repair_cut_row(const std::filesystem::path& csv, std::uint64_t complete_bytes, const std::string& header);

/// The episodes already in `csv` (`read(path)` returns a file of `rows`, each with an `episode`,
/// and `cut`, `complete_bytes`); `check(file, row)` throws for a row not of this run. A cut last
/// row is then cut off (repair_cut_row).
template <class Read, class Check>
std::set<std::size_t> load_done_rows(const std::filesystem::path& csv, Read read, Check check, const std::string& header) {
  std::set<std::size_t> done;
  std::error_code ec;
  if (!std::filesystem::exists(std::filesystem::symlink_status(csv, ec))) return done;
  refuse_link(csv);
  const auto file = read(csv.string());
  for (const auto& r : file.rows) {
    check(file, r);
    done.insert(r.episode);
  }
  if (file.cut) repair_cut_row(csv, file.complete_bytes, header);
  return done;
}

/// What a shard's description says of its run: size, seed and planners (episode k is planner
/// k mod P on group k / P).
struct ShardDescription {
  std::size_t episodes = 0;
  std::uint64_t seed = 0;
  std::vector<std::string> planners;
};

/// The shards' descriptions: the first one read is the reference, every other must be its text.
struct ShardDescriptions {
  std::string text;  ///< the first one's
  std::string file;  ///< the first one's file (named in errors); empty: none read yet
  std::optional<ShardDescription> first;
  /// Reads and checks `f` (InvalidInputError naming it: damaged, or of another run than the first);
  /// `check`, when given, is called with what it says first (and may throw).
  void add(const std::filesystem::path& f, const RunWords& w, const std::function<void(const ShardDescription&)>& check = {});
};

/// The columns that place a row in its run.
struct RowPlace {
  std::size_t episode = 0;
  std::string_view planner;
  std::size_t group = 0;
  std::uint64_t seed = 0;
};
/// Why a row placed at `r` is not episode r.episode of the run `s` describes (index, planner,
/// group, seed: `seed_of(run seed, group)`); empty when it is.
std::string shard_row_mismatch(const ShardDescription& s, const RowPlace& r, const RunWords& w,
                               std::uint64_t (*seed_of)(std::uint64_t, std::size_t));

/// The rows of several shards by episode, each episode once.
template <class Row>
class MergedRows {
 public:
  /// Takes row `r` read at `at` (a file, or file:line). A row of an episode already taken counts
  /// once when `same(earlier, r)`; otherwise `refuse(r, earlier, earlier_at)` throws.
  template <class Same, class Refuse>
  void add(Row&& r, std::string at, Same same, Refuse refuse) {
    if (const auto it = rows_.find(r.episode); it != rows_.end()) {
      if (!same(it->second, r)) refuse(r, it->second, at_[r.episode]);
      return;
    }
    at_[r.episode] = std::move(at);
    rows_.emplace(r.episode, std::move(r));
  }
  std::size_t size() const { return rows_.size(); }
  /// The merged file: `header`, then every row (`to_csv`) by episode.
  template <class ToCsv>
  std::string csv(const std::string& header, ToCsv to_csv) const {
    std::string out = header + "\n";
    for (const auto& [k, r] : rows_) out += to_csv(r) + "\n";
    return out;
  }

 private:
  std::map<std::size_t, Row> rows_;
  std::map<std::size_t, std::string> at_;  // episode -> where it was taken from
};

}  // namespace ctp::eval
