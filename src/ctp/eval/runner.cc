#include "ctp/eval/runner.h"

#include <fmt/format.h>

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
#include "ctp/common/params_json.h"
#include "ctp/eval/paired.h"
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

/// The comma-separated cells of a row of episodes.csv (its names and numbers hold no comma).
std::vector<std::string> csv_cells(const std::string& row) {
  std::vector<std::string> cells;
  for (std::size_t pos = 0;;) {
    const std::size_t comma = row.find(',', pos);
    cells.push_back(row.substr(pos, comma - pos));
    if (comma == std::string::npos) return cells;
    pos = comma + 1;
  }
}

/// Why row `r` is not episode r.episode of `sweep` (index, planner, scenario, seed, the scenario's
/// parameters); empty when it is.
std::string row_mismatch(const SweepSpec& sweep, const EpisodeRow& r) {
  const std::size_t np = sweep.planners.size();
  if (r.episode >= sweep.num_episodes()) return fmt::format("the sweep has episodes 0 to {}", sweep.num_episodes() - 1);
  const PlannerSpec& p = sweep.planners[r.episode % np];
  if (p.name != r.planner) return fmt::format("its planner is '{}' in the sweep", p.name);
  if (r.scenario != r.episode / np) return fmt::format("its scenario is {} in the sweep", r.episode / np);
  if (r.seed != scenario_seed(sweep.seed, r.scenario)) return fmt::format("its seed is {} in the sweep", scenario_seed(sweep.seed, r.scenario));
  // The scenario's own columns as this sweep writes them (as text: the format's precision).
  EpisodeRow expected = make_row(make_episode(sweep, r.episode), p, sim::EpisodeResult{});
  expected.metrics = r.metrics;
  const std::string want = to_csv(expected), got = to_csv(r);
  if (want == got) return {};
  const std::vector<std::string> names = csv_cells(episodes_csv_header()), w = csv_cells(want), g = csv_cells(got);
  for (std::size_t i = 0; i < names.size() && i < w.size() && i < g.size(); ++i) {
    if (w[i] != g[i]) return fmt::format("its {} is {} in the sweep, {} here", names[i], w[i], g[i]);
  }
  return "its scenario (intersection, vehicles, intention, speed, gap, behaviour) differs";
}

