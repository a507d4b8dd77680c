// ctp replay: the planners in place of recorded drivers, among the recorded traffic of INTERACTION
// track files (docs/replay.md). Not the HTML episode viewer (replay_html.*, replay.html).

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>

#include "commands.h"
#include "output.h"
#include "ctp/common/error.h"
#include "ctp/eval/runner.h"
#include "ctp/io/sweep_file.h"
#include "ctp/leftturn/profile.h"
#include "ctp/replay/figures.h"
#include "ctp/replay/run.h"

namespace ctp::app {

namespace {

struct TrafficReplayOptions {
  std::string map;
  std::vector<std::string> tracks;
  std::string movement = "all";
  replay::AgentMode agents = replay::AgentMode::log;
  std::string planners = "ours,baseline,gap_acceptance,cautious,oracle";
  std::string out;
  int jobs = 1;
  std::string shard;
  std::optional<std::size_t> episode;
  std::uint64_t iterations = 1000;
  std::uint64_t seed = 1;
  double start_distance_m = 20.0;
  int inserted = 0;
  double inserted_speed_mps = 5.0;
  double time_limit_s = 40.0;
  double crossing_horizon_s = scene::AllWayStopParams{}.crossing_horizon_s;
  double max_hold_s = scene::AllWayStopParams{}.max_hold_s;
  std::optional<leftturn::Profile> profile;
  bool no_figures = false;
  bool quiet = false;
};

/// The planners and their shared parameters (checked before the recording is read: a bad name is
/// the one line printed).
replay::ReplaySpec planners_spec(const TrafficReplayOptions& o) {
  replay::ReplaySpec spec;
  spec.agents = o.agents;
  spec.seed = o.seed;
  spec.params.start_distance_m = o.start_distance_m;
  spec.params.inserted_per_movement = o.inserted;
  spec.params.inserted_speed_mps = o.inserted_speed_mps;
  spec.params.world.time_limit_s = o.time_limit_s;
  spec.params.all_way_stop.crossing_horizon_s = o.crossing_horizon_s;
  spec.params.all_way_stop.max_hold_s = o.max_hold_s;
  if (o.planners.size() > 5 && o.planners.substr(o.planners.size() - 5) == ".yaml") {
    const eval::SweepSpec sweep = io::load_sweep_file(o.planners);
    spec.planners = sweep.planners;
    spec.base = sweep.base;
  } else {
    spec.planners = replay::named_planners(o.planners);
    spec.base.budget = {o.iterations, 0.0};
  }
  if (o.profile) {
    for (eval::PlannerSpec& p : spec.planners) p.profile = *o.profile;
  }
  spec.base.world = spec.params.world;
  spec.params.validate();
  return spec;
}

void write_steps_csv(const std::vector<replay::ReplayStep>& steps, const std::filesystem::path& path) {
  std::string text = "t_s,who,id,x_m,y_m,heading_rad,v_mps,s_m,accel_mps2,perceived\n";
  for (const replay::ReplayStep& s : steps) {
    text += fmt::format("{:.2f},ego,0,{:.3f},{:.3f},{:.4f},{:.3f},{:.3f},{:.3f},\n", s.t_s, s.ego_x_m, s.ego_y_m, s.ego_heading_rad, s.ego_v_mps,
                        s.ego_s_m, s.accel_mps2);
    for (const replay::ReplayStep::Vehicle& v : s.vehicles) {
      text += fmt::format("{:.2f},recorded,{},{:.3f},{:.3f},{:.4f},{:.3f},,,{}\n", s.t_s, v.id, v.x_m, v.y_m, v.heading_rad, v.v_mps, v.perceived ? 1 : 0);
    }
  }
  write_text(path, text);
}

/// The files a replay reads (the map, the recordings, a sweep file of planners): no output may be one of them.
std::vector<std::filesystem::path> replay_inputs(const TrafficReplayOptions& o, const replay::Catalogue& c) {
  std::vector<std::filesystem::path> in{o.map, o.planners};
  in.insert(in.end(), c.files.begin(), c.files.end());
  return in;
}

int run_one_episode(const TrafficReplayOptions& o, const replay::ReplaySpec& spec) {
  std::vector<replay::ReplayStep> steps;
  const replay::ReplayRow row = replay::run_replay_episode(spec, *o.episode, &steps);
  std::cout << replay::replay_csv_header() << "\n" << replay::to_csv(row) << "\n";
  if (o.out.empty()) return 0;
  const OutputDir out(o.out, {"steps.csv", "trajectory.png"}, replay_inputs(o, *spec.catalogue));
  write_steps_csv(steps, out.path() / "steps.csv");
  if (!o.no_figures) {
    const std::string who = row.track_id ? fmt::format("track {}", *row.track_id) : fmt::format("ego inserted at {:.1f} s", row.start_time_s);
    const std::string caption = fmt::format("{} {} {} on {}, {} agents: {} ({})", row.planner, row.file, who, row.movement, row.agents,
                                            name_of(row.metrics.outcome), name_of(row.metrics.collision));
    replay::write_replay_trajectory(*spec.catalogue, steps, caption, (out.path() / "trajectory.png").string());
  }
  std::cout << "wrote " << o.out << "/{steps.csv" << (o.no_figures ? "" : ", trajectory.png") << "}\n";
  return 0;
}

std::function<void(std::size_t, std::size_t, double)> progress_printer() {
  const bool tty = isatty(fileno(stderr)) != 0;
  auto last = std::make_shared<double>(-1e9);
  return [tty, last](std::size_t done, std::size_t total, double sec) {
    if (tty) {
      if (sec - *last < 0.2 && done < total) return;
      std::cerr << "\r" << eval::progress_line(done, total, sec) << std::flush;
      if (done == total) std::cerr << "\n";
    } else if (sec - *last >= 30.0 || done == total) {
      std::cerr << eval::progress_line(done, total, sec) << "\n";
    } else {
      return;
    }
    *last = sec;
  };
}

/// One line per drivable movement: its inserted episodes, its candidate starts and those skipped.
void print_inserted(const replay::Catalogue& c) {
  for (std::size_t mi = 0; mi < c.movements.size(); ++mi) {
    if (!c.movements[mi].refused.empty()) continue;
    const auto n = static_cast<std::size_t>(std::count_if(c.episodes.begin(), c.episodes.end(), [&](const replay::ReplayEpisode& e) {
      return e.kind == replay::EpisodeKind::inserted && e.movement == mi;
    }));
    const auto skipped = static_cast<std::size_t>(std::count_if(c.insertion_skipped.begin(), c.insertion_skipped.end(),
                                                                [&](const replay::InsertionSkip& k) { return k.movement == mi; }));
    std::cerr << fmt::format("movement {}: {} inserted episodes of {} candidate starts with oncoming or crossing traffic; {} skipped, a recorded "
                             "vehicle at the ego's start (replay.json)\n",
                             c.movements[mi].name, n, c.inserted_candidates.at(mi), skipped);
  }
}

int run_traffic_replay(const TrafficReplayOptions& o) {
  replay::ReplaySpec spec = planners_spec(o);
  if (!o.episode && o.out.empty()) throw InvalidInputError("--out: required (except with --episode)");
  std::vector<std::filesystem::path> tracks(o.tracks.begin(), o.tracks.end());
  const replay::Catalogue c = replay::catalogue(o.map, tracks, o.movement, spec.params);
  spec.catalogue = &c;
  if (o.episode) return run_one_episode(o, spec);
  for (const replay::ReplayMovement& m : c.movements) {
    if (!m.refused.empty()) std::cerr << fmt::format("movement {} refused: {}\n", m.name, m.refused);
  }
  if (o.inserted > 0) print_inserted(c);
  // Locked for the whole command (run_replay's own lock shares it), the figures included.
  const OutputDir out(o.out, {"replay.json", "episodes.csv", "unclassified.csv", "summary.csv", "summary.md", "time_to_pass.png", "outcomes.png"},
                      replay_inputs(o, c));
  replay::ReplayRunOptions ro;
  ro.out_dir = o.out;
  ro.jobs = o.jobs;
  if (!o.shard.empty()) std::tie(ro.shard, ro.shards) = parse_shard(o.shard);
  if (!o.quiet) ro.progress = progress_printer();
  const replay::ReplayRunStats st = replay::run_replay(spec, ro);
  if (!o.no_figures) replay::write_replay_figures(o.out);
  std::ifstream md(o.out + "/summary.md");
  std::cout << md.rdbuf() << "\n";
  std::cout << fmt::format("replay: ran {} episodes ({} already done) of {} in this shard in {:.1f} s: {:.0f} episodes/min with {} job(s)\n", st.ran,
                           st.skipped, st.total, st.seconds, st.episodes_per_minute(), o.jobs);
  std::cout << "wrote " << o.out << "/{replay.json, episodes.csv, unclassified.csv, summary.csv, summary.md"
            << (o.no_figures ? "" : ", time_to_pass.png, outcomes.png") << "}\n";
  return 0;
}

}  // namespace

Runner register_traffic_replay(CLI::App& app) {
  auto o = std::make_shared<TrafficReplayOptions>();
  app.add_option("--map", o->map, "Lanelet2 map (OSM XML) of the recording")->required()->check(CLI::ExistingFile);
  app.add_option("--tracks", o->tracks, "INTERACTION vehicle_tracks_*.csv files or directories of them")->required();
  app.add_option("--movement", o->movement, "The ego's left-turn movement, e.g. S>E, or all (every one the map has that can be driven)");
  add_named_option(app, "--agents", o->agents, "The recorded vehicles: log (exactly as recorded) or reactive (keep their paths, slow down for the ego)");
  app.add_option("--planners", o->planners, "Comma-separated names from ours, baseline, gap_acceptance, cautious, oracle; or a sweep file (its planners and planner section)");
  add_named_option(app, "--profile", o->profile, "Apply a profile to every planner (comfort, the defaults; paper: the paper's actions, controller and paths, docs/planner.md)");
  app.add_option("--out", o->out, "Output directory (episodes.csv is appended to: a rerun resumes)");
  app.add_option("--jobs", o->jobs, "Episodes run in parallel")->check(CLI::Range(1, 256));
  app.add_option("--shard", o->shard, "Run shard I of N (episodes with index = I mod N), e.g. 0/4; join with ctp merge");
  app.add_option("--episode", o->episode, "Run only this episode and print its row; with --out, write its steps.csv and trajectory.png there")
      ->transform(unsigned_number());
  app.add_option("--iterations", o->iterations, "Search iterations per decision (named planners)")->transform(unsigned_number());
  app.add_option("--seed", o->seed, "Seeds every episode (with its index)")->transform(unsigned_number());
  app.add_option("--start-distance", o->start_distance_m, "The ego starts where the replaced driver was this far before its stop line, m")
      ->transform(finite_number(5.0, 200.0));
  app.add_option("--inserted", o->inserted,
                 "Also up to N episodes per movement with the ego inserted at chosen times when oncoming or crossing traffic is there (docs/replay.md)")
      ->check(CLI::Range(0, 100000));
  app.add_option("--inserted-speed", o->inserted_speed_mps, "An inserted ego's speed at its start, m/s")->transform(finite_number(0.0, 20.0));
  app.add_option("--time-limit", o->time_limit_s, "An episode not ended by then is a timeout, s")->transform(finite_number(1.0, 3600.0));
  app.add_option("--all-way-stop-horizon", o->crossing_horizon_s,
                 "All-way stop: a vehicle in the intersection that did not stop before the ego holds it only while it reaches the ego's path within this, s")
      ->transform(finite_number(0.0, 60.0));
  app.add_option("--all-way-stop-max-hold", o->max_hold_s, "All-way stop: the order holds the ego at most this long after its stop, s")
      ->transform(finite_number(0.0, 600.0));
  app.add_flag("--no-figures", o->no_figures, "Skip the PNG figures");
  app.add_flag("--quiet", o->quiet, "No progress bar");
  return [o] { return run_traffic_replay(*o); };
}

}  // namespace ctp::app
