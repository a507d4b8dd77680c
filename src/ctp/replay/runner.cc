// Running a replay's episodes into a directory (resume, jobs, shards), its summaries and merging
// its shards: the machinery of eval/runner.cc for replay rows.

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <thread>

#include "ctp/common/error.h"
#include "ctp/common/text_file.h"
#include "ctp/replay/run.h"
#include "ctp/replay/summary.h"

namespace ctp::replay {

namespace fs = std::filesystem;

namespace {

/// Writes `text` to a temporary file beside `path`, then renames it into place.
void write_whole(const fs::path& path, const std::string& text) {
  const fs::path tmp = path.string() + ".tmp";
  {
    std::ofstream f(tmp, std::ios::trunc | std::ios::binary);
    f << text;
    f.flush();
    if (!f) throw cannot_write(tmp);
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) throw cannot_write(path);
}

std::set<std::size_t> load_done(const ReplaySpec& spec, const fs::path& csv) {
  std::set<std::size_t> done;
  if (!fs::exists(csv)) return done;
  bool partial = false;
  const std::vector<ReplayRow> rows = read_replay_rows(csv.string(), &partial);
  if (partial) {
    std::string text = replay_csv_header() + "\n";
    for (const ReplayRow& r : rows) text += to_csv(r) + "\n";
    write_whole(csv, text);
  }
  for (const ReplayRow& r : rows) {
    if (r.episode >= spec.num_episodes() || spec.planners[r.episode % spec.planners.size()].name != r.planner) {
      throw InvalidInputError(fmt::format("{}: episode {} ({}) is not from this replay; use another --out", csv.string(), r.episode, r.planner));
    }
    done.insert(r.episode);
  }
  return done;
}

void check_fingerprint(const ReplaySpec& spec, const fs::path& dir) {
  const fs::path f = dir / "replay.json";
  const std::string mine = replay_fingerprint(spec);
  if (fs::exists(f)) {
    if (read_text_file(f, "the replay's description", kMaxJsonBytes) != mine) {
      throw InvalidInputError(f.string() + ": the episodes in this directory come from a different replay (map, tracks, planners, "
                              "budget or parameters differ); use another --out");
    }
    return;
  }
  write_whole(f, mine);
}

/// Runs `todo` on `jobs` threads, appending each row to `out` as it finishes.
std::size_t run_all(const ReplaySpec& spec, const std::vector<std::size_t>& todo, int jobs, std::ofstream& out,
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
        out << to_csv(row) << '\n' << std::flush;
        if (!out) throw cannot_write(o.out_dir + "/episodes.csv");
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
  const fs::path csv = fs::path(o.out_dir) / "episodes.csv";
  const std::set<std::size_t> done = load_done(spec, csv);
  check_fingerprint(spec, o.out_dir);
  write_whole(fs::path(o.out_dir) / "unclassified.csv", unclassified_csv(*spec.catalogue));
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
  const bool fresh = !fs::exists(csv);
  std::ofstream out(csv, std::ios::app);
  if (!out) throw cannot_write(csv);
  if (fresh) out << replay_csv_header() << '\n' << std::flush;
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
  write_whole(fs::path(dir) / "summary.csv", replay_summary_csv(s));
  write_whole(fs::path(dir) / "summary.md", replay_summary_markdown(s, rows, title, unclassified));
}

std::size_t merge_replay_shards(const std::vector<std::string>& shard_dirs, const std::string& out_dir) {
  std::map<std::size_t, ReplayRow> rows;
  std::string fingerprint, unclassified;
  for (const std::string& d : shard_dirs) {
    const fs::path f = fs::path(d) / "replay.json";
    if (!fs::exists(f)) throw InvalidInputError(f.string() + ": no such file (expected a replay shard's output directory)");
    const std::string text = read_text_file(f, "the shard's replay description", kMaxJsonBytes);
    if (fingerprint.empty()) {
      fingerprint = text;
    } else if (text != fingerprint) {
      throw InvalidInputError(f.string() + ": this shard comes from a different replay than " + shard_dirs.front());
    }
    if (const fs::path u = fs::path(d) / "unclassified.csv"; fs::exists(u)) unclassified = read_text_file(u, "the unclassified tracks", kMaxEpisodesCsvBytes);
    for (ReplayRow& r : read_replay_rows((fs::path(d) / "episodes.csv").string())) rows.emplace(r.episode, std::move(r));
  }
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec || !fs::is_directory(out_dir)) throw InvalidInputError("--out " + out_dir + ": cannot create the directory");
  std::string text = replay_csv_header() + "\n";
  for (const auto& [k, r] : rows) text += to_csv(r) + "\n";
  write_whole(fs::path(out_dir) / "episodes.csv", text);
  write_whole(fs::path(out_dir) / "replay.json", fingerprint);
  if (!unclassified.empty()) write_whole(fs::path(out_dir) / "unclassified.csv", unclassified);
  write_replay_summaries(out_dir, "merged replay");
  return rows.size();
}

}  // namespace ctp::replay
