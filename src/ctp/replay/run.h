#pragma once
/// Running a replay: every (episode, planner) pair, its row of DIR/episodes.csv, resumable, in
/// parallel and in shards like `ctp sweep` (episode index = replay episode * planners + planner;
/// the seed derives from the replay's seed and the replay episode alone, so every planner meets the
/// same recording), and the summaries (summary.csv, summary.md) recomputed from the rows.

#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "ctp/eval/sweep.h"
#include "ctp/replay/catalogue.h"
#include "ctp/replay/replay_world.h"

namespace ctp::replay {

/// A replay: the catalogue, the agents' mode, the planners and their shared parameters.
struct ReplaySpec {
  const Catalogue* catalogue = nullptr;
  ReplayParams params{};
  AgentMode agents = AgentMode::log;
  std::vector<eval::PlannerSpec> planners;
  eval::Scenario base{};          ///< planner parameters and budget shared by every episode
  std::uint64_t seed = 1;
  std::size_t num_episodes() const { return catalogue->episodes.size() * planners.size(); }
};

/// The planners of the issue by name: ours (CTP paths, ABT), baseline (the baseline path, ABT),
/// gap_acceptance, cautious, oracle (CTP paths, ABT, told every vehicle's exit from the log).
/// Throws InvalidInputError listing the names for an unknown one.
std::vector<eval::PlannerSpec> named_planners(const std::string& comma_separated);

/// One finished episode.
struct ReplayRow {
  std::size_t episode = 0;
  std::size_t replay_episode = 0;
  EpisodeKind episode_kind = EpisodeKind::recorded_turn;  ///< a recorded turn's driver replaced, or the ego inserted
  std::string planner;
  std::string kind;
  bool oracle = false;
  std::uint64_t seed = 0;
  std::string movement;
  std::string file;
  std::optional<std::int64_t> track_id;  ///< the replaced driver's track (nullopt: an inserted ego)
  double start_time_s = 0.0;             ///< the file's clock at the ego's start
  std::string agents;
  double start_speed_mps = 0.0;
  std::optional<double> human_time_to_pass_s;
  ReplayMetrics metrics;
  bool comfortable = true;
  std::string comfort_violation;
  std::size_t decisions = 0;
  double planning_mean_ms = 0.0;
  double planning_max_ms = 0.0;
  int emergency_brakes = 0;
  std::string stop_rule = "none";          ///< the map's rule of the movement's approach (maps::ApproachRule)
  std::optional<bool> human_stopped;       ///< the replaced driver made the stop its rule requires (nullopt: none required)
  double human_stop_s = 0.0;               ///< how long it was stopped at the line
  int vehicles_replaced = 0;  ///< vehicles that took the slot of one still relevant (the planner's capacity)
  int vehicles_not_held = 0;  ///< perceived vehicles the planner did not hold, summed over decisions
};

std::string replay_csv_header();
std::string to_csv(const ReplayRow& r);
/// Throws InvalidInputError "file:line: field: expectation".
ReplayRow parse_replay_row(const std::string& line, const std::string& file, std::size_t line_no);
/// Whether two rows record the same result: every column but the planning times (which differ
/// from run to run even with an iteration budget).
bool same_result(const ReplayRow& a, const ReplayRow& b);

/// What a replay's episodes.csv holds (as eval::EpisodesFile for a sweep's). Each episode once: a
/// row repeating an earlier one's result is counted once; two different results for one episode
/// are refused (InvalidInputError naming the file and both lines).
struct ReplayFile {
  std::vector<ReplayRow> rows;                  ///< in file order, each episode once
  std::map<std::size_t, std::size_t> line_of;   ///< episode -> the line it was read from
  bool cut = false;                             ///< the last line has no newline (an interrupted write): left out
  std::uint64_t complete_bytes = 0;             ///< the file's length up to its last newline
  std::size_t duplicates = 0;                   ///< rows left out as repeats
};
/// `text` read as the replay episodes.csv `path` (named in errors); the header must match.
ReplayFile parse_replay_file(std::string_view text, const std::string& path);
ReplayFile read_replay_file(const std::string& path);
/// The rows of read_replay_file(path); `partial` (when given) says whether the last line was cut.
std::vector<ReplayRow> read_replay_rows(const std::string& path, bool* partial = nullptr);

/// One step of an episode run alone (--episode K): the ego and every present vehicle.
struct ReplayStep {
  double t_s = 0.0;
  double ego_x_m = 0.0, ego_y_m = 0.0, ego_heading_rad = 0.0, ego_s_m = 0.0, ego_v_mps = 0.0;
  double accel_mps2 = 0.0;
  struct Vehicle {
    int id = 0;
    double x_m = 0.0, y_m = 0.0, heading_rad = 0.0, v_mps = 0.0;
    bool perceived = false;
  };
  std::vector<Vehicle> vehicles;
};

/// The seed of replay episode `k` (every planner's episode of it) from the replay's seed.
std::uint64_t episode_seed(std::uint64_t seed, std::size_t k);
/// Row `index` of the replay as far as the episode defines it (index, planner, seed, recording,
/// start): every column but the results. `index` < spec.num_episodes().
ReplayRow episode_identity(const ReplaySpec& spec, std::size_t index);

/// Runs episode `index` (deterministic with an iteration budget); `steps` receives every decision
/// step when given.
ReplayRow run_replay_episode(const ReplaySpec& spec, std::size_t index, std::vector<ReplayStep>* steps = nullptr);

struct ReplayRunOptions {
  std::string out_dir;
  int jobs = 1;
  std::size_t shard = 0, shards = 1;
  std::function<void(std::size_t, std::size_t, double)> progress;
};
struct ReplayRunStats {
  std::size_t total = 0, skipped = 0, ran = 0;
  double seconds = 0.0;
  double episodes_per_minute() const { return seconds > 0 ? 60.0 * static_cast<double>(ran) / seconds : 0.0; }
};
/// Runs (or resumes) into out_dir: replay.json (the resolved replay; a rerun must match it),
/// episodes.csv, unclassified.csv, summary.csv and summary.md.
ReplayRunStats run_replay(const ReplaySpec& spec, const ReplayRunOptions& options);
/// The resolved replay as DIR/replay.json holds it.
std::string replay_fingerprint(const ReplaySpec& spec);
/// Writes summary.csv and summary.md of `dir` from its episodes.csv (and unclassified.csv).
void write_replay_summaries(const std::string& dir, const std::string& title);
/// ctp merge on a replay's shards, read and checked before anything is written (as
/// eval::plan_merge for a sweep's): every shard's replay.json the same text, every row an episode
/// of that replay (index, planner, replay episode, seed), one result per episode (a repeat counted
/// once, another result refused naming both file:line).
struct ReplayMergePlan {
  std::string csv;               ///< the merged episodes.csv
  std::string fingerprint;       ///< the shards' replay.json
  std::string fingerprint_file;  ///< the first shard's replay.json (named in errors)
  std::string unclassified;      ///< a shard's unclassified.csv (the same in every shard)
  std::size_t episodes = 0, expected = 0;
  std::vector<std::string> cut_shards;  ///< shards whose episodes.csv ends in a cut row (left out)
};
ReplayMergePlan plan_replay_merge(const std::vector<std::string>& shard_dirs);
/// Writes the plan into out_dir (locked): replay.json, unclassified.csv, episodes.csv, summaries.
void write_replay_merge(const ReplayMergePlan& plan, const std::string& out_dir);
/// The unclassified tracks as CSV (file, track_id, agent_type, movement, reason).
std::string unclassified_csv(const Catalogue& c);

}  // namespace ctp::replay
