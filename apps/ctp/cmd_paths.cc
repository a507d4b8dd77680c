// ctp paths: the high-level planner's output for one intersection (paper, Section II.A).

#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>

#include <fmt/format.h>

#include "commands.h"
#include "ctp/common/error.h"
#include "ctp/figures/paths_figure.h"
#include "ctp/intersection/conflict.h"
#include "ctp/io/intersection_file.h"
#include "output.h"

namespace ctp::app {

namespace {

struct PathsOptions {
  std::string intersection;
  std::string ratios;
  std::string out;
  double spacing_m = 0.1;
  bool no_png = false;
};

nlohmann::json xy(geom::Vec2 p) { return nlohmann::json::array({p.x, p.y}); }

int run_paths(const PathsOptions& o) {
  ix::IntersectionSpec spec = o.intersection.empty() ? ix::IntersectionSpec{} : io::load_intersection_file(o.intersection);
  if (!o.ratios.empty()) {
    spec.paths.ratios = io::parse_ratio_list(o.ratios, "--ratios");
    spec.paths.validate("--ratios");
  }
  if (!(o.spacing_m > 0.0)) throw InvalidInputError("--spacing: expected > 0 m");
  const ix::Intersection x{spec};
  const ix::TurnPaths tp = x.ego_paths();
  const std::vector<ix::Route> routes = x.routes();
  const std::filesystem::path dir = prepare_out_dir(o.out);

  // paths.csv: every path sampled from s = 0 (its stop line) to its end.
  {
    CsvFile csv(dir / "paths.csv", "path,s_m,x_m,y_m,heading_rad,curvature_1pm");
    auto write = [&](const std::string& name, const geom::Path& p) {
      for (const geom::PathSample& s : p.sample(o.spacing_m)) {
        csv.row(fmt::format("{},{:.4f},{:.4f},{:.4f},{:.6f},{:.6f}", name, s.s_m, s.point.x, s.point.y, s.heading_rad,
                            s.curvature_1pm));
      }
    };
    for (std::size_t i = 0; i < tp.candidates.size(); ++i) write("ctp" + std::to_string(i + 1), tp.candidates[i]);
    write("baseline", tp.baseline);
    for (const ix::Route& r : routes) write(r.name, r.path);
  }

  // conflicts.csv: every ego path against every route.
  nlohmann::json conflicts = nlohmann::json::array();
  {
    CsvFile csv(dir / "conflicts.csv", "path,route,ego_s_begin_m,ego_s_end_m,other_s_begin_m,other_s_end_m,min_distance_m");
    auto write = [&](const std::string& name, const geom::Path& p) {
      for (const ix::Route& r : routes) {
        for (const ix::ConflictRegion& c : ix::conflict_regions(p, r.path, spec.paths.conflict_distance_m)) {
          csv.row(fmt::format("{},{},{:.4f},{:.4f},{:.4f},{:.4f},{:.4f}", name, r.name, c.ego_s.begin_m, c.ego_s.end_m,
                              c.other_s.begin_m, c.other_s.end_m, c.min_distance_m));
          conflicts.push_back({{"path", name},
                               {"route", r.name},
                               {"ego_s_m", {c.ego_s.begin_m, c.ego_s.end_m}},
                               {"other_s_m", {c.other_s.begin_m, c.other_s.end_m}},
                               {"min_distance_m", c.min_distance_m}});
        }
      }
    };
    for (std::size_t i = 0; i < tp.candidates.size(); ++i) write("ctp" + std::to_string(i + 1), tp.candidates[i]);
    write("baseline", tp.baseline);
  }

  // zone.json
  nlohmann::json z;
  z["intersection"] = spec.name;
  z["traffic"] = std::string(ix::to_string(spec.traffic));
  z["ego_approach"] = std::string(ix::to_string(spec.ego_approach));
  z["L_m"] = tp.zone.L_m;
  z["exit_span_m"] = tp.zone.exit_span_m;
  z["turn_angle_rad"] = tp.zone.turn_angle_rad;
  z["points"] = {{"A", xy(tp.zone.A)}, {"B", xy(tp.zone.B)}, {"C", xy(tp.zone.C)}, {"D", xy(tp.zone.D)}, {"E", xy(tp.zone.E)}};
  z["square"] = nlohmann::json::array();
  for (const auto& p : tp.zone.square) z["square"].push_back(xy(p));
  z["goal"] = xy(tp.goal);
  z["ctps"] = nlohmann::json::array();
  for (std::size_t i = 0; i < tp.ctps.size(); ++i) {
    const ix::Ctp& c = tp.ctps[i];
    z["ctps"].push_back({{"index", c.index},
                         {"ratio", c.ratio},
                         {"distance_m", c.distance_m},
                         {"position", xy(c.position)},
                         {"radius_m", c.radius_m},
                         {"path", "ctp" + std::to_string(c.index)},
                         {"path_length_m", tp.candidates[i].length_m()}});
  }
  z["baseline"] = {{"radius_m", tp.baseline_radius_m}, {"path_length_m", tp.baseline.length_m()}};
  z["routes"] = nlohmann::json::array();
  for (const ix::Route& r : routes) {
    z["routes"].push_back({{"name", r.name},
                           {"approach", std::string(ix::to_string(r.approach))},
                           {"intention", std::string(ix::to_string(r.intention))},
                           {"exit", std::string(ix::to_string(r.exit_arm))},
                           {"entry_lane", r.entry_lane},
                           {"exit_lane", r.exit_lane},
                           {"length_m", r.path.length_m()}});
  }
  z["conflicts"] = conflicts;
  z["parameters"] = {{"ratios", spec.paths.ratios},
                     {"min_turn_radius_m", spec.paths.min_turn_radius_m},
                     {"goal_beyond_exit_m", spec.paths.goal_beyond_exit_m},
                     {"conflict_distance_m", spec.paths.conflict_distance_m}};
  write_text(dir / "zone.json", z.dump(2) + "\n");
  write_text(dir / "intersection.yaml", "# fully resolved input of this run\n" + io::to_yaml(x));

  const auto fig = figures::draw_paths_figure(x, tp, routes);
  fig->write_svg((dir / "paths.svg").string());
  if (!o.no_png) fig->write_png((dir / "paths.png").string());

  std::cout << fmt::format("{}: L = {:.2f} m, {} CTPs", spec.name, tp.zone.L_m, tp.ctps.size());
  for (const ix::Ctp& c : tp.ctps) std::cout << fmt::format(" | ctp{} c={:.2f} l={:.2f} m R={:.2f} m", c.index, c.ratio, c.distance_m, c.radius_m);
  std::cout << fmt::format("\nwrote {}/{{paths.csv, conflicts.csv, zone.json, intersection.yaml, paths.svg{}}}\n",
                           dir.string(), o.no_png ? "" : ", paths.png");
  return 0;
}

}  // namespace

Runner register_paths(CLI::App& app) {
  auto o = std::make_shared<PathsOptions>();
  app.add_option("--intersection", o->intersection, "Intersection file (YAML); default: the built-in default intersection")
      ->check(CLI::ExistingFile);
  app.add_option("--ratios", o->ratios, "Critical ratios, comma-separated and increasing in (0, 1), e.g. 0.2,0.4,0.6");
  app.add_option("--out", o->out, "Output directory")->required();
  app.add_option("--spacing", o->spacing_m, "Sampling step of paths.csv, metres")->capture_default_str();
  app.add_flag("--no-png", o->no_png, "Write the SVG figure only");
  return [o] { return run_paths(*o); };
}

}  // namespace ctp::app