/// The episodes already in DIR/episodes.csv, each checked against this sweep. A cut last row (a
/// kill or a full disk while it was written) is cut off by one ftruncate to the last newline: the
/// finished rows are never rewritten, so a kill during the repair leaves every one of them.
std::set<std::size_t> load_done(const SweepSpec& sweep, const fs::path& csv) {
  std::set<std::size_t> done;
  std::error_code ec;
  if (!fs::exists(fs::symlink_status(csv, ec))) return done;
  refuse_link(csv);
  const EpisodesFile f = read_episodes_file(csv.string());
  for (std::size_t i = 0; i < f.rows.size(); ++i) {
    const EpisodeRow& r = f.rows[i];
    if (const std::string why = row_mismatch(sweep, r); !why.empty()) {
      throw InvalidInputError(fmt::format("{}:{}: episode {} ({}, seed {}) is not from this sweep ({}); use another --out", csv.string(),
                                          f.lines[i], r.episode, r.planner, r.seed, why));
    }
    done.insert(r.episode);
  }
  if (f.cut) {
    if (f.complete_bytes == 0) {
      write_file_atomic(csv, episodes_csv_header() + "\n");  // not even the header was finished
    } else {
      truncate_file(csv, f.complete_bytes);
    }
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

/// DIR/sweep.json: the resolved sweep of the episodes in DIR; a rerun must match it to resume
/// (checked before anything in DIR is touched). Written whole (a temporary file renamed into
/// place) once the rows were checked, so a kill never leaves a part of it. An empty one (what a
/// kill left in older versions of ctp) counts as none.
bool check_fingerprint(const std::string& mine, const fs::path& f) {
  refuse_link(f);
  std::error_code ec;
  if (!fs::exists(f, ec) || (fs::is_regular_file(f, ec) && fs::file_size(f, ec) == 0)) return false;
  if (read_text_file(f, "the sweep's description", kMaxJsonBytes) != mine) {
    throw InvalidInputError(f.string() + ": the episodes in this directory come from a different sweep (planners, "
                            "budget or parameters differ); use another --out");
  }
  return true;
}

}  // namespace

RunStats run_sweep(const SweepSpec& sweep, const RunOptions& o) {
  o.validate();
  make_output_dir(o.out_dir);
  const DirLock lock(o.out_dir);  // a second command writing this folder is refused while this one runs
  const fs::path csv = fs::path(o.out_dir) / "episodes.csv";
  const fs::path sweep_json = fs::path(o.out_dir) / "sweep.json";
  const std::string fingerprint = sweep_fingerprint(sweep);
  const bool described = check_fingerprint(fingerprint, sweep_json);
  const std::set<std::size_t> done = load_done(sweep, csv);
  if (!described) write_file_atomic(sweep_json, fingerprint);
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
  if (!fs::exists(csv)) write_file_atomic(csv, episodes_csv_header() + "\n");  // never an empty file
  AppendFile out(csv);

  std::atomic<std::size_t> next{0};
  std::mutex mu;
  std::exception_ptr failure;
  std::size_t finished = 0;
  const auto t0 = std::chrono::steady_clock::now();
  auto work = [&] {
    for (;;) {
      {
        std::lock_guard guard(mu);
        if (failure) return;
      }
      const std::size_t k = next.fetch_add(1);
      if (k >= todo.size()) return;
      try {
        const EpisodeRow row = run_sweep_episode(sweep, todo[k]);
        std::lock_guard guard(mu);
        out.append(to_csv(row) + '\n');  // one write: a kill leaves at most this row cut
        ++finished;
        if (o.progress) o.progress(finished, todo.size(), std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      } catch (...) {
        std::lock_guard guard(mu);
        if (!failure) failure = std::current_exception();
        return;
      }
    }
  };
  std::vector<std::thread> threads;
  const auto n = static_cast<std::size_t>(std::min<std::size_t>(static_cast<std::size_t>(o.jobs), std::max<std::size_t>(todo.size(), 1)));
  for (std::size_t j = 0; j < n; ++j) threads.emplace_back(work);
  for (auto& t : threads) t.join();
  if (failure) std::rethrow_exception(failure);
  out.close();
  st.ran = finished;
  st.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const std::string title = sweep.name + (o.shards > 1 ? fmt::format(" (shard {}/{})", o.shard, o.shards) : "");
  write_summaries(o.out_dir, title, st.total);
  return st;
}

std::vector<PlannerSummary> write_summaries(const std::string& dir, const std::string& title, std::size_t expected) {
  const std::vector<EpisodeRow> rows = read_episodes((fs::path(dir) / "episodes.csv").string());
  const std::vector<PlannerSummary> s = summarize(rows);
  const std::vector<Twin> twins = twins_in(dir);
  const std::vector<PairedComparison> paired = compare_paired(rows, twins);
  write_file_atomic(fs::path(dir) / "summary.csv", summary_csv(s, twins.empty() ? nullptr : &paired));
  write_file_atomic(fs::path(dir) / "summary.md",
                    summary_markdown(s, title, expected) + breakdown_markdown(rows, s) + paired_markdown(rows, twins));
  return s;
}

namespace {

/// What a shard's sweep.json says of its sweep: size, seed and planners (episode k is planner
/// k mod P on scenario k / P).
struct ShardSweep {
  std::size_t episodes = 0;
  std::uint64_t seed = 0;
  std::vector<std::string> planners;
};

ShardSweep parse_shard_sweep(const std::string& text, const fs::path& file) {
  try {
    const nlohmann::json j = nlohmann::json::parse(text);
    ShardSweep s;
    s.episodes = j.at("episodes").get<std::size_t>();
    s.seed = j.at("seed").get<std::uint64_t>();
    for (const auto& p : j.at("planners")) s.planners.push_back(p.at("name").get<std::string>());
    if (s.planners.empty()) throw std::invalid_argument("no planners");
    return s;
  } catch (const std::exception&) {
    throw InvalidInputError(file.string() + ": expected a sweep.json written by ctp sweep (JSON with 'episodes', 'seed' and "
                            "'planners'); this shard's description is damaged: run the shard again into a fresh directory");
  }
}

/// Whether the sweep.json `s` describes `sweep` (its size, seed and planners; the budget and
/// profiles, which --iterations, --time-ms and --profile may override, are not compared).
bool describes(const ShardSweep& s, const SweepSpec& sweep) {
  if (s.episodes != sweep.num_episodes() || s.seed != sweep.seed || s.planners.size() != sweep.planners.size()) return false;
  for (std::size_t p = 0; p < s.planners.size(); ++p) {
    if (s.planners[p] != sweep.planners[p].name) return false;
  }
  return true;
}

/// Adds the shard folder `d`'s sweep.json to the plan: the first one is the reference; the others
/// must be the same text; each must describe `sweep`. Each is parsed on its own, so that a damaged
/// one is the one named.
void add_shard_sweep(MergePlan& plan, const SweepSpec& sweep, const std::string& sweep_file, const fs::path& d) {
  const fs::path f = d / "sweep.json";
  std::error_code ec;
  if (!fs::exists(f, ec)) return;
  std::string text = read_text_file(f, "the shard's sweep description", kMaxJsonBytes);
  const ShardSweep here = parse_shard_sweep(text, f);
  if (!describes(here, sweep)) {
    throw InvalidInputError(fmt::format("{}: this shard ran another sweep than {} ({} episodes, seed {}, {} planner(s) here; {}, {} "
                                        "and {} there); merge with the sweep file the shards ran",
                                        f.string(), sweep_file, here.episodes, here.seed, here.planners.size(), sweep.num_episodes(),
                                        sweep.seed, sweep.planners.size()));
  }
  if (plan.fingerprint_file.empty()) {
    plan.fingerprint = std::move(text);
    plan.fingerprint_file = f.string();
  } else if (text != plan.fingerprint) {
    throw InvalidInputError(f.string() + ": this shard comes from a different sweep than " + plan.fingerprint_file +
                            " (planners, seed, budget or parameters differ)");
  }
}

}  // namespace

MergePlan plan_merge(const SweepSpec& sweep, const std::string& sweep_file, const std::vector<std::string>& shard_dirs) {
  if (shard_dirs.empty()) throw InvalidInputError("merge: expected at least one shard directory");
  MergePlan plan;
  std::map<std::size_t, std::string> file_of;  // episode -> the shard file and line it was taken from
  std::map<std::size_t, EpisodeRow> rows;
  for (const std::string& d : shard_dirs) {
    const fs::path csv = fs::path(d) / "episodes.csv";
    if (!fs::exists(csv)) throw InvalidInputError(csv.string() + ": no such file (expected a shard's output directory)");
    // Shards of one sweep share its resolved description; shards of different sweeps (another
    // seed, planners or budget) would pair episodes that did not meet the same world.
    add_shard_sweep(plan, sweep, sweep_file, d);
    EpisodesFile f = read_episodes_file(csv.string());
    if (f.cut) plan.stats.cut_shards.push_back(d);
    for (std::size_t i = 0; i < f.rows.size(); ++i) {
      EpisodeRow& r = f.rows[i];
      const std::string at = fmt::format("{}:{}", csv.string(), f.lines[i]);
      if (const std::string why = row_mismatch(sweep, r); !why.empty()) {  // resume's check of a row
        throw InvalidInputError(fmt::format("{}: episode {} ({}, seed {}) is not from the sweep of {} ({})", at, r.episode, r.planner,
                                            r.seed, sweep_file, why));
      }
      if (const auto it = rows.find(r.episode); it != rows.end()) {
        if (!same_result(it->second, r)) {
          throw InvalidInputError(fmt::format("{}: episode {} has another result here ({}, {}) than in {} ({}, {}); expected one result "
                                              "per episode: merge the shards of one run",
                                              at, r.episode, sim::to_string(r.metrics.outcome), r.metrics.path_name, file_of[r.episode],
                                              sim::to_string(it->second.metrics.outcome), it->second.metrics.path_name));
        }
        continue;
      }
      file_of[r.episode] = at;
      rows.emplace(r.episode, std::move(r));
    }
  }
  plan.stats.expected = sweep.num_episodes();
  plan.stats.episodes = rows.size();
  plan.csv = episodes_csv_header() + "\n";
  for (const auto& [k, r] : rows) plan.csv += to_csv(r) + "\n";
  return plan;
}

void write_merge(const MergePlan& plan, const std::string& out_dir) {
  make_output_dir(out_dir);
  const DirLock lock(out_dir);
  std::error_code ec;
  const fs::path sweep_json = fs::path(out_dir) / "sweep.json";
  // sweep.json first: a kill between the two renames leaves a folder whose sweep.json describes its rows.
  if (!plan.fingerprint_file.empty() && !(fs::exists(sweep_json, ec) && fs::equivalent(sweep_json, plan.fingerprint_file, ec))) {
    write_file_atomic(sweep_json, plan.fingerprint);
  }
  write_file_atomic(fs::path(out_dir) / "episodes.csv", plan.csv);
  write_summaries(out_dir, "merged sweep", plan.stats.expected);
}

MergeStats merge_shards(const SweepSpec& sweep, const std::string& sweep_file, const std::vector<std::string>& shard_dirs,
                        const std::string& out_dir) {
  const MergePlan plan = plan_merge(sweep, sweep_file, shard_dirs);  // everything read and checked before anything is written
  write_merge(plan, out_dir);
  return plan.stats;
}

}  // namespace ctp::eval
