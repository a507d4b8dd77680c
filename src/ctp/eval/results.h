#pragma once
/// One finished episode as a row of DIR/episodes.csv, and reading such files back (resume, merge,
/// summaries). The CSV is the record: summaries are always recomputed from it. The columns are
/// declared once (results.cc), for writing and reading alike.

#include <cstdint>
#include <map>
#include <string_view>
#include <optional>
#include <string>
#include <vector>

#include "ctp/eval/sweep.h"

namespace ctp::eval {

/// The comma-separated cells of a CSV row (its names and numbers hold no comma; a \r is dropped).
std::vector<std::string> split_csv_row(const std::string& line);

struct EpisodeRow {
  // What the episode was.
  std::size_t episode = 0;
  std::size_t scenario = 0;
  std::string planner;
  std::string kind;          ///< pomdp, gap_acceptance, cautious
  bool oracle = false;
  std::uint64_t seed = 0;
  std::string intersection;
  int oncoming = 0;
  std::string intention;     ///< the first oncoming vehicle's (true, initial)
  double speed_mps = 0.0;    ///< oncoming cruise speed
  double gap_m = 0.0;        ///< first vehicle's start distance before its stop line
  std::string behaviour;
  // What happened (the simulator's own record of the episode).
  sim::EpisodeMetrics metrics;
};

std::string episodes_csv_header();
std::string to_csv(const EpisodeRow& r);
/// Throws InvalidInputError "file:line: field: expectation" on a malformed row.
EpisodeRow parse_episode_row(const std::string& line, const std::string& file, std::size_t line_no);

/// Whether two rows record the same result: every column but the planning times (which differ
/// from run to run even with an iteration budget).
bool same_result(const EpisodeRow& a, const EpisodeRow& b);

/// What an episodes.csv holds. Each episode once: a row that repeats an earlier one's result (a
/// copy, or two runs on one folder) is counted once; two different results for one episode are
/// refused (InvalidInputError naming the file and both lines).
struct EpisodesFile {
  std::vector<EpisodeRow> rows;                 ///< in file order, each episode once
  std::vector<std::size_t> lines;               ///< the line of each row in the file (1: the header)
  std::map<std::size_t, std::size_t> index_of;  ///< episode -> its index in rows
  bool cut = false;                             ///< the last line has no newline (an interrupted write): left out
  std::uint64_t complete_bytes = 0;             ///< the file's length up to its last newline
  std::size_t duplicates = 0;                   ///< rows left out as repeats
};
/// `text` read as the episodes.csv `path` (named in errors); the header must match.
EpisodesFile parse_episodes(std::string_view text, const std::string& path);
EpisodesFile read_episodes_file(const std::string& path);

/// The rows of read_episodes_file(path); `partial` (when given) says whether the last line was cut.
std::vector<EpisodeRow> read_episodes(const std::string& path, bool* partial = nullptr);

/// Runs episode `index` of the sweep (deterministic with an iteration budget) and records it.
EpisodeRow run_sweep_episode(const SweepSpec& sweep, std::size_t index);

/// An episode run alone with everything it produced: the resolved episode (its scenario), the
/// simulator's full record (every decision step) and its row.
struct SweepEpisodeRun {
  EpisodeSpec spec;
  sim::EpisodeResult result;
  EpisodeRow row;
};
SweepEpisodeRun run_sweep_episode_traced(const SweepSpec& sweep, std::size_t index);
EpisodeRow make_row(const EpisodeSpec& e, const PlannerSpec& p, const sim::EpisodeResult& r);

}  // namespace ctp::eval
