// Running a replay's episodes into a directory (resume, jobs, shards), its summaries and merging
// its shards: the row-file layer of ctp sweep (eval/row_files.h) for replay rows, with its
// guarantees (every file through common/safe_file.h: docs/evaluation.md, "What a kill, a full disk
// or a second run can do").

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <set>

#include "ctp/common/error.h"
#include "ctp/common/safe_file.h"
#include "ctp/common/text_file.h"
#include "ctp/eval/row_files.h"
#include "ctp/replay/run.h"
#include "ctp/replay/summary.h"

namespace ctp::replay {

namespace fs = std::filesystem;

namespace {

const eval::RunWords kReplayWords{"replay", "replay episode", "(map, tracks, planners, budget or parameters differ)",
                                  "(map, tracks, planners, seed, budget or parameters differ)"};

/// Why row `r` is not episode r.episode of `spec` (index, planner, seed, recording, start); empty
/// when it is.
std::string row_mismatch(const ReplaySpec& spec, const ReplayRow& r) {
  if (r.episode >= spec.num_episodes()) return fmt::format("the replay has episodes 0 to {}", spec.num_episodes() - 1);
  ReplayRow expected = episode_identity(spec, r.episode);
  if (expected.planner != r.planner) return fmt::format("its planner is '{}' in the replay", expected.planner);
  expected.metrics = r.metrics;
  expected.comfortable = r.comfortable;
  expected.comfort_violation = r.comfort_violation;
  expected.decisions = r.decisions;
  expected.planning_mean_ms = r.planning_mean_ms;
  expected.planning_max_ms = r.planning_max_ms;
  expected.emergency_brakes = r.emergency_brakes;
  expected.vehicles_replaced = r.vehicles_replaced;
  expected.vehicles_not_held = r.vehicles_not_held;
  if (to_csv(expected) != to_csv(r)) return "its seed, recording, track, movement or start differs";
  return {};
}

/// The episodes already in DIR/episodes.csv, each checked against this replay
/// (eval::load_done_rows: a cut last row is cut off, the finished rows never rewritten).
std::set<std::size_t> load_done(const ReplaySpec& spec, const fs::path& csv) {
  const auto check = [&](const ReplayFile& f, const ReplayRow& r) {
    if (const std::string why = row_mismatch(spec, r); !why.empty()) {
      throw InvalidInputError(fmt::format("{}:{}: episode {} ({}) is not from this replay ({}); use another --out", csv.string(),
                                          f.line_of.at(r.episode), r.episode, r.planner, why));
    }
  };
  return eval::load_done_rows(csv, read_replay_file, check, replay_csv_header());
}

}  // namespace

ReplayRunStats run_replay(const ReplaySpec& spec, const ReplayRunOptions& o) {
  eval::check_run_options(o.out_dir, o.jobs, o.shard, o.shards);
  make_output_dir(o.out_dir);
  const DirLock lock(o.out_dir);  // a second command writing this folder is refused while this one runs
  const fs::path csv = fs::path(o.out_dir) / "episodes.csv";
  // DIR/replay.json: the resolved replay of the episodes in DIR; a rerun must match it to resume
  // (checked before anything in DIR is touched); written whole, once the rows were checked.
  const fs::path replay_json = fs::path(o.out_dir) / kReplayWords.description_file();
  const std::string fingerprint = replay_fingerprint(spec);
  const bool described = eval::check_description(fingerprint, replay_json, kReplayWords);
  const std::set<std::size_t> done = load_done(spec, csv);
  if (!described) write_file_atomic(replay_json, fingerprint);
  write_file_atomic(fs::path(o.out_dir) / "unclassified.csv", unclassified_csv(*spec.catalogue));
  const eval::ShardWork work = eval::shard_work(spec.num_episodes(), o.shard, o.shards, done);
  ReplayRunStats st;
  st.total = work.total;
  st.skipped = work.skipped;
  eval::create_rows_file(csv, replay_csv_header());
  AppendFile out(csv);
  const auto t0 = std::chrono::steady_clock::now();
  st.ran = eval::run_rows(work.todo, o.jobs, out, [&](std::size_t i) { return to_csv(run_replay_episode(spec, i)); }, o.progress);
  out.close();
  st.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const std::string title = "replay " + fs::path(spec.catalogue->map.file).filename().string() + ", agents " + std::string(name_of(spec.agents)) +
                            (o.shards > 1 ? fmt::format(" (shard {}/{})", o.shard, o.shards) : "");
  write_replay_summaries(o.out_dir, title);
  return st;
}

void write_replay_summaries(const std::string& dir, const std::string& title) {
  const std::vector<ReplayRow> rows = read_replay_rows((fs::path(dir) / "episodes.csv").string());
  std::size_t unclassified = 0;
  if (const fs::path u = fs::path(dir) / "unclassified.csv"; fs::exists(u)) {
    const std::string text = read_text_file(u, "the unclassified tracks", kMaxEpisodesCsvBytes);
    unclassified = static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
    unclassified = unclassified > 0 ? unclassified - 1 : 0;
  }
  const std::vector<ReplaySummary> s = summarize_replay(rows);
  write_file_atomic(fs::path(dir) / "summary.csv", replay_summary_csv(s));
  write_file_atomic(fs::path(dir) / "summary.md", replay_summary_markdown(s, rows, title, unclassified));
}

namespace {

/// Reads shard folder `d` into the plan: its replay.json must be the first shard's text; every
/// row must be an episode of that replay, and one already taken must have the same result.
void add_shard(ReplayMergePlan& plan, eval::ShardDescriptions& replays, eval::MergedRows<ReplayRow>& rows, const fs::path& d) {
  const fs::path f = d / kReplayWords.description_file();
  const fs::path csv = d / "episodes.csv";
  if (!fs::exists(f)) throw InvalidInputError(f.string() + ": no such file (expected a replay shard's output directory)");
  if (!fs::exists(csv)) throw InvalidInputError(csv.string() + ": no such file (expected a replay shard's output directory)");
  replays.add(f, kReplayWords);
  if (const fs::path u = d / "unclassified.csv"; fs::exists(u)) plan.unclassified = read_text_file(u, "the unclassified tracks", kMaxEpisodesCsvBytes);
  ReplayFile file = read_replay_file(csv.string());
  if (file.cut) plan.cut_shards.push_back(d.string());
  for (ReplayRow& r : file.rows) {
    const std::string at = fmt::format("{}:{}", csv.string(), file.line_of.at(r.episode));
    if (const std::string why = eval::shard_row_mismatch(*replays.first, {r.episode, r.planner, r.replay_episode, r.seed}, kReplayWords, episode_seed);
        !why.empty()) {
      throw InvalidInputError(fmt::format("{}: episode {} ({}) is not from the replay of {} ({})", at, r.episode, r.planner, replays.file, why));
    }
    const auto refuse = [&](const ReplayRow& x, const ReplayRow& earlier, const std::string& earlier_at) {
      throw InvalidInputError(fmt::format("{}: episode {} has another result here ({}, {}) than on {} ({}, {}); expected one result per "
                                          "episode: merge the shards of one run",
                                          at, x.episode, name_of(x.metrics.outcome), name_of(x.metrics.collision), earlier_at,
                                          name_of(earlier.metrics.outcome), name_of(earlier.metrics.collision)));
    };
    rows.add(std::move(r), at, [](const ReplayRow& a, const ReplayRow& b) { return same_result(a, b); }, refuse);
  }
  plan.expected = replays.first->episodes;
}

}  // namespace

ReplayMergePlan plan_replay_merge(const std::vector<std::string>& shard_dirs) {
  if (shard_dirs.empty()) throw InvalidInputError("merge: expected at least one shard directory");
  ReplayMergePlan plan;
  eval::ShardDescriptions replays;
  eval::MergedRows<ReplayRow> rows;
  for (const std::string& d : shard_dirs) add_shard(plan, replays, rows, d);
  plan.fingerprint = replays.text;
  plan.fingerprint_file = replays.file;
  plan.episodes = rows.size();
  plan.csv = rows.csv(replay_csv_header(), [](const ReplayRow& r) { return to_csv(r); });
  return plan;
}

void write_replay_merge(const ReplayMergePlan& plan, const std::string& out_dir) {
  make_output_dir(out_dir);
  const DirLock lock(out_dir);
  // replay.json first: a kill between the renames leaves a folder whose replay.json describes its rows.
  write_file_atomic(fs::path(out_dir) / "replay.json", plan.fingerprint);
  if (!plan.unclassified.empty()) write_file_atomic(fs::path(out_dir) / "unclassified.csv", plan.unclassified);
  write_file_atomic(fs::path(out_dir) / "episodes.csv", plan.csv);
  write_replay_summaries(out_dir, "merged replay");
}

}  // namespace ctp::replay
