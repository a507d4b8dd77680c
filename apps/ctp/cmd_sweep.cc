// ctp sweep / ctp merge: batch evaluation of planners over a scenario space (docs/evaluation.md).

#include <fmt/format.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <vector>

#include "commands.h"
#include "ctp/common/error.h"
#include "ctp/eval/runner.h"
#include "ctp/figures/sweep_figures.h"
#include "ctp/io/sweep_file.h"
#include "ctp/replay/figures.h"
#include "ctp/replay/run.h"
#include "episode_output.h"
#include "output.h"
#include "replay_links.h"

namespace ctp::app {

std::pair<std::size_t, std::size_t> parse_shard(const std::string& text) {
  const auto slash = text.find('/');
  std::size_t i = 0, n = 0;
  try {
    if (slash == std::string::npos) throw std::invalid_argument("no slash");
    std::size_t used = 0;
    i = std::stoul(text.substr(0, slash), &used);
    if (used != slash) throw std::invalid_argument("junk");
    n = std::stoul(text.substr(slash + 1), &used);
    if (used != text.size() - slash - 1) throw std::invalid_argument("junk");
  } catch (const std::exception&) {
    throw InvalidInputError("--shard '" + text + "': expected I/N, e.g. 0/4 (shard I of N, counted from 0)");
  }
  if (n < 1 || i >= n) throw InvalidInputError("--shard '" + text + "': expected 0 <= I < N");
  return {i, n};
}

namespace {

struct SweepOptions {
  std::string sweep;
  std::string out;
  int jobs = 1;
  std::string shard;
  std::optional<std::size_t> episode;
  std::optional<std::uint64_t> iterations;
  std::optional<double> time_ms;
  std::optional<leftturn::Profile> profile;
  bool no_figures = false;
  bool quiet = false;
};

/// Links DIR/episodes/K/replay.html from DIR/summary.md, unless another command (the sweep
/// itself) is writing DIR: that one links the replays when it ends.
void link_replays_unless_busy(const std::filesystem::path& sweep_dir) {
  std::optional<DirLock> lock;
  try {
    lock.emplace(sweep_dir);
  } catch (const InvalidInputError& e) {
    std::cout << "note: the replay is not linked from " << sweep_dir.string() << "/summary.md yet (" << e.what()
              << "); a sweep running there links it when it ends\n";
    return;
  }
  link_replays(sweep_dir);
}

/// The files of a sweep's folder (an OutputDir checks that none is one of the inputs).
const std::vector<std::string> kSweepFiles = {"episodes.csv", "sweep.json", "summary.csv", "summary.md",
                                              "ttp_box.png",  "outcomes.png", "ttp_vs_speed.png"};

int run_sweep_cmd(const SweepOptions& o) {
  eval::SweepSpec s = io::load_sweep_file(o.sweep);
  if (o.iterations || o.time_ms) {
    s.base.budget = {o.iterations.value_or(0), o.time_ms.value_or(0.0)};
    s.base.budget.validate();
  }
  if (o.profile) {
    for (eval::PlannerSpec& p : s.planners) p.profile = *o.profile;
  }
  if (o.episode) {
    std::optional<OutputDir> out;  // checked (links, inputs) and locked before the episode runs
    if (!o.out.empty()) out.emplace(o.out, episode_file_names(), std::vector<std::filesystem::path>{o.sweep});
    const eval::SweepEpisodeRun run = eval::run_sweep_episode_traced(s, *o.episode);
    std::cout << eval::episodes_csv_header() << "\n" << eval::to_csv(run.row) << "\n";
    if (out) {  // the episode's own files, as `ctp simulate` writes them
      const std::filesystem::path& dir = out->path();
      const eval::PlannerSpec& p = s.planners[run.spec.planner];
      const nlohmann::json extra = {{"sweep", s.name},
                                    {"episode", run.spec.index},
                                    {"scenario_index", run.spec.scenario},
                                    {"seed", run.spec.seed},
                                    {"planner", p.name},
                                    {"kind", std::string(eval::to_string(p.kind))},
                                    {"behaviour", run.row.behaviour}};
      write_episode_outputs(dir, run.spec.scenario_def, run.result, !o.no_figures, extra);
      if (const auto sweep_dir = sweep_dir_of(dir)) link_replays_unless_busy(*sweep_dir);
      std::cout << episode_headline(run.spec.scenario_def, run.result) << "\n";
      std::cout << episode_files_line(dir, !o.no_figures) << "\n";
    }
    return 0;
  }
  if (o.out.empty()) throw InvalidInputError("--out: required (except with --episode)");
  // Locked until the figures and links are written too (run_sweep shares the lock).
  const OutputDir out(o.out, kSweepFiles, {o.sweep});
  eval::RunOptions ro;
  ro.out_dir = o.out;
  ro.jobs = o.jobs;
  if (!o.shard.empty()) std::tie(ro.shard, ro.shards) = parse_shard(o.shard);
  const bool tty = isatty(fileno(stderr)) != 0;
  double last = -1e9;
  if (!o.quiet) {
    ro.progress = [tty, &last](std::size_t done, std::size_t total, double sec) {
      // On a terminal: one line redrawn; in a log: a line every 30 s and at the end.
      if (tty) {
        if (sec - last < 0.2 && done < total) return;
        std::cerr << "\r" << eval::progress_line(done, total, sec) << std::flush;
        if (done == total) std::cerr << "\n";
      } else if (sec - last >= 30.0 || done == total) {
        std::cerr << eval::progress_line(done, total, sec) << "\n";
      } else {
        return;
      }
      last = sec;
    };
  }
  const eval::RunStats st = eval::run_sweep(s, ro);
  if (!o.no_figures) figures::write_sweep_figures(o.out);
  link_replays(o.out);
  std::ifstream md(std::string(o.out) + "/summary.md");
  std::cout << md.rdbuf() << "\n";
  std::cout << fmt::format("{}: ran {} episodes ({} already done) of {} in this shard in {:.1f} s: {:.0f} episodes/min with {} job(s)\n",
                           s.name, st.ran, st.skipped, st.total, st.seconds, st.episodes_per_minute(), o.jobs);
  std::cout << "wrote " << o.out << "/{episodes.csv, summary.csv, summary.md" << (o.no_figures ? "" : ", ttp_box.png, outcomes.png, ttp_vs_speed.png")
            << "}\n";
  return 0;
}

struct MergeOptions {
  std::vector<std::string> shards;
  std::string sweep;  ///< the sweep file the shards ran (shards of ctp sweep)
  std::string out;
  bool no_figures = false;
};

}  // namespace

Runner register_sweep(CLI::App& app) {
  auto o = std::make_shared<SweepOptions>();
  app.add_option("sweep", o->sweep, "Sweep file (YAML, docs/evaluation.md)")->required()->check(CLI::ExistingFile);
  app.add_option("--out", o->out, "Output directory (episodes.csv is appended to: a rerun resumes)");
  app.add_option("--jobs", o->jobs, "Episodes run in parallel")->check(CLI::Range(1, 256));
  app.add_option("--shard", o->shard, "Run shard I of N (episodes with index = I mod N), e.g. 0/4");
  app.add_option("--episode", o->episode, "Run only this episode index and print its row; with --out, write its steps.csv, summary.json, replay.html and figures there (DIR/episodes/K of a sweep's DIR: linked from its summary.md)")
      ->transform(unsigned_number());
  app.add_option("--iterations", o->iterations, "Override the budget: iterations per decision")->transform(unsigned_number());
  app.add_option("--time-ms", o->time_ms, "Override the budget: milliseconds per decision (latency studies)");
  add_named_option(app, "--profile", o->profile, "Apply a profile to every planner (comfort, the defaults; paper: the paper's actions, controller and paths, docs/planner.md)");
  app.add_flag("--no-figures", o->no_figures, "Skip the PNG figures");
  app.add_flag("--quiet", o->quiet, "No progress bar");
  return [o] { return run_sweep_cmd(*o); };
}

namespace {

/// ctp merge on the shards of ctp replay: every row read and checked before the output folder is
/// locked and written (replay::plan_replay_merge).
int merge_replay(const MergeOptions& o) {
  const replay::ReplayMergePlan plan = replay::plan_replay_merge(o.shards);
  const OutputDir out(o.out, {"episodes.csv", "unclassified.csv", "replay.json", "summary.csv", "summary.md"}, {});
  replay::write_replay_merge(plan, o.out);
  if (!o.no_figures) replay::write_replay_figures(o.out);
  std::ifstream md(o.out + "/summary.md");
  std::cout << md.rdbuf() << "\n";
  for (const std::string& d : plan.cut_shards) {
    std::cerr << fmt::format("warning: {}/episodes.csv ends in a cut row (its run stopped while writing); the row is left "
                             "out: run the shard again to complete it\n", d);
  }
  std::cout << fmt::format("merged {} of {} replay episodes from {} shard(s) into {}\n", plan.episodes, plan.expected, o.shards.size(), o.out);
  if (plan.episodes < plan.expected) {
    std::cerr << fmt::format("warning: {} episode(s) missing: run the missing shards (or rerun the cut ones) and merge again\n",
                             plan.expected - plan.episodes);
  }
  return 0;
}

}  // namespace

Runner register_merge(CLI::App& app) {
  auto o = std::make_shared<MergeOptions>();
  app.add_option("shards", o->shards, "Output directories of the shards")->required()->check(CLI::ExistingDirectory);
  app.add_option("--sweep", o->sweep, "The sweep file the shards ran (shards of ctp sweep): every row is checked against its episodes")
      ->check(CLI::ExistingFile);
  app.add_option("--out", o->out, "Directory of the merged sweep")->required();
  app.add_flag("--no-figures", o->no_figures, "Skip the PNG figures");
  return [o] {
    if (std::filesystem::exists(std::filesystem::path(o->shards.front()) / "replay.json")) {  // shards of ctp replay
      if (!o->sweep.empty()) throw InvalidInputError("--sweep: for the shards of ctp sweep; these are ctp replay's (checked against their replay.json)");
      return merge_replay(*o);
    }
    if (o->sweep.empty()) {
      throw InvalidInputError("--sweep: required to merge the shards of ctp sweep: the sweep file they ran (every row is checked "
                              "against its episodes)");
    }
    const eval::SweepSpec sweep = io::load_sweep_file(o->sweep);
    const eval::MergePlan plan = eval::plan_merge(sweep, o->sweep, o->shards);  // read and checked: nothing written yet
    const OutputDir out(o->out, kSweepFiles, {o->sweep});
    eval::write_merge(plan, o->out);
    const eval::MergeStats& m = plan.stats;
    if (!o->no_figures) figures::write_sweep_figures(o->out);
    link_replays(o->out);
    std::ifstream md(o->out + "/summary.md");
    std::cout << md.rdbuf() << "\n";
    for (const std::string& d : m.cut_shards) {
      std::cerr << fmt::format("warning: {}/episodes.csv ends in a cut row (its run stopped while writing); the row is left "
                               "out: run the shard again to complete it\n", d);
    }
    std::cout << fmt::format("merged {} of {} episodes from {} shard(s) into {}\n", m.episodes, m.expected, o->shards.size(), o->out);
    if (m.episodes < m.expected) {
      std::cerr << fmt::format("warning: {} episode(s) missing: run the missing shards (or rerun the cut ones) and merge again\n",
                               m.expected - m.episodes);
    }
    return 0;
  };
}

}  // namespace ctp::app
