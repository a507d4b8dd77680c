#include "ctp/eval/runner.h"

#include <fmt/format.h>

#include <chrono>
#include <filesystem>
#include <set>

#include "ctp/common/error.h"
#include "ctp/common/safe_file.h"
#include "ctp/common/text_file.h"
#include "ctp/common/params_json.h"
#include "ctp/eval/paired.h"
#include "ctp/eval/row_files.h"
#include "ctp/eval/scenario.h"
#include "ctp/pomdp/arena_allocator.h"

namespace ctp::eval {

namespace fs = std::filesystem;

void RunOptions::validate() const { check_run_options(out_dir, jobs, shard, shards); }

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

const RunWords kSweepWords{"sweep", "scenario", "(planners, budget or parameters differ)", "(planners, seed, budget or parameters differ)"};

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
  const std::vector<std::string> names = split_csv_row(episodes_csv_header()), w = split_csv_row(want), g = split_csv_row(got);
  for (std::size_t i = 0; i < names.size() && i < w.size() && i < g.size(); ++i) {
    if (w[i] != g[i]) return fmt::format("its {} is {} in the sweep, {} here", names[i], w[i], g[i]);
  }
  return "its scenario (intersection, vehicles, intention, speed, gap, behaviour) differs";
}

/// The episodes already in DIR/episodes.csv, each checked against this sweep (load_done_rows: a
/// cut last row is cut off, the finished rows never rewritten).
std::set<std::size_t> load_done(const SweepSpec& sweep, const fs::path& csv) {
  const auto check = [&](const EpisodesFile& f, const EpisodeRow& r) {
    const std::size_t line = f.lines[f.index_of.at(r.episode)];
    if (const std::string why = row_mismatch(sweep, r); !why.empty()) {
      throw InvalidInputError(fmt::format("{}:{}: episode {} ({}, seed {}) is not from this sweep ({}); use another --out", csv.string(),
                                          line, r.episode, r.planner, r.seed, why));
    }
  };
  return load_done_rows(csv, read_episodes_file, check, episodes_csv_header());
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

RunStats run_sweep(const SweepSpec& sweep, const RunOptions& o) {
  o.validate();
  make_output_dir(o.out_dir);
  const DirLock lock(o.out_dir);  // a second command writing this folder is refused while this one runs
  const fs::path csv = fs::path(o.out_dir) / "episodes.csv";
  // DIR/sweep.json: the resolved sweep of the episodes in DIR; a rerun must match it to resume.
  // Written whole once the rows were checked, so a kill never leaves a part of it.
  const fs::path sweep_json = fs::path(o.out_dir) / kSweepWords.description_file();
  const std::string fingerprint = sweep_fingerprint(sweep);
  const bool described = check_description(fingerprint, sweep_json, kSweepWords);
  const std::set<std::size_t> done = load_done(sweep, csv);
  if (!described) write_file_atomic(sweep_json, fingerprint);
  ShardWork work = shard_work(sweep.num_episodes(), o.shard, o.shards, done);
  RunStats st;
  st.total = work.total;
  st.skipped = work.skipped;
  if (o.max_new > 0 && work.todo.size() > o.max_new) work.todo.resize(o.max_new);
  create_rows_file(csv, episodes_csv_header());
  AppendFile out(csv);
  const auto t0 = std::chrono::steady_clock::now();
  st.ran = run_rows(work.todo, o.jobs, out, [&](std::size_t i) { return to_csv(run_sweep_episode(sweep, i)); }, o.progress);
  out.close();
  st.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const std::string title = sweep.name + (o.shards > 1 ? fmt::format(" (shard {}/{})", o.shard, o.shards) : "");
  write_summaries(o.out_dir, title, st.total);
  return st;
}

std::vector<PlannerSummary> write_summaries(const std::string& dir, const std::string& title, std::size_t expected) {
  const std::vector<EpisodeRow> rows = read_episodes((fs::path(dir) / "episodes.csv").string());
  const std::vector<PlannerSummary> s = summarize(rows);
  const std::vector<Twin> twins = twins_in(dir);
  const std::vector<TwinPairing> paired = pair_twins(rows, twins);
  write_file_atomic(fs::path(dir) / "summary.csv", summary_csv(s, twins.empty() ? nullptr : &paired));
  write_file_atomic(fs::path(dir) / "summary.md",
                    summary_markdown(s, title, expected) + breakdown_markdown(rows, s) + paired_markdown(paired));
  return s;
}

namespace {

/// Whether the shard description `s` describes `sweep` (its size, seed and planners; the budget
/// and profiles, which --iterations, --time-ms and --profile may override, are not compared).
bool describes(const ShardDescription& s, const SweepSpec& sweep) {
  if (s.episodes != sweep.num_episodes() || s.seed != sweep.seed || s.planners.size() != sweep.planners.size()) return false;
  for (std::size_t p = 0; p < s.planners.size(); ++p) {
    if (s.planners[p] != sweep.planners[p].name) return false;
  }
  return true;
}

/// Adds the shard folder `d`'s sweep.json to `sweeps` (every one the first one's text) and checks
/// that it describes `sweep`.
void add_shard_sweep(ShardDescriptions& sweeps, const SweepSpec& sweep, const std::string& sweep_file, const fs::path& d) {
  const fs::path f = d / kSweepWords.description_file();
  std::error_code ec;
  if (!fs::exists(f, ec)) return;
  sweeps.add(f, kSweepWords, [&](const ShardDescription& here) {
    if (describes(here, sweep)) return;
    throw InvalidInputError(fmt::format("{}: this shard ran another sweep than {} ({} episodes, seed {}, {} planner(s) here; {}, {} "
                                        "and {} there); merge with the sweep file the shards ran",
                                        f.string(), sweep_file, here.episodes, here.seed, here.planners.size(), sweep.num_episodes(),
                                        sweep.seed, sweep.planners.size()));
  });
}

}  // namespace

MergePlan plan_merge(const SweepSpec& sweep, const std::string& sweep_file, const std::vector<std::string>& shard_dirs) {
  if (shard_dirs.empty()) throw InvalidInputError("merge: expected at least one shard directory");
  MergePlan plan;
  ShardDescriptions sweeps;
  MergedRows<EpisodeRow> rows;
  for (const std::string& d : shard_dirs) {
    const fs::path csv = fs::path(d) / "episodes.csv";
    if (!fs::exists(csv)) throw InvalidInputError(csv.string() + ": no such file (expected a shard's output directory)");
    // Shards of one sweep share its resolved description; shards of different sweeps (another
    // seed, planners or budget) would pair episodes that did not meet the same world.
    add_shard_sweep(sweeps, sweep, sweep_file, d);
    EpisodesFile f = read_episodes_file(csv.string());
    if (f.cut) plan.stats.cut_shards.push_back(d);
    for (std::size_t i = 0; i < f.rows.size(); ++i) {
      EpisodeRow& r = f.rows[i];
      std::string at = fmt::format("{}:{}", csv.string(), f.lines[i]);
      if (const std::string why = row_mismatch(sweep, r); !why.empty()) {  // resume's check of a row
        throw InvalidInputError(fmt::format("{}: episode {} ({}, seed {}) is not from the sweep of {} ({})", at, r.episode, r.planner,
                                            r.seed, sweep_file, why));
      }
      const auto refuse = [&](const EpisodeRow& x, const EpisodeRow& earlier, const std::string& earlier_at) {
        throw InvalidInputError(fmt::format("{}: episode {} has another result here ({}, {}) than in {} ({}, {}); expected one result "
                                            "per episode: merge the shards of one run",
                                            at, x.episode, sim::to_string(x.metrics.outcome), x.metrics.path_name, earlier_at,
                                            sim::to_string(earlier.metrics.outcome), earlier.metrics.path_name));
      };
      rows.add(std::move(r), at, same_result, refuse);
    }
  }
  plan.fingerprint = sweeps.text;
  plan.fingerprint_file = sweeps.file;
  plan.stats.expected = sweep.num_episodes();
  plan.stats.episodes = rows.size();
  plan.csv = rows.csv(episodes_csv_header(), [](const EpisodeRow& r) { return to_csv(r); });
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
