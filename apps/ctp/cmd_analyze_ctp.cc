// ctp analyze-ctp: the paper's CTP validation (Section II.A.2, Fig. 3) on recorded INTERACTION
// tracks and their Lanelet2 map. The analysis lives in ctp_interaction (the map's junctions and
// turns in ctp_maps); this file parses flags, writes the files and draws fig3.

#include <fmt/format.h>

#include <chrono>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "commands.h"
#include "ctp/figures/map_figure.h"
#include "ctp/interaction/ctp_analysis.h"
#include "ctp/maps/lanelet_map.h"
#include "ctp/viz/canvas.h"
#include "output.h"
#include "recording_input.h"

namespace ctp::app {

namespace {

struct AnalyzeOptions : RecordingOptions {
  interaction::AnalysisParams params;
};

std::string file_safe(const std::string& movement) {
  std::string s;
  for (char c : movement) {
    if (c == '>') {
      s += "_to_";
    } else if (c == ':') {
      s += '_';
    } else {
      s += c;
    }
  }
  return s;
}

void draw_fig3(const std::filesystem::path& dir, const maps::LaneletMap& map,
               const std::vector<interaction::Track>& tracks, const interaction::CtpAnalysis& a) {
  using geometry::Vec2;
  viz::Bounds b = figures::junction_bounds(map, a.junctions);
  b.pad(18.0);
  auto inside = [&](Vec2 p) { return p.x >= b.min_x && p.x <= b.max_x && p.y >= b.min_y && p.y <= b.max_y; };
  viz::Canvas c(b, 1100);
  c.fill_background(viz::Color::hex(0xffffff));
  figures::draw_lanelet_map(c, map);
  const viz::Stroke green{viz::Color::hex(0x2ca02c, 0.35), 1.0, {}};
  for (const auto& lt : a.turns) {
    const auto& s = tracks[lt.track].samples;
    std::vector<Vec2> pts;
    for (const auto& smp : s) {
      if (inside(smp.position)) pts.push_back(smp.position);
    }
    if (pts.size() >= 2) c.polyline(pts, green);
  }
  for (const auto& p : a.points) c.circle(p.onset, 2.2, viz::Color::hex(0x1f3b73, 0.75));
  for (const auto& mt : a.map_turns) {
    if (!mt.zone) continue;
    c.circle(mt.zone->A, 4.0, std::nullopt, viz::Stroke{viz::Color::hex(0xff7f0e), 2.0, {}});
    c.text(mt.zone->A, "A " + mt.movement.name, 11.0, viz::Color::hex(0xb35900), viz::Anchor::left, {6.0, -6.0});
  }
  for (const auto& m : a.movements) {
    for (std::size_t i = 0; i < m.clusters.size(); ++i) {
      const auto& cl = m.clusters[i];
      c.circle(cl.centre_position, 6.5, viz::Color::hex(0xd62728), viz::Stroke{viz::Color::hex(0x000000), 1.0, {}});
      c.text(cl.centre_position, fmt::format("{:.2f}", cl.centre_ratio), 11.0, viz::Color::hex(0xd62728),
             viz::Anchor::left, {8.0, 10.0});
    }
  }
  c.text_px({c.width_px() / 2.0, 18.0}, "Turn onsets of recorded left turns and their k-means centres (critical ratios)",
            15.0, viz::Color::hex(0x000000), viz::Anchor::centre, true);
  c.legend({{"left-turn trajectories", {viz::Color::hex(0x2ca02c), 2.0, {}}, false},
            {"turn onsets", {viz::Color::hex(0x1f3b73), 2.0, {}}, true},
            {"cluster centres (ratio c = l / L)", {viz::Color::hex(0xd62728), 2.0, {}}, true},
            {"A: start of the turn (stop line)", {viz::Color::hex(0xff7f0e), 2.0, {}}, true},
            {"stop lines", {viz::Color::hex(0x202020), 3.0, {}}, false}},
           {12.0, 36.0});
  c.write_png((dir / "fig3.png").string());
  c.write_svg((dir / "fig3.svg").string());
}

int run_analyze(const AnalyzeOptions& o) {
  using clock = std::chrono::steady_clock;
  o.params.validate();
  const auto t0 = clock::now();
  const std::vector<std::string> outputs = {"turn_points.csv", "clusters.json", "fig3.png", "fig3.svg"};
  const Recording rec = load_recording(o, outputs);
  const maps::LaneletMap& map = rec.map;
  const std::vector<interaction::Track>& tracks = rec.tracks;
  const auto t1 = clock::now();
  const OutputDir out(o.out, outputs, rec.inputs);
  const std::filesystem::path& dir = out.path();
  interaction::CtpAnalysis a = interaction::analyze_ctp(map, tracks, o.params);
  interaction::write_turn_points_csv((dir / "turn_points.csv").string(), a.points);
  interaction::write_clusters_json((dir / "clusters.json").string(), a, o.params, o.map, o.tracks);
  std::vector<std::string> params_written;
  for (const auto& m : a.movements) {
    if (!m.clustered) continue;
    std::string why;
    const std::string name = "ratios_" + file_safe(m.name) + ".yaml";
    if (interaction::write_ratio_params((dir / name).string(), m, &why)) {
      params_written.push_back(name);
    } else {
      std::cout << fmt::format("  {}: no planner parameter file ({})\n", m.name, why);
    }
  }
  if (!o.no_figure) draw_fig3(dir, map, tracks, a);
  const auto t2 = clock::now();
  const double load_s = std::chrono::duration<double>(t1 - t0).count();
  const double total_s = std::chrono::duration<double>(t2 - t0).count();

  std::cout << fmt::format("map {}: {} lanelets, {} intersection(s)\n", o.map, map.lanelets.size(), a.junctions.size());
  for (const auto& junction : a.junctions) {
    std::string ap, ex;
    for (const auto& e : junction.approaches) ap += " " + e.name;
    for (const auto& e : junction.exits) ex += " " + e.name;
    std::cout << fmt::format("  intersection {} ({}; {} area lanelets): approaches{}; exits{}\n", junction.index,
                             junction.control.empty() ? "no regulatory element" : junction.control,
                             junction.area.size(), ap, ex);
  }
  std::cout << fmt::format("tracks: {} in {} file(s), {} positions, {} inside a lanelet ({:.1f} %)\n", tracks.size(),
                           rec.track_files.size(), a.coverage.positions, a.coverage.inside, 100.0 * a.coverage.fraction());
  std::cout << "movements (tracks):";
  for (const auto& mc : a.movement_counts) std::cout << fmt::format(" {} {} {};", mc.name, to_string(mc.kind), mc.tracks);
  std::cout << "\n";
  for (const auto& m : a.movements) std::cout << "  " << m.summary << "\n";
  std::cout << fmt::format("time: loading {:.2f} s, analysis {:.2f} s, total with output {:.2f} s\n", load_s, a.seconds,
                           total_s);
  std::cout << fmt::format("wrote {}/turn_points.csv, clusters.json{}", dir.string(), o.no_figure ? "" : ", fig3.png, fig3.svg");
  for (const auto& p : params_written) std::cout << ", " << p;
  std::cout << "\n";
  return 0;
}

}  // namespace

Runner register_analyze_ctp(CLI::App& app) {
  auto o = std::make_shared<AnalyzeOptions>();
  auto& p = o->params;
  add_recording_inputs(app, *o);
  app.add_option("--k", p.k, "Clusters reported as critical ratios")->capture_default_str()->transform(integer_number());
  app.add_option("--k-max", p.k_max, "The fit is reported for every k from 1 to this")->capture_default_str()->transform(integer_number());
  app.add_option("--seed", p.seed, "Seed of k-means++ and the bootstrap")->capture_default_str()->transform(unsigned_number());
  app.add_option("--restarts", p.restarts, "k-means++ seedings per fit")->capture_default_str()->transform(integer_number());
  app.add_option("--bootstrap", p.bootstrap_samples, "Bootstrap resamples for the intervals")->capture_default_str()->transform(integer_number());
  app.add_option("--confidence", p.confidence, "Level of the bootstrap intervals")->capture_default_str();
  app.add_option("--evenness-tolerance", p.evenness_tolerance, "Gaps within this fraction of their mean count as even")
      ->capture_default_str();
  app.add_option("--min-onsets", p.min_onsets, "Movements with fewer onsets are not clustered")->capture_default_str()->transform(integer_number());
  add_named_option(app, "--feature", p.feature, "What k-means clusters: position (as the paper) or ratio");
  add_named_option(app, "--signal", p.onset.signal, "Onset signal: yaw_rate or curvature");
  app.add_option("--yaw-rate-threshold", p.onset.yaw_rate_threshold_radps, "Hard steering above this yaw rate, rad/s")
      ->capture_default_str();
  app.add_option("--curvature-threshold", p.onset.curvature_threshold_1pm, "Hard steering above this curvature, 1/m")
      ->capture_default_str();
  app.add_option("--smoothing", p.onset.smoothing_window_s, "Heading moving-average window, s")->capture_default_str();
  app.add_option("--search-before-entry", p.onset.search_before_entry_m,
                 "The onset search starts this much travel before the entry gate, m")
      ->capture_default_str();
  add_projection_and_figure(app, *o, "Do not draw fig3");
  return [o] { return run_analyze(*o); };
}

}  // namespace ctp::app
