// Running a replay's episodes into a directory (resume, jobs, shards), its summaries and merging
// its shards: the machinery of eval/runner.cc for replay rows, with its guarantees (every file
// through common/safe_file.h: docs/evaluation.md, "What a kill, a full disk or a second run can do").

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <filesystem>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <thread>

#include "ctp/common/error.h"
#include "ctp/common/safe_file.h"
#include "ctp/common/text_file.h"
#include "ctp/replay/run.h"
#include "ctp/replay/summary.h"

namespace ctp::replay {

namespace fs = std::filesystem;

namespace {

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

/// The episodes already in DIR/episodes.csv, each checked against this replay. A cut last row (a
/// kill or a full disk while it was written) is cut off by one ftruncate to the last newline: the
/// finished rows are never rewritten, so a kill during the repair leaves every one of them.
std::set<std::size_t> load_done(const ReplaySpec& spec, const fs::path& csv) {
  std::set<std::size_t> done;
  std::error_code ec;
  if (!fs::exists(fs::symlink_status(csv, ec))) return done;
  refuse_link(csv);
  const ReplayFile f = read_replay_file(csv.string());
  for (const ReplayRow& r : f.rows) {
    if (const std::string why = row_mismatch(spec, r); !why.empty()) {
      throw InvalidInputError(fmt::format("{}:{}: episode {} ({}) is not from this replay ({}); use another --out", csv.string(),
                                          f.line_of.at(r.episode), r.episode, r.planner, why));
    }
    done.insert(r.episode);
  }
  if (f.cut) {
    if (f.complete_bytes == 0) {
      write_file_atomic(csv, replay_csv_header() + "\n");  // not even the header was finished
    } else {
      truncate_file(csv, f.complete_bytes);
    }
  }
  return done;
}

/// DIR/replay.json: the resolved replay of the episodes in DIR; a rerun must match it to resume
/// (checked before anything in DIR is touched). Returns whether it exists (an empty one counts as
/// none); it is written whole, once the rows were checked.
bool check_fingerprint(const std::string& mine, const fs::path& f) {
  refuse_link(f);
  std::error_code ec;
  if (!fs::exists(f, ec) || (fs::is_regular_file(f, ec) && fs::file_size(f, ec) == 0)) return false;
  if (read_text_file(f, "the replay's description", kMaxJsonBytes) != mine) {
    throw InvalidInputError(f.string() + ": the episodes in this directory come from a different replay (map, tracks, planners, "
                            "budget or parameters differ); use another --out");
  }
  return true;
}

/// Runs `todo` on `jobs` threads, appending each row to `out` as it finishes.
std::size_t run_all(const ReplaySpec& spec, const std::vector<std::size_t>& todo, int jobs, AppendFile& out,
                    const ReplayRunOptions& o) {
  std::atomic<std::size_t> next{0};
  std::mutex mu;
  std::exception_ptr failure;
  std::size_t finished = 0;
  const auto t0 = std::chrono::steady_clock::now();
  auto work = [&] {
    for (;;) {
      {
        std::lock_guard lock(mu);
        if (failure) return;
      }
      const std::size_t k = next.fetch_add(1);
      if (k >= todo.size()) return;
      try {
        const ReplayRow row = run_replay_episode(spec, todo[k]);
        std::lock_guard lock(mu);
        out.append(to_csv(row) + '\n');  // one write: a kill leaves at most this row cut
        ++finished;
        if (o.progress) o.progress(finished, todo.size(), std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      } catch (...) {
        std::lock_guard lock(mu);
        if (!failure) failure = std::current_exception();
        return;
      }
    }
  };
  std::vector<std::thread> threads;
  const std::size_t n = std::min<std::size_t>(static_cast<std::size_t>(jobs), std::max<std::size_t>(todo.size(), 1));
  for (std::size_t j = 0; j < n; ++j) threads.emplace_back(work);
  for (auto& t : threads) t.join();
  if (failure) std::rethrow_exception(failure);
  return finished;
}

}  // namespace

ReplayRunStats run_replay(const ReplaySpec& spec, const ReplayRunOptions& o) {
  if (o.out_dir.empty()) throw InvalidInputError("--out: expected an output directory");
  if (o.jobs < 1 || o.jobs > 256) throw InvalidInputError(fmt::format("--jobs {}: expected 1 to 256", o.jobs));
  if (o.shards < 1 || o.shard >= o.shards) throw InvalidInputError(fmt::format("--shard {}/{}: expected I/N with 0 <= I < N", o.shard, o.shards));
  std::error_code ec;
  fs::create_directories(o.out_dir, ec);
  if (ec || !fs::is_directory(o.out_dir)) throw InvalidInputError("--out " + o.out_dir + ": cannot create the directory");
  const DirLock lock(o.out_dir);  // a second command writing this folder is refused while this one runs
  const fs::path csv = fs::path(o.out_dir) / "episodes.csv";
  const fs::path replay_json = fs::path(o.out_dir) / "replay.json";
  const std::string fingerprint = replay_fingerprint(spec);
  const bool described = check_fingerprint(fingerprint, replay_json);
  const std::set<std::size_t> done = load_done(spec, csv);
  if (!described) write_file_atomic(replay_json, fingerprint);
  write_file_atomic(fs::path(o.out_dir) / "unclassified.csv", unclassified_csv(*spec.catalogue));
  ReplayRunStats st;
  std::vector<std::size_t> todo;
  for (std::size_t i = o.shard; i < spec.num_episodes(); i += o.shards) {
    ++st.total;
    if (done.count(i)) {
      ++st.skipped;
    } else {
      todo.push_back(i);
    }
  }
  if (!fs::exists(csv)) write_file_atomic(csv, replay_csv_header() + "\n");  // never an empty file
  AppendFile out(csv);
  const auto t0 = std::chrono::steady_clock::now();
  st.ran = run_all(spec, todo, o.jobs, out, o);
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

/// What a shard's replay.json says of its replay: size, seed and planners (episode k is planner
/// k mod P on replay episode k / P).
struct ShardReplay {
  std::size_t episodes = 0;
  std::uint64_t seed = 0;
  std::vector<std::string> planners;
};

ShardReplay parse_shard_replay(const std::string& text, const fs::path& file) {
  try {
    const nlohmann::json j = nlohmann::json::parse(text);
    ShardReplay s;
    s.episodes = j.at("episodes").get<std::size_t>();
    s.seed = j.at("seed").get<std::uint64_t>();
    for (const auto& p : j.at("planners")) s.planners.push_back(p.at("name").get<std::string>());
    if (s.planners.empty()) throw std::invalid_argument("no planners");
    return s;
  } catch (const std::exception&) {
    throw InvalidInputError(file.string() + ": expected a replay.json written by ctp replay (JSON with 'episodes', 'seed' and "
                            "'planners'); this shard's description is damaged: run the shard again into a fresh directory");
  }
}

/// Why row `r` is not episode r.episode of the replay `s` describes; empty when it is.
std::string shard_row_mismatch(const ShardReplay& s, const ReplayRow& r) {
  const std::size_t np = s.planners.size();
  if (r.episode >= s.episodes) return fmt::format("the replay has episodes 0 to {}", s.episodes - 1);
  if (r.planner != s.planners[r.episode % np]) return fmt::format("its planner is '{}' in the replay", s.planners[r.episode % np]);
  if (r.replay_episode != r.episode / np) return fmt::format("its replay episode is {} in the replay", r.episode / np);
  if (r.seed != episode_seed(s.seed, r.replay_episode)) return fmt::format("its seed is {} in the replay", episode_seed(s.seed, r.replay_episode));
  return {};
}

/// Reads shard folder `d` into the plan: its replay.json must be the first shard's text; every
/// row must be an episode of that replay, and one already taken must have the same result.
void add_shard(ReplayMergePlan& plan, std::optional<ShardReplay>& replay, std::map<std::size_t, std::string>& where,
               std::map<std::size_t, ReplayRow>& rows, const fs::path& d) {
  const fs::path f = d / "replay.json";
  const fs::path csv = d / "episodes.csv";
  if (!fs::exists(f)) throw InvalidInputError(f.string() + ": no such file (expected a replay shard's output directory)");
  if (!fs::exists(csv)) throw InvalidInputError(csv.string() + ": no such file (expected a replay shard's output directory)");
  std::string text = read_text_file(f, "the shard's replay description", kMaxJsonBytes);
  ShardReplay here = parse_shard_replay(text, f);
  if (!replay) {
    plan.fingerprint = std::move(text);
    plan.fingerprint_file = f.string();
    replay = std::move(here);
  } else if (text != plan.fingerprint) {
    throw InvalidInputError(f.string() + ": this shard comes from a different replay than " + plan.fingerprint_file +
                            " (map, tracks, planners, seed, budget or parameters differ)");
  }
  if (const fs::path u = d / "unclassified.csv"; fs::exists(u)) plan.unclassified = read_text_file(u, "the unclassified tracks", kMaxEpisodesCsvBytes);
  ReplayFile file = read_replay_file(csv.string());
  if (file.cut) plan.cut_shards.push_back(d.string());
  for (ReplayRow& r : file.rows) {
    const std::string at = fmt::format("{}:{}", csv.string(), file.line_of.at(r.episode));
    if (const std::string why = shard_row_mismatch(*replay, r); !why.empty()) {
      throw InvalidInputError(fmt::format("{}: episode {} ({}) is not from the replay of {} ({})", at, r.episode, r.planner, plan.fingerprint_file, why));
    }
    if (const auto it = rows.find(r.episode); it != rows.end()) {
      if (!same_result(it->second, r)) {
        throw InvalidInputError(fmt::format("{}: episode {} has another result here ({}, {}) than on {} ({}, {}); expected one result per "
                                            "episode: merge the shards of one run",
                                            at, r.episode, name_of(r.metrics.outcome), name_of(r.metrics.collision), where[r.episode],
                                            name_of(it->second.metrics.outcome), name_of(it->second.metrics.collision)));
      }
      continue;
    }
    where[r.episode] = at;
    rows.emplace(r.episode, std::move(r));
  }
  plan.expected = replay->episodes;
}

}  // namespace

ReplayMergePlan plan_replay_merge(const std::vector<std::string>& shard_dirs) {
  if (shard_dirs.empty()) throw InvalidInputError("merge: expected at least one shard directory");
  ReplayMergePlan plan;
  std::optional<ShardReplay> replay;
  std::map<std::size_t, std::string> where;  // episode -> file:line it was taken from
  std::map<std::size_t, ReplayRow> rows;
  for (const std::string& d : shard_dirs) add_shard(plan, replay, where, rows, d);
  plan.episodes = rows.size();
  plan.csv = replay_csv_header() + "\n";
  for (const auto& [k, r] : rows) plan.csv += to_csv(r) + "\n";
  return plan;
}

void write_replay_merge(const ReplayMergePlan& plan, const std::string& out_dir) {
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec || !fs::is_directory(out_dir)) throw InvalidInputError("--out " + out_dir + ": cannot create the directory");
  const DirLock lock(out_dir);
  // replay.json first: a kill between the renames leaves a folder whose replay.json describes its rows.
  write_file_atomic(fs::path(out_dir) / "replay.json", plan.fingerprint);
  if (!plan.unclassified.empty()) write_file_atomic(fs::path(out_dir) / "unclassified.csv", plan.unclassified);
  write_file_atomic(fs::path(out_dir) / "episodes.csv", plan.csv);
  write_replay_summaries(out_dir, "merged replay");
}

}  // namespace ctp::replay
