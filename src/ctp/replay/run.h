#pragma once
/// Running a replay: every (episode, planner) pair, its row of DIR/episodes.csv, resumable, in
/// parallel and in shards like `ctp sweep` (episode index = replay episode * planners + planner;
/// the seed derives from the replay's seed and the replay episode alone, so every planner meets the
/// same recording), and the summaries (summary.csv, summary.md) recomputed from the rows.

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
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
  std::string planner;
  std::string kind;
  bool oracle = false;
  std::uint64_t seed = 0;
  std::string movement;
  std::string file;
  std::int64_t track_id = 0;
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
  int vehicles_replaced = 0;  ///< vehicles that took the slot of one still relevant (the planner's capacity)
  int vehicles_not_held = 0;  ///< perceived vehicles the planner did not hold, summed over decisions
};

std::string replay_csv_header();
std::string to_csv(const ReplayRow& r);
/// Throws InvalidInputError "file:line: field: expectation".
ReplayRow parse_replay_row(const std::string& line, const std::string& file, std::size_t line_no);
/// A last line without its newline (a cut write) is left out and reported through `partial`.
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
/// Joins the episodes.csv of replay shard directories (ctp merge on a replay's shards).
std::size_t merge_replay_shards(const std::vector<std::string>& shard_dirs, const std::string& out_dir);
/// The unclassified tracks as CSV (file, track_id, agent_type, movement, reason).
std::string unclassified_csv(const Catalogue& c);

}  // namespace ctp::replay
