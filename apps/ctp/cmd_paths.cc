// ctp paths: the high-level planner's output for one intersection (paper, Section II.A), either a
// parametric intersection (--intersection) or a left-turn movement of a Lanelet2 map (--map). Both
// modes build the paths with intersection::build_turn_paths and write the same files with the same code.

#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>

#include <tuple>

#include "commands.h"
#include "ctp/replay/catalogue.h"
#include "ctp/common/error.h"
#include "ctp/figures/map_figure.h"
#include "ctp/figures/paths_figure.h"
#include "ctp/intersection/conflict.h"
#include "ctp/io/intersection_file.h"
#include "ctp/maps/map_turns.h"
#include "ctp/maps/traffic_rules.h"
#include "output.h"

namespace ctp::app {

namespace {

struct PathsOptions {
  std::string intersection;
  std::string map;
  std::string movement;
  std::string params_file;
  std::string ratios;
  std::optional<double> min_turn_radius_m;
  std::optional<double> goal_beyond_exit_m;
  std::optional<double> conflict_distance_m;
  std::optional<double> transition_m;
  std::string out;
  double spacing_m = 0.1;
  bool no_png = false;
};

nlohmann::json xy(geometry::Vec2 p) { return nlohmann::json::array({p.x, p.y}); }
nlohmann::json pose(const geometry::Pose2& p) { return nlohmann::json::array({p.position.x, p.position.y, p.heading_rad}); }

/// A route of another vehicle as written (paths.csv, conflicts.csv, zone.json) and drawn.
struct OutRoute {
  std::string name;
  const geometry::Path* path = nullptr;
  intersection::Intention intention = intersection::Intention::straight;
  bool opposite = false;  ///< from the approach the ego turns across (its conflicts are drawn)
  nlohmann::json info;    ///< the mode's description of the route (zone.json "routes")
};

/// The path parameters: `base` (the intersection file's or the defaults), then the --paths file,
/// then --ratios and the single-value flags; validated.
intersection::PathParams resolve_path_params(const PathsOptions& o, intersection::PathParams p) {
  if (!o.params_file.empty()) p = io::load_path_params_file(o.params_file, p);
  if (!o.ratios.empty()) p.ratios = io::parse_ratio_list(o.ratios, "--ratios");
  if (o.min_turn_radius_m) p.min_turn_radius_m = *o.min_turn_radius_m;
  if (o.goal_beyond_exit_m) p.goal_beyond_exit_m = *o.goal_beyond_exit_m;
  if (o.conflict_distance_m) p.conflict_distance_m = *o.conflict_distance_m;
  if (o.transition_m) p.transition_m = *o.transition_m;
  try {
    p.validate("paths");
  } catch (const FieldError& e) {
    // A value a flag gave is named by its flag.
    const std::tuple<const char*, const char*, bool> flags[] = {
        {"paths.ratios", "--ratios", !o.ratios.empty()},
        {"paths.min_turn_radius_m", "--min-turn-radius", o.min_turn_radius_m.has_value()},
        {"paths.goal_beyond_exit_m", "--goal-beyond-exit", o.goal_beyond_exit_m.has_value()},
        {"paths.conflict_distance_m", "--conflict-distance", o.conflict_distance_m.has_value()},
        {"paths.transition_m", "--transition", o.transition_m.has_value()}};
    for (const auto& [field, flag, given] : flags) {
      if (given && e.field().starts_with(field)) throw InvalidInputError(std::string(flag) + ": " + e.what());
    }
    throw;
  }
  return p;
}

std::string path_name(std::size_t i) { return intersection::ctp_path_name(static_cast<int>(i)); }

/// paths.csv, conflicts.csv and zone.json (`zone` holds the mode's own fields, e.g. the
/// intersection or the map and movement).
void write_path_files(const std::filesystem::path& dir, const intersection::TurnPaths& tp, const std::vector<OutRoute>& routes,
                      const intersection::PathParams& params, double spacing_m, nlohmann::json zone) {
  // paths.csv: every path sampled from s = 0 (its stop line) to its end.
  {
    CsvFile csv(dir / "paths.csv", "path,s_m,x_m,y_m,heading_rad,curvature_1pm");
    auto write = [&](const std::string& name, const geometry::Path& p) {
      for (const geometry::PathSample& s : p.sample(spacing_m)) {
        csv.row(fmt::format("{},{:.4f},{:.4f},{:.4f},{:.6f},{:.6f}", name, s.s_m, s.point.x, s.point.y, s.heading_rad,
                            s.curvature_1pm));
      }
    };
    for (std::size_t i = 0; i < tp.candidates.size(); ++i) write(path_name(i), tp.candidates[i]);
    write("baseline", tp.baseline);
    for (const OutRoute& r : routes) write(r.name, *r.path);
    csv.close();
  }

  // conflicts.csv: every ego path against every route.
  nlohmann::json conflicts = nlohmann::json::array();
  {
    CsvFile csv(dir / "conflicts.csv", "path,route,ego_s_begin_m,ego_s_end_m,other_s_begin_m,other_s_end_m,min_distance_m");
    auto write = [&](const std::string& name, const geometry::Path& p) {
      for (const OutRoute& r : routes) {
        for (const intersection::ConflictRegion& c : intersection::conflict_regions(p, *r.path, params.conflict_distance_m)) {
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
    for (std::size_t i = 0; i < tp.candidates.size(); ++i) write(path_name(i), tp.candidates[i]);
    write("baseline", tp.baseline);
    csv.close();
  }

  // zone.json
  nlohmann::json& z = zone;
  z["L_m"] = tp.zone.L_m;
  z["exit_span_m"] = tp.zone.exit_span_m;
  z["turn_angle_rad"] = tp.zone.turn_angle_rad;
  z["points"] = {{"A", xy(tp.zone.A)}, {"B", xy(tp.zone.B)}, {"C", xy(tp.zone.C)}, {"D", xy(tp.zone.D)}, {"E", xy(tp.zone.E)}};
  z["square"] = nlohmann::json::array();
  for (const auto& p : tp.zone.square) z["square"].push_back(xy(p));
  z["goal"] = xy(tp.goal);
  z["ctps"] = nlohmann::json::array();
  for (std::size_t i = 0; i < tp.ctps.size(); ++i) {
    const intersection::Ctp& c = tp.ctps[i];
    z["ctps"].push_back({{"index", c.index},
                         {"ratio", c.ratio},
                         {"distance_m", c.distance_m},
                         {"position", xy(c.position)},
                         {"radius_m", c.radius_m},
                         {"transition_m", c.transition_m},
                         {"path", path_name(i)},
                         {"path_length_m", tp.candidates[i].length_m()}});
  }
  z["baseline"] = {{"radius_m", tp.baseline_radius_m}, {"path_length_m", tp.baseline.length_m()}};
  z["routes"] = nlohmann::json::array();
  for (const OutRoute& r : routes) {
    nlohmann::json j = {{"name", r.name}};
    j.update(r.info);
    j["length_m"] = r.path->length_m();
    z["routes"].push_back(j);
  }
  z["conflicts"] = conflicts;
  z["parameters"] = {{"ratios", params.ratios},
                     {"min_turn_radius_m", params.min_turn_radius_m},
                     {"goal_beyond_exit_m", params.goal_beyond_exit_m},
                     {"conflict_distance_m", params.conflict_distance_m},
                     {"transition_m", params.transition_m}};
  write_text(dir / "zone.json", z.dump(2) + "\n");
}

void write_figure(const std::filesystem::path& dir, const viz::Canvas& fig, bool no_png) {
  fig.write_svg((dir / "paths.svg").string());
  if (!no_png) fig.write_png((dir / "paths.png").string());
}

std::vector<figures::FigureRoute> figure_routes(const std::vector<OutRoute>& routes) {
  std::vector<figures::FigureRoute> out;
  for (const OutRoute& r : routes) out.push_back({r.path, r.intention, r.opposite});
  return out;
}

void print_summary(const std::string& name, const intersection::TurnPaths& tp, const std::filesystem::path& dir,
                   const std::string& extra_files, bool no_png) {
  std::cout << fmt::format("{}: L = {:.2f} m, {} CTPs", name, tp.zone.L_m, tp.ctps.size());
  for (const intersection::Ctp& c : tp.ctps) std::cout << fmt::format(" | ctp{} c={:.2f} l={:.2f} m R={:.2f} m", c.index, c.ratio, c.distance_m, c.radius_m);
  std::cout << fmt::format("\nwrote {}/{{paths.csv, conflicts.csv, zone.json{}, paths.svg{}}}\n", dir.string(), extra_files,
                           no_png ? "" : ", paths.png");
}

/// The files ctp paths writes into --out, and the inputs they must not replace.
const std::vector<std::string> kPathFiles = {"paths.csv", "conflicts.csv", "zone.json", "paths.svg", "paths.png", "intersection.yaml"};
std::vector<std::filesystem::path> path_inputs(const PathsOptions& o) { return {o.intersection, o.params_file, o.map}; }

int run_parametric(const PathsOptions& o) {
  intersection::IntersectionSpec spec = o.intersection.empty() ? intersection::IntersectionSpec{} : io::load_intersection_file(o.intersection);
  spec.paths = resolve_path_params(o, spec.paths);
  // Geometry that cannot be built (a turn radius below the minimum, ...) names where its input
  // came from: the intersection file and the options given over it.
  std::string source = o.intersection;
  {
    std::string over;
    auto add = [&](bool given, const std::string& what) {
      if (given) over += (over.empty() ? "" : ", ") + what;
    };
    add(!o.params_file.empty(), "--paths " + o.params_file);
    add(!o.ratios.empty(), "--ratios");
    add(o.min_turn_radius_m.has_value(), "--min-turn-radius");
    add(o.goal_beyond_exit_m.has_value(), "--goal-beyond-exit");
    add(o.conflict_distance_m.has_value(), "--conflict-distance");
    add(o.transition_m.has_value(), "--transition");
    if (!over.empty()) source = (source.empty() ? "the default intersection" : source) + " with " + over;
  }
  const auto from_file = [&](auto&& build) {
    try {
      return build();
    } catch (const InvalidInputError& e) {
      if (source.empty()) throw;
      throw InvalidInputError(source + ": " + e.what());
    } catch (const GeometryError& e) {
      if (source.empty()) throw;
      throw InvalidInputError(source + ": " + e.what());
    }
  };
  const intersection::Intersection x = from_file([&] { return intersection::Intersection{spec}; });
  const intersection::TurnPaths tp = from_file([&] { return x.ego_paths(); });
  const std::vector<intersection::Route> routes = from_file([&] { return x.routes(); });
  const OutputDir out(o.out, kPathFiles, path_inputs(o));
  const std::filesystem::path& dir = out.path();

  const intersection::Arm opposite = intersection::Intersection::exit_arm(spec.ego_approach, intersection::Intention::straight);
  std::vector<OutRoute> out_routes;
  for (const intersection::Route& r : routes) {
    out_routes.push_back({r.name,
                          &r.path,
                          r.intention,
                          r.approach == opposite,
                          {{"approach", std::string(intersection::to_string(r.approach))},
                           {"intention", std::string(intersection::to_string(r.intention))},
                           {"exit", std::string(intersection::to_string(r.exit_arm))},
                           {"entry_lane", r.entry_lane},
                           {"exit_lane", r.exit_lane}}});
  }
  const nlohmann::json head = {{"intersection", spec.name},
                               {"traffic", std::string(intersection::to_string(spec.traffic))},
                               {"ego_approach", std::string(intersection::to_string(spec.ego_approach))}};
  write_path_files(dir, tp, out_routes, spec.paths, o.spacing_m, head);
  write_text(dir / "intersection.yaml", "# fully resolved input of this run\n" + io::to_yaml(x));
  write_figure(dir, *figures::draw_paths_figure(x, tp, routes), o.no_png);
  print_summary(spec.name, tp, dir, ", intersection.yaml", o.no_png);
  return 0;
}

intersection::Intention intention_of(maps::TurnKind k) {
  switch (k) {
    case maps::TurnKind::kLeft: return intersection::Intention::left;
    case maps::TurnKind::kRight: return intersection::Intention::right;
    default: return intersection::Intention::straight;
  }
}

/// The movement --movement names (the first one listed if none), with its critical zone.
const maps::MapTurn& chosen_turn(const std::vector<maps::MapTurn>& turns, const PathsOptions& o) {
  const maps::MapTurn* turn = &turns.front();
  if (!o.movement.empty()) {
    try {
      turn = &maps::find_map_turn(turns, o.movement);
    } catch (const InvalidInputError& e) {
      throw InvalidInputError("--movement: " + std::string(e.what()) + " (in " + o.map + ")");
    }
  }
  if (!turn->zone) {
    throw InvalidInputError(fmt::format("--map {}: movement {}: {}", o.map, turn->movement.name, turn->zone_error));
  }
  return *turn;
}

intersection::TurnPaths map_turn_paths(const maps::MapTurn& turn, const intersection::PathParams& params,
                                       const PathsOptions& o) {
  try {
    return intersection::build_turn_paths(turn.spec, params);
  } catch (const GeometryError& e) {
    throw InvalidInputError(
        fmt::format("--map {}: movement {} (L = {:.2f} m): {}; set --min-turn-radius, "
                    "--goal-beyond-exit or --ratios (or a --paths file)",
                    o.map, turn.movement.name, turn.zone->L_m, e.what()));
  }
}

/// The oncoming routes that could be built, as written and drawn; the others go to `not_built`.
std::vector<OutRoute> map_out_routes(const std::vector<maps::MapRoute>& map_routes, nlohmann::json& not_built) {
  std::vector<OutRoute> routes;
  for (const maps::MapRoute& r : map_routes) {
    if (!r.path) {
      not_built.push_back({{"name", r.name}, {"error", r.error}});
      continue;
    }
    routes.push_back({r.name,
                      &*r.path,
                      intention_of(r.movement.kind),
                      true,
                      {{"movement", r.movement.name},
                       {"kind", std::string(maps::to_string(r.movement.kind))},
                       {"entry_pose", pose(r.entry)},
                       {"exit_pose", pose(r.exit)}}});
  }
  return routes;
}

/// zone.json's fields of the map mode.
/// The map's lanelet graph and rules, built once per command.
struct MapTopology {
  maps::LaneletGraph graph;
  maps::LaneletRules rules;
};

nlohmann::json map_zone_head(const PathsOptions& o, const maps::LaneletMap& map, const MapTopology& topo, const maps::MapTurns& all,
                             const maps::MapTurn& turn, const nlohmann::json& not_built) {
  const auto lanelet_id = [&](int index) { return index < 0 ? -1 : map.lanelets[static_cast<std::size_t>(index)].id; };
  nlohmann::json names = nlohmann::json::array();
  for (const auto& t : all.turns) names.push_back(t.movement.name);
  const maps::MovementRule rule = maps::movement_rule(map, topo.graph, topo.rules, turn.geometry);
  nlohmann::json rule_json = {{"rule", std::string(maps::to_string(rule.rule))}, {"regulatory_element", rule.regulatory_element},
                              {"lanelet", rule.lanelet}, {"stop_line_s_m", rule.stop_line_s_m}};
  rule_json["stop_line_way"] = rule.stop_line ? nlohmann::json(*rule.stop_line) : nlohmann::json(nullptr);
  return {{"map", o.map},
          {"rule", rule_json},
          {"movement", turn.movement.name},
          {"intersection", turn.junction},
          {"movements", names},
          {"entry_lanelet", lanelet_id(turn.geometry.entry_lanelet)},
          {"exit_lanelet", lanelet_id(turn.geometry.exit_lanelet)},
          {"A_on_stop_line", turn.geometry.on_stop_line},
          {"routes_not_built", not_built}};
}

void print_map_summary(const PathsOptions& o, const maps::LaneletMap& map, const MapTopology& topo, const maps::MapTurns& all,
                       const nlohmann::json& not_built) {
  std::cout << fmt::format("map {}: {} lanelets, {} intersection(s); left-turn movements:", o.map, map.lanelets.size(),
                           all.junctions.size());
  for (const maps::MapTurn& t : all.turns) {
    std::cout << " " << t.movement.name << (t.zone ? fmt::format(" (L = {:.2f} m)", t.zone->L_m) : std::string(" (no zone)"));
  }
  std::cout << "\n";
  for (const maps::MapTurn& t : all.turns) {
    std::cout << fmt::format("  movement {} rule: {}\n", t.movement.name, maps::movement_rule(map, topo.graph, topo.rules, t.geometry).describe());
    if (const std::string why = replay::map_refusal(map, topo.graph, maps::junction_of(all.junctions, t), t); !why.empty()) {
      std::cout << fmt::format("  movement {} refused: {}\n", t.movement.name, why);
    }
  }
  for (const auto& r : not_built) {
    std::cout << fmt::format("  route {} not built: {}\n", r["name"].get<std::string>(), r["error"].get<std::string>());
  }
}

int run_map(const PathsOptions& o) {
  const maps::JunctionParams jp;
  const maps::LaneletMap map = maps::load_lanelet_map(o.map);
  const maps::MapTurns all = maps::find_map_turns(map, jp, "--map " + o.map);
  const maps::MapTurn& turn = chosen_turn(all.turns, o);
  const MapTopology topo{maps::build_lanelet_graph(map, jp.join_tolerance_m), maps::lanelet_rules(map)};
  if (const std::string why = replay::map_refusal(map, topo.graph, maps::junction_of(all.junctions, turn), turn); !why.empty()) {
    throw InvalidInputError(fmt::format("--map {}: movement {} is refused: {}", o.map, turn.movement.name, why));
  }
  const intersection::PathParams params = resolve_path_params(o, intersection::PathParams{});
  const intersection::TurnPaths tp = map_turn_paths(turn, params, o);
  const std::vector<maps::MapRoute> map_routes =
      maps::oncoming_routes(map, maps::junction_of(all.junctions, turn), turn, jp);
  nlohmann::json not_built = nlohmann::json::array();
  const std::vector<OutRoute> routes = map_out_routes(map_routes, not_built);

  const OutputDir out(o.out, kPathFiles, path_inputs(o));
  const std::filesystem::path& dir = out.path();
  write_path_files(dir, tp, routes, params, o.spacing_m, map_zone_head(o, map, topo, all, turn, not_built));
  const std::string caption =
      fmt::format("{} movement {} (intersection {})", std::filesystem::path(o.map).filename().string(),
                  turn.movement.name, turn.junction);
  write_figure(dir,
               *figures::draw_map_paths_figure(map, tp, figure_routes(routes), params.conflict_distance_m, caption),
               o.no_png);
  print_map_summary(o, map, topo, all, not_built);
  print_summary(turn.movement.name, tp, dir, "", o.no_png);
  return 0;
}

int run_paths(const PathsOptions& o) {
  if (!(o.spacing_m > 0.0)) throw InvalidInputError("--spacing: expected > 0 m");
  refuse_overwriting_inputs(o.out, kPathFiles, path_inputs(o));  // before any work
  return o.map.empty() ? run_parametric(o) : run_map(o);
}

}  // namespace

Runner register_paths(CLI::App& app) {
  auto o = std::make_shared<PathsOptions>();
  auto* ix = app.add_option("--intersection", o->intersection,
                            "Intersection file (YAML); default: the built-in default intersection")
                 ->check(CLI::ExistingFile);
  auto* map = app.add_option("--map", o->map, "Lanelet2 map (OSM XML): a left-turn movement of the map instead of an "
                                              "intersection file")
                  ->check(CLI::ExistingFile)
                  ->excludes(ix);
  app.add_option("--movement", o->movement, "Left-turn movement of --map, e.g. S>E; default: the first one listed")
      ->needs(map);
  app.add_option("--paths", o->params_file,
                 "Path parameter file: YAML with a paths: section (ratios, min_turn_radius_m, goal_beyond_exit_m, "
                 "conflict_distance_m), e.g. a ratios_<movement>.yaml of analyze-ctp")
      ->check(CLI::ExistingFile);
  app.add_option("--ratios", o->ratios, "Critical ratios, comma-separated and increasing in [0, 1), e.g. 0.2,0.4,0.6 (0: a CTP at the start of the turn, the baseline's path)");
  app.add_option("--min-turn-radius", o->min_turn_radius_m, "Smallest radius of the ego's paths, m (default 4.5)");
  app.add_option("--goal-beyond-exit", o->goal_beyond_exit_m, "Goal this far past E along the target lane, m (default 10)");
  app.add_option("--conflict-distance", o->conflict_distance_m, "Paths closer than this conflict, m (default 3.2)");
  app.add_option("--transition", o->transition_m, "Clothoid transitions into and out of each arc, m (default 3; 0: the paper's line, arc, line)");
  app.add_option("--out", o->out, "Output directory")->required();
  app.add_option("--spacing", o->spacing_m, "Sampling step of paths.csv, metres")
      ->capture_default_str()
      ->check(CLI::Range(0.001, 10.0));
  app.add_flag("--no-png", o->no_png, "Write the SVG figure only");
  return [o] { return run_paths(*o); };
}

}  // namespace ctp::app
