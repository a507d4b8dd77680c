// ctp paper-figures: the paper's Fig. 7 (marching ratio) and Fig. 8 (speed) of the CTP planner, the
// road-geometry baseline path and the paper's stop-line baseline behind a straight-going vehicle, under
// the paper's assumptions and under ours, side by side.

#include <fmt/format.h>

#include <array>
#include <filesystem>
#include <iostream>

#include "commands.h"
#include "ctp/common/error.h"
#include "ctp/common/stats.h"
#include "ctp/eval/scenario.h"
#include "ctp/io/scenario_file.h"
#include "ctp/leftturn/profile.h"
#include "ctp/viz/chart.h"
#include "output.h"

namespace ctp::app {

namespace {

struct PaperFiguresOptions {
  std::string scenario = "data/scenarios/going_straight.yaml";
  std::string out;
  std::uint64_t iterations = 3000;
  std::uint64_t seeds = 3;
};

/// A set of assumptions the two planners are run under.
struct Assumptions {
  std::string name, what;
  leftturn::Profile profile;
  bool curve_limit;  ///< false: the lateral limit at its largest (no curve-speed limit below v_ref)
};

const Assumptions kAssumptions[] = {
    {"paper", "the paper's: its actions (-4..4 m/s^2 at once), no curve-speed limit", leftturn::Profile::paper, false},
    {"paper_curve", "the paper's actions with our curve-speed limit (3.5 m/s^2 lateral)", leftturn::Profile::paper, true},
    {"ours", "ours: the comfort profile (jerk-limited, -4..2 m/s^2, the road-geometry path among the candidates)",
     leftturn::Profile::comfort, true},
};

eval::Scenario configured(const eval::Scenario& base, const Assumptions& a, scene::PathFamily paths, std::uint64_t seed,
                          std::uint64_t iterations) {
  eval::Scenario s = base;
  leftturn::apply_profile(a.profile, s.planner, s.intersection.paths);
  if (!a.curve_limit) s.planner.model.lateral_accel_max_mps2 = 15.0;  // the parameter's largest value
  s.planner.paths = paths;
  s.seed = seed;
  s.budget = {iterations, 0.0};
  return s;
}

struct Run {
  sim::EpisodeResult result;
  std::optional<double> ttp_s;
};

/// The three planners of each set: the CTP paths, the road-geometry baseline (its ego waits where
/// its path's first conflict begins) and the paper's baseline (the same path, waiting at its stop line).
constexpr scene::PathFamily kFamilies[] = {scene::PathFamily::ctp, scene::PathFamily::baseline, scene::PathFamily::stop_line};
constexpr const char* kFamilyNames[] = {"CTP", "baseline", "stop-line baseline"};
constexpr std::size_t kNumFamilies = 3;

/// The marching ratio and the speed of the three planners under one set of assumptions (seed 1).
/// Appends to `march` and `speed`: the two rows of the figure, one column per set of assumptions.
void add_panels(const Assumptions& a, const std::array<Run, kNumFamilies>& runs, std::vector<viz::Panel>& marches,
                std::vector<viz::Panel>& speeds) {
  viz::Panel march{"marching ratio, " + a.name, std::nullopt, std::nullopt, {}, {}};
  viz::Panel speed{"speed m/s, " + a.name, 0.0, std::nullopt, {}, {}};
  for (std::size_t k = 0; k < kNumFamilies; ++k) {
    const Run& r = runs[k];
    viz::Series m{fmt::format("{}, {}", kFamilyNames[k], r.ttp_s ? fmt::format("{:.2f} s", *r.ttp_s) : "no pass"), {}, {},
                  viz::Stroke{viz::palette(k), 2.0}};
    viz::Series v{kFamilyNames[k], {}, {}, viz::Stroke{viz::palette(k), 2.0}};
    for (const sim::StepRecord& st : r.result.steps) {
      m.x.push_back(st.t_s);
      m.y.push_back(st.march_ratio);
      v.x.push_back(st.t_s);
      v.y.push_back(st.ego_v_mps);
    }
    march.series.push_back(m);
    speed.series.push_back(v);
  }
  marches.push_back(march);
  speeds.push_back(speed);
}

int run_paper_figures(const PaperFiguresOptions& o) {
  if (o.seeds < 1 || o.seeds > 100) throw InvalidInputError("--seeds " + std::to_string(o.seeds) + ": expected 1 to 100");
  const eval::Scenario base = io::load_scenario_file(o.scenario);
  const OutputDir out(o.out, {"fig7_8.png", "paper_figures.md"}, {o.scenario});  // locked, inputs kept
  const std::filesystem::path& dir = out.path();
  viz::FigureSpec fig{"Fig. 7 and 8 of the paper: " + base.name + " (seed 1), under the paper's assumptions and ours", "time, s",
                      0.0, std::nullopt, 1500, 300, {}};
  std::string md = fmt::format("# Fig. 7 and 8: {}\n\n`ctp paper-figures {} --out {} --iterations {} --seeds {}`; time to pass, mean over "
                               "seeds 1 to {}; gain: the baseline path's minus the CTP paths'.\n\n",
                               base.name, o.scenario, o.out, o.iterations, o.seeds, o.seeds);
  md += "| assumptions | CTP paths s | baseline path s | gain s | stop-line baseline s | gain s | passes (CTP / baseline / stop line) "
        "|\n|---|---:|---:|---:|---:|---:|---:|\n";
  std::vector<double> gains, stop_gains;
  std::vector<viz::Panel> marches, speeds;
  for (const Assumptions& a : kAssumptions) {
    std::array<std::vector<double>, kNumFamilies> t;
    std::array<Run, kNumFamilies> first;
    for (std::uint64_t seed = 1; seed <= o.seeds; ++seed) {
      for (std::size_t k = 0; k < kNumFamilies; ++k) {
        Run r;
        r.result = eval::run_scenario(configured(base, a, kFamilies[k], seed, o.iterations));
        if (r.result.metrics.outcome == sim::Outcome::goal) r.ttp_s = r.result.metrics.time_to_pass_s;
        if (r.ttp_s) t[k].push_back(*r.ttp_s);
        if (seed == 1) first[k] = std::move(r);
      }
    }
    add_panels(a, first, marches, speeds);
    gains.push_back(ctp::mean(t[1]) - ctp::mean(t[0]));
    stop_gains.push_back(ctp::mean(t[2]) - ctp::mean(t[0]));
    md += fmt::format("| {} ({}) | {:.2f} | {:.2f} | {:+.2f} | {:.2f} | {:+.2f} | {} / {} / {} of {} |\n", a.name, a.what, ctp::mean(t[0]),
                      ctp::mean(t[1]), gains.back(), ctp::mean(t[2]), stop_gains.back(), t[0].size(), t[1].size(), t[2].size(), o.seeds);
  }
  md += fmt::format("\nWhat each assumption is worth (the change of the gain over the road-geometry baseline): our curve-speed limit "
                    "{:+.2f} s; then our actions, controller and path set (the comfort profile) {:+.2f} s. A baseline that waits at "
                    "its stop line (the paper's) instead of at its path's first conflict: {:+.2f} s of gain under the paper's "
                    "assumptions. The paper reports a gain of about 1.5 s.\n",
                    gains[1] - gains[0], gains[2] - gains[1], stop_gains[0] - gains[0]);
  fig.panels = marches;  // row 1: Fig. 7 under each set of assumptions, side by side; row 2: Fig. 8
  fig.panels.insert(fig.panels.end(), speeds.begin(), speeds.end());
  viz::write_chart(fig, (dir / "fig7_8.png").string(), "", static_cast<int>(marches.size()));
  write_text(dir / "paper_figures.md", md);
  std::cout << md << "wrote " << (dir / "fig7_8.png").string() << " and paper_figures.md\n";
  return 0;
}

}  // namespace

Runner register_paper_figures(CLI::App& app) {
  auto o = std::make_shared<PaperFiguresOptions>();
  app.add_option("scenario", o->scenario, "Scenario file (YAML); the paper's case by default")->check(CLI::ExistingFile)->capture_default_str();
  app.add_option("--out", o->out, "Output directory")->required();
  app.add_option("--iterations", o->iterations, "Iterations per decision")->transform(unsigned_number())->capture_default_str();
  app.add_option("--seeds", o->seeds, "Seeds 1 to N per planner and assumptions")->transform(unsigned_number())->capture_default_str();
  return [o] { return run_paper_figures(*o); };
}

}  // namespace ctp::app
