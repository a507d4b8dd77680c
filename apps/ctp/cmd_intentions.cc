// ctp intentions: the planner's intention filter on recorded drivers. The evaluation lives in
// ctp_interaction (intention_eval.h); this file parses flags, writes the files and draws the figures.

#include <fmt/format.h>

#include <chrono>
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "commands.h"
#include "ctp/common/params_json.h"
#include "ctp/figures/map_figure.h"
#include "ctp/interaction/intention_eval.h"
#include "ctp/maps/lanelet_map.h"
#include "ctp/viz/chart.h"
#include "output.h"
#include "recording_input.h"

namespace ctp::app {

namespace {

struct IntentionsOptions : RecordingOptions {
  leftturn::FilterParams filter;
  interaction::IntentionEvalParams params;
};

const std::array<viz::Stroke, interaction::kNumPredictors> kStrokes{
    viz::Stroke{viz::Color::hex(0x1f77b4), 2.5, {}}, viz::Stroke{viz::Color::hex(0x7f7f7f), 2.0, {6.0, 4.0}},
    viz::Stroke{viz::Color::hex(0xff7f0e), 2.0, {}}};
const std::array<const char*, interaction::kNumPredictors> kLabels{"filter (the planner's)", "prior", "nearest route"};

/// Accuracy and log loss of the three predictors along one axis (x: -distance, or -time, so that
/// the vehicle moves left to right and the stop line is at 0).
void draw_scores(const interaction::IntentionEvaluation& e, interaction::CheckpointAxis axis, const std::string& title,
                 const std::filesystem::path& png, const std::filesystem::path& svg) {
  viz::FigureSpec fig;
  fig.title = title;
  fig.x_label = axis == interaction::CheckpointAxis::distance ? "position relative to the stop line, m (negative: before it)"
                                                              : "time relative to crossing the stop line, s";
  const bool dist = axis == interaction::CheckpointAxis::distance;
  fig.x_min = dist ? -40.0 : -8.0;
  fig.x_max = dist ? 10.0 : 0.0;
  viz::Panel acc{"accuracy (true exit most probable)", 0.0, 1.0, {}, {{0.0, "stop line"}}};
  viz::Panel loss{"log loss, nats", 0.0, std::nullopt, {}, {{0.0, "stop line"}}};
  for (int q = 0; q < interaction::kNumPredictors; ++q) {
    viz::Series a{kLabels[static_cast<std::size_t>(q)], {}, {}, kStrokes[static_cast<std::size_t>(q)], false};
    viz::Series l = a;
    for (const auto& s : e.scores) {
      if (s.checkpoint.axis != axis || s.vehicles == 0) continue;
      a.x.push_back(-s.checkpoint.at);
      a.y.push_back(s.score[static_cast<std::size_t>(q)].accuracy);
      l.x.push_back(-s.checkpoint.at);
      l.y.push_back(s.score[static_cast<std::size_t>(q)].log_loss);
    }
    acc.series.push_back(std::move(a));
    loss.series.push_back(std::move(l));
  }
  acc.series.push_back({"90 % target", {*fig.x_min, *fig.x_max}, {0.9, 0.9}, viz::Stroke{viz::Color::hex(0x2ca02c), 1.0, {3.0, 3.0}}, false});
  fig.panels = {acc, loss};
  viz::write_chart(fig, png.string(), svg.string());
}

/// Reliability at the stop line: observed frequency against mean predicted probability per bin.
void draw_reliability(const interaction::IntentionEvaluation& e, const std::filesystem::path& png) {
  viz::FigureSpec fig;
  fig.title = "Calibration at the stop line (every vehicle and possible exit, 10 bins)";
  fig.x_label = "predicted probability";
  fig.x_min = 0.0;
  fig.x_max = 1.0;
  fig.panel_height_px = 420;
  viz::Panel p{"observed frequency", 0.0, 1.0, {}, {}};
  p.series.push_back({"perfect calibration", {0.0, 1.0}, {0.0, 1.0}, viz::Stroke{viz::Color::hex(0x000000), 1.0, {3.0, 3.0}}, false});
  for (int q = 0; q < interaction::kNumPredictors; ++q) {
    const auto bins = interaction::reliability_bins(
        interaction::outcomes_at(e.vehicles, {interaction::CheckpointAxis::distance, 0.0}, static_cast<interaction::Predictor>(q)), 10);
    viz::Series s{kLabels[static_cast<std::size_t>(q)], {}, {}, kStrokes[static_cast<std::size_t>(q)], false};
    for (const auto& b : bins) {
      if (b.count == 0) continue;
      s.x.push_back(b.mean_p);
      s.y.push_back(b.frequency);
    }
    p.series.push_back(std::move(s));
  }
  fig.panels = {p};
  viz::write_chart(fig, png.string());
}

/// The map, the routes each approach's vehicles were observed on, and their recorded paths from
/// where they were first observed to their exit, coloured by their true exit: where the routes are
/// not where the drivers go, the filter's evidence misleads it.
void draw_routes(const maps::LaneletMap& map, const std::vector<interaction::Track>& tracks,
                 const interaction::IntentionEvaluation& e, const std::filesystem::path& dir) {
  viz::Bounds b = figures::junction_bounds(map, e.junctions);
  b.pad(15.0);
  viz::Canvas c(b, 1100);
  c.fill_background(viz::Color::hex(0xffffff));
  figures::draw_lanelet_map(c, map);
  const std::array<viz::Color, 3> colour{viz::Color::hex(0xd62728), viz::Color::hex(0x1f77b4), viz::Color::hex(0x2ca02c)};
  for (const auto& v : e.vehicles) {
    const auto& s = tracks[v.track].samples;
    std::vector<geometry::Vec2> pts;
    for (std::size_t j = v.snapshots.front().sample; j <= v.snapshots.back().sample && j < s.size(); ++j) pts.push_back(s[j].position);
    if (pts.size() >= 2) c.polyline(pts, {colour[static_cast<std::size_t>(v.truth)].with_alpha(0.12), 1.0, {}});
  }
  for (const auto& a : e.approaches) {
    for (const auto& lane : a.routes) {
      for (std::size_t k = 0; k < lane.size(); ++k) {
        if (!lane[k]) continue;
        std::vector<geometry::Vec2> pts;
        for (double s = -20.0; s <= lane[k]->length_m(); s += 0.5) pts.push_back(lane[k]->point_at(s));
        c.polyline(pts, {viz::Color::hex(0x000000), 3.2, {}});
        c.polyline(pts, {colour[k], 1.8, {}});
      }
    }
    for (const auto& r : a.routes.empty() ? decltype(a.routes)::value_type{} : a.routes.front()) {
      if (!r) continue;
      c.text(r->point_at(-15.0), a.approach + " (on " + a.movement + ")", 12.0, viz::Color::hex(0x000000));
      break;
    }
  }
  c.text_px({c.width_px() / 2.0, 18.0}, "Routes the filter was given (bold) and the recorded paths (faint), by true exit", 15.0,
            viz::Color::hex(0x000000), viz::Anchor::centre, true);
  c.legend({{"left", {colour[0], 2.0, {}}, false}, {"straight", {colour[1], 2.0, {}}, false}, {"right", {colour[2], 2.0, {}}, false}},
           {12.0, 36.0});
  c.write_png((dir / "routes.png").string());
}

int run_intentions(const IntentionsOptions& o) {
  using clock = std::chrono::steady_clock;
  o.params.validate();
  o.filter.validate();
  const auto t0 = clock::now();
  const std::vector<std::string> outputs = {"intentions.csv",      "scores.csv",      "summary.md", "params.json",
                                            "intentions.png",      "intentions.svg",  "intentions_time.png",
                                            "reliability.png",     "routes.png"};
  const Recording rec = load_recording(o, outputs);
  const maps::LaneletMap& map = rec.map;
  const std::vector<interaction::Track>& tracks = rec.tracks;
  const OutputDir out(o.out, outputs, rec.inputs);
  const std::filesystem::path& dir = out.path();
  const interaction::IntentionEvaluation e = interaction::evaluate_intentions(map, tracks, o.filter, o.params);
  interaction::write_intentions_csv((dir / "intentions.csv").string(), e, tracks);
  interaction::write_scores_csv((dir / "scores.csv").string(), e);
  const std::string md = interaction::intentions_summary_md(e, o.filter, o.params, o.map);
  interaction::write_atomically((dir / "summary.md").string(), md);
  nlohmann::json pj;
  pj["map"] = o.map;
  pj["tracks"] = o.tracks;
  pj["filter"] = params::params_json(o.filter);
  pj["intentions"] = params::params_json(o.params);
  interaction::write_atomically((dir / "params.json").string(), pj.dump(2) + "\n");
  if (!o.no_figure) {
    const std::string name = std::filesystem::path(o.map).stem().string();
    draw_scores(e, interaction::CheckpointAxis::distance, "Intention prediction on recorded drivers, " + name + ": by distance",
                dir / "intentions.png", dir / "intentions.svg");
    draw_scores(e, interaction::CheckpointAxis::time, "Intention prediction on recorded drivers, " + name + ": by time",
                dir / "intentions_time.png", "");
    draw_reliability(e, dir / "reliability.png");
    draw_routes(map, tracks, e, dir);
  }
  const double total_s = std::chrono::duration<double>(clock::now() - t0).count();
  std::cout << md.substr(0, md.find("## By distance"));
  std::cout << fmt::format("time: evaluation {:.2f} s, total {:.2f} s\n", e.seconds, total_s);
  std::cout << fmt::format("wrote {}/intentions.csv, scores.csv, summary.md, params.json{}\n", dir.string(),
                           o.no_figure ? "" : ", intentions.png, intentions.svg, intentions_time.png, reliability.png, routes.png");
  return 0;
}

}  // namespace

Runner register_intentions(CLI::App& app) {
  auto o = std::make_shared<IntentionsOptions>();
  auto& f = o->filter;
  auto& p = o->params;
  add_recording_inputs(app, *o);
  app.add_option("--lateral-sigma", f.lateral_sigma_m, "Filter: spread of the observed position around a route, m (planner.filter.lateral_sigma_m)")
      ->capture_default_str()
      ->check(finite_number(0.01, 10.0));
  app.add_option("--switch-prob", f.switch_prob, "Filter: probability per step that the intention changes (planner.filter.switch_prob)")
      ->capture_default_str()
      ->check(finite_number(0.0, 0.5));
  app.add_option("--min-prob", f.min_prob, "Filter: no possible intention falls below this (planner.filter.min_prob)")
      ->capture_default_str()
      ->check(finite_number(0.0, 0.1));
  add_named_option(app, "--routes", p.routes,
                   "Routes given to the filter and the nearest-route baseline: site (the planner's) or lane (those of the entry lane the vehicle is in)");
  app.add_option("--observe-step", p.observe_step_s, "Observation period, s (the planner's decision period)")
      ->capture_default_str()
      ->check(finite_number(0.1, 5.0));
  app.add_option("--start-distance", p.start_distance_m, "Observation starts this far before the stop line, m")
      ->capture_default_str()
      ->check(finite_number(1.0, 500.0));
  app.add_option("--nearest-lateral-sigma", p.nearest_lateral_sigma_m, "Nearest-route baseline: lateral spread, m")
      ->capture_default_str()
      ->check(finite_number(0.01, 10.0));
  app.add_option("--nearest-heading-sigma", p.nearest_heading_sigma_rad, "Nearest-route baseline: heading spread, rad")
      ->capture_default_str()
      ->check(finite_number(0.01, 3.2));
  app.add_option("--prior-pseudo-count", p.prior_pseudo_count, "Prior: added to every possible exit's count")
      ->capture_default_str()
      ->check(finite_number(0.0, 1000.0));
  app.add_option_function<std::vector<double>>(
         "--filter-prior",
         [&p](const std::vector<double>& w) {
           p.filter_prior_left = w[0];
           p.filter_prior_straight = w[1];
           p.filter_prior_right = w[2];
         },
         "The filter's prior weights of left, straight and right, e.g. 0.24,0.62,0.13 (default 1,1,1: the planner's uniform prior)")
      ->expected(3)
      ->delimiter(',')
      ->check(finite_number(1e-6, 1e6));
  add_projection_and_figure(app, *o, "Do not draw the figures");
  return [o] { return run_intentions(*o); };
}

}  // namespace ctp::app
