#include "ctp/eval/runner.h"

#include <fmt/format.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <thread>

#include "ctp/common/error.h"
#include "ctp/common/text_file.h"
#include "ctp/common/params_json.h"
#include "ctp/eval/scenario.h"
#include "ctp/pomdp/arena_allocator.h"

namespace ctp::eval {

namespace fs = std::filesystem;

void RunOptions::validate() const {
  if (out_dir.empty()) throw InvalidInputError("--out: expected an output directory");
  if (jobs < 1 || jobs > 256) throw InvalidInputError("--jobs " + std::to_string(jobs) + ": expected 1 to 256");
  if (shards < 1 || shard >= shards) {
    throw InvalidInputError(fmt::format("--shard {}/{}: expected I/N with 0 <= I < N", shard, shards));
  }
}

std::string progress_line(std::size_t done, std::size_t total, double seconds, int width) {
  const double f = total ? static_cast<double>(done) / static_cast<double>(total) : 1.0;
  const int fill = static_cast<int>(f * width);
  std::string bar(static_cast<std::size_t>(fill), '#');
  bar += std::string(static_cast<std::size_t>(width - fill), '.');
  const double rate = seconds > 0 ? static_cast<double>(done) / seconds : 0.0;
  std::string eta = "--:--";
  if (rate > 0) {
    const auto left = static_cast<long>(static_cast<double>(total - done) / rate + 0.5);
    eta = fmt::format("{}:{:02d}:{:02d}", left / 3600, (left / 60) % 60, left % 60);
  }
  return fmt::format("[{}] {}/{} episodes  {:.1f}/s  ETA {}", bar, done, total, rate, eta);
}

namespace {

/// Existing rows of DIR/episodes.csv; repairs an interrupted last line; checks they belong to this sweep.
std::set<std::size_t> load_done(const SweepSpec& sweep, const fs::path& csv) {
  std::set<std::size_t> done;
  if (!fs::exists(csv)) return done;
  bool partial = false;
  const std::vector<EpisodeRow> rows = read_episodes(csv.string(), &partial);
  if (partial) {  // rewrite without the cut line so that appends start on a fresh line
    std::ofstream out(csv, std::ios::trunc);
    out << episodes_csv_header() << '\n';
    for (const EpisodeRow& r : rows) out << to_csv(r) << '\n';
  }
  for (const EpisodeRow& r : rows) {
    if (r.episode >= sweep.num_episodes() || sweep.planners[r.episode % sweep.planners.size()].name != r.planner ||
        scenario_seed(sweep.seed, r.scenario) != r.seed) {
      throw InvalidInputError(fmt::format("{}: episode {} ({}, seed {}) is not from this sweep; use another --out",
                                          csv.string(), r.episode, r.planner, r.seed));
    }
    done.insert(r.episode);
  }
  return done;
}

}  // namespace

std::string sweep_fingerprint(const SweepSpec& sweep) {
  nlohmann::json j;
  j["name"] = sweep.name;
  j["seed"] = sweep.seed;
  j["episodes"] = sweep.num_episodes();
  // With a time budget the results depend on the arenas' pages (docs/solvers.md, "Page size"):
  // a rerun or a shard on the other kind is another sweep. Iteration budgets do not.
  if (sweep.base.budget.time_ms > 0.0) {
    j["arena_pages"] = pomdp::to_string(pomdp::BlockCache::instance().pages());
  }
  j["planners"] = nlohmann::json::array();
  for (std::size_t p = 0; p < sweep.planners.size(); ++p) {
    const PlannerSpec& ps = sweep.planners[p];
    j["planners"].push_back({{"name", ps.name}, {"kind", std::string(to_string(ps.kind))},
                             {"rule", params::params_json(ps.rule)},
                             {"first_episode", to_json(make_episode(sweep, p).scenario_def)}});
  }
  return j.dump(1) + "\n";
}

namespace {

/// DIR/sweep.json: the resolved sweep of the episodes in DIR; a rerun must match it to resume.
void check_fingerprint(const SweepSpec& sweep, const fs::path& dir) {
  const fs::path f = dir / "sweep.json";
  const std::string mine = sweep_fingerprint(sweep);
  if (fs::exists(f)) {
    if (read_text_file(f, "the sweep's description", kMaxJsonBytes) != mine) {
      throw InvalidInputError(f.string() + ": the episodes in this directory come from a different sweep (planners, "
                              "budget or parameters differ); use another --out");
    }
    return;
  }
  std::ofstream out(f);
  out << mine;
  if (!out) throw cannot_write(f);
}

}  // namespace

RunStats run_sweep(const SweepSpec& sweep, const RunOptions& o) {
  o.validate();
  std::error_code ec;
  fs::create_directories(o.out_dir, ec);
  if (ec || !fs::is_directory(o.out_dir)) throw InvalidInputError("--out " + o.out_dir + ": cannot create the directory");
  const fs::path csv = fs::path(o.out_dir) / "episodes.csv";
  const std::set<std::size_t> done = load_done(sweep, csv);
  check_fingerprint(sweep, o.out_dir);
  std::vector<std::size_t> todo;
  RunStats st;
  for (std::size_t i = o.shard; i < sweep.num_episodes(); i += o.shards) {
    ++st.total;
    if (done.count(i)) {
      ++st.skipped;
    } else {
      todo.push_back(i);
    }
  }
  if (o.max_new > 0 && todo.size() > o.max_new) todo.resize(o.max_new);
  const bool fresh = !fs::exists(csv);
  std::ofstream out(csv, std::ios::app);
  if (!out) throw cannot_write(csv);
  if (fresh) out << episodes_csv_header() << '\n' << std::flush;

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
        const EpisodeRow row = run_sweep_episode(sweep, todo[k]);
        std::lock_guard lock(mu);
        out << to_csv(row) << '\n' << std::flush;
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
  const auto n = static_cast<std::size_t>(std::min<std::size_t>(static_cast<std::size_t>(o.jobs), std::max<std::size_t>(todo.size(), 1)));
  for (std::size_t j = 0; j < n; ++j) threads.emplace_back(work);
  for (auto& t : threads) t.join();
  out.close();
  if (failure) std::rethrow_exception(failure);
  st.ran = finished;
  st.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const std::string title = sweep.name + (o.shards > 1 ? fmt::format(" (shard {}/{})", o.shard, o.shards) : "");
  write_summaries(o.out_dir, title, st.total);
  return st;
}

std::vector<PlannerSummary> write_summaries(const std::string& dir, const std::string& title, std::size_t expected) {
  const std::vector<EpisodeRow> rows = read_episodes((fs::path(dir) / "episodes.csv").string());
  const std::vector<PlannerSummary> s = summarize(rows);
  {
    std::ofstream f(fs::path(dir) / "summary.csv");
    f << summary_csv(s);
    if (!f) throw cannot_write(dir + "/summary.csv");
  }
  {
    std::ofstream f(fs::path(dir) / "summary.md");
    f << summary_markdown(s, title, expected) << breakdown_markdown(rows, s);
    if (!f) throw cannot_write(dir + "/summary.md");
  }
  return s;
}

MergeStats merge_shards(const std::vector<std::string>& shard_dirs, const std::string& out_dir) {
  MergeStats stats;
  if (shard_dirs.empty()) throw InvalidInputError("merge: expected at least one shard directory");
  std::map<std::size_t, EpisodeRow> rows;
  std::string fingerprint;  // sweep.json of the first shard that has one
  fs::path fingerprint_file;
  for (const std::string& d : shard_dirs) {
    const fs::path csv = fs::path(d) / "episodes.csv";
    if (!fs::exists(csv)) throw InvalidInputError(csv.string() + ": no such file (expected a shard's output directory)");
    // Shards of one sweep share its resolved description; shards of different sweeps (another
    // seed, planners or budget) would pair episodes that did not meet the same world.
    if (const fs::path f = fs::path(d) / "sweep.json"; fs::exists(f)) {
      std::string text = read_text_file(f, "the shard's sweep description", kMaxJsonBytes);
      if (fingerprint_file.empty()) {
        fingerprint = std::move(text);
        fingerprint_file = f;
      } else if (text != fingerprint) {
        throw InvalidInputError(f.string() + ": this shard comes from a different sweep than " + fingerprint_file.string() +
                                " (planners, seed, budget or parameters differ)");
      }
    }
    bool cut = false;
    std::vector<EpisodeRow> shard_rows = read_episodes(csv.string(), &cut);
    if (cut) stats.cut_shards.push_back(d);
    for (EpisodeRow& r : shard_rows) {
      const auto it = rows.find(r.episode);
      if (it != rows.end()) {
        if (it->second.planner != r.planner || it->second.seed != r.seed) {
          throw InvalidInputError(fmt::format("{}: episode {} is {} seed {} here but {} seed {} in another shard", csv.string(),
                                              r.episode, r.planner, r.seed, it->second.planner, it->second.seed));
        }
        continue;
      }
      rows.emplace(r.episode, std::move(r));
    }
  }
  // Read before anything is written: a malformed sweep.json leaves --out untouched.
  if (!fingerprint.empty()) {
    try {
      stats.expected = nlohmann::json::parse(fingerprint).at("episodes").get<std::size_t>();
    } catch (const nlohmann::json::exception&) {
      throw InvalidInputError(fingerprint_file.string() + ": expected a sweep.json written by ctp sweep (with its 'episodes' count)");
    }
  }
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec || !fs::is_directory(out_dir)) throw InvalidInputError("--out " + out_dir + ": cannot create the directory");
  {
    std::ofstream out(fs::path(out_dir) / "episodes.csv", std::ios::trunc);
    out << episodes_csv_header() << '\n';
    for (const auto& [k, r] : rows) out << to_csv(r) << '\n';
    if (!out) throw cannot_write(out_dir + "/episodes.csv");
  }
  if (!fingerprint_file.empty() && fs::path(out_dir) / "sweep.json" != fingerprint_file) {
    std::ofstream out(fs::path(out_dir) / "sweep.json", std::ios::trunc);
    out << fingerprint;
    if (!out) throw cannot_write(fs::path(out_dir) / "sweep.json");
  }
  write_summaries(out_dir, "merged sweep", stats.expected);
  stats.episodes = rows.size();
  return stats;
}

}  // namespace ctp::eval
