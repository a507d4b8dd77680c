// ctp paper-figures: the paper's Fig. 7 (marching ratio) and Fig. 8 (speed) of the CTP planner and
// the baseline path behind a straight-going vehicle, under the paper's assumptions and under ours.

#include <fmt/format.h>

#include <filesystem>
#include <iostream>

#include "commands.h"
#include "ctp/common/error.h"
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

/// The marching ratio and the speed of both planners under one set of assumptions (seed 1).
void add_panels(const Assumptions& a, const Run& ours, const Run& base, viz::FigureSpec& fig) {
  viz::Panel march{"marching ratio, " + a.name, std::nullopt, std::nullopt, {}, {}};
  viz::Panel speed{"speed m/s, " + a.name, 0.0, std::nullopt, {}, {}};
  const Run* runs[] = {&base, &ours};
  const char* names[] = {"baseline", "CTP"};
  for (int k = 0; k < 2; ++k) {
    viz::Series m{fmt::format("{}, {}", names[k], runs[k]->ttp_s ? fmt::format("{:.2f} s", *runs[k]->ttp_s) : "no pass"), {}, {},
                  viz::Stroke{viz::palette(static_cast<std::size_t>(k)), 2.0}};
    viz::Series v{names[k], {}, {}, viz::Stroke{viz::palette(static_cast<std::size_t>(k)), 2.0}};
    for (const sim::StepRecord& st : runs[k]->result.steps) {
      m.x.push_back(st.t_s);
      m.y.push_back(st.march_ratio);
      v.x.push_back(st.t_s);
      v.y.push_back(st.ego_v_mps);
    }
    march.series.push_back(m);
    speed.series.push_back(v);
  }
  fig.panels.push_back(march);
  fig.panels.push_back(speed);
}

double mean_of(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x;
  return v.empty() ? 0.0 : s / static_cast<double>(v.size());
}

int run_paper_figures(const PaperFiguresOptions& o) {
  if (o.seeds < 1 || o.seeds > 100) throw InvalidInputError("--seeds " + std::to_string(o.seeds) + ": expected 1 to 100");
  const eval::Scenario base = io::load_scenario_file(o.scenario);
  const OutputDir out(o.out, {"fig7_8.png", "paper_figures.md"}, {o.scenario});  // locked, inputs kept
  const std::filesystem::path& dir = out.path();
  viz::FigureSpec fig{"Fig. 7 and 8 of the paper: " + base.name + " (seed 1), under the paper's assumptions and ours", "time, s",
                      0.0, std::nullopt, 1000, 230, {}};
  std::string md = fmt::format("# Fig. 7 and 8: {}\n\n`ctp paper-figures {} --out {} --iterations {} --seeds {}`; time to pass, mean over "
                               "seeds 1 to {}; gain: the baseline path's minus the CTP paths'.\n\n",
                               base.name, o.scenario, o.out, o.iterations, o.seeds, o.seeds);
  md += "| assumptions | CTP paths s | baseline path s | gain s | passes (CTP / baseline) |\n|---|---:|---:|---:|---:|\n";
  std::vector<double> gains;
  for (const Assumptions& a : kAssumptions) {
    std::vector<double> ours_t, base_t;
    Run first_ours, first_base;
    for (std::uint64_t seed = 1; seed <= o.seeds; ++seed) {
      for (const scene::PathFamily f : {scene::PathFamily::ctp, scene::PathFamily::baseline}) {
        Run r;
        r.result = eval::run_scenario(configured(base, a, f, seed, o.iterations));
        if (r.result.metrics.outcome == sim::Outcome::goal) r.ttp_s = r.result.metrics.time_to_pass_s;
        if (r.ttp_s) (f == scene::PathFamily::ctp ? ours_t : base_t).push_back(*r.ttp_s);
        if (seed == 1) (f == scene::PathFamily::ctp ? first_ours : first_base) = std::move(r);
      }
    }
    add_panels(a, first_ours, first_base, fig);
    gains.push_back(mean_of(base_t) - mean_of(ours_t));
    md += fmt::format("| {} ({}) | {:.2f} | {:.2f} | {:+.2f} | {} / {} of {} |\n", a.name, a.what, mean_of(ours_t), mean_of(base_t),
                      gains.back(), ours_t.size(), base_t.size(), o.seeds);
  }
  md += fmt::format("\nWhat each assumption is worth (the change of the gain): our curve-speed limit {:+.2f} s; then our actions, "
                    "controller and path set (the comfort profile) {:+.2f} s. The paper reports a gain of about 1.5 s.\n",
                    gains[1] - gains[0], gains[2] - gains[1]);
  viz::write_chart(fig, (dir / "fig7_8.png").string());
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
