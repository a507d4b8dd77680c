// ctp params: the reference of every parameter of scenario, intersection and sweep files, from the
// declarations the readers use (so the tables cannot disagree with what is read and checked).

#include <iostream>
#include <string>

#include "commands.h"
#include "ctp/common/params_doc.h"
#include "ctp/eval/scenario.h"
#include "ctp/eval/sweep.h"

namespace ctp::app {

namespace {

/// A row for a key its section's reader handles itself (a file name, a list of sections).
std::string row(const std::string& key, const std::string& unit, const std::string& def, const std::string& allowed,
                const std::string& doc) {
  return "| `" + key + "` | " + unit + " | " + def + " | " + allowed + " | " + doc + " |\n";
}

template <typename S>
std::string table(const S& defaults, const std::string& prefix, const std::string& extra_rows = "") {
  params::MarkdownTable t(prefix);
  const_cast<S&>(defaults).describe(t);
  return params::MarkdownTable::header() + t.rows() + extra_rows + "\n";
}

std::string scenario_tables() {
  const eval::Scenario s;
  std::string out = "### Scenario files\n\n";
  out += "`name` (text, default `scenario`) and `intersection` (an intersection file, relative to the scenario; an inline "
         "intersection; or `{map: FILE.osm, movement: S>E, route_beyond_m: 30}`, a Lanelet2 map's movement, route_beyond_m "
         "5 to 500 m).\n\n";
  out += "#### `ego`\n\n" + table(s.ego, "ego");
  out += "#### `oncoming` (a list of at most 8 vehicles)\n\n" +
         table(sim::OncomingSpec{}, "oncoming[]",
               row("oncoming[].approach", "", "north", "north, east, south or west (not the ego's); on a map also the map's name of an approach",
                   "the arm it arrives on"));
  intersection::PathParams paths;
  params::MarkdownTable ratios("planner");
  params::Only<params::MarkdownTable> only("ratios", ratios);
  paths.describe(only);
  out += "#### `planner`\n\n" +
         table(s.planner, "planner",
               ratios.rows() +
                   row("planner.paths_file", "", "unset", "a file with a `paths:` section (as `ctp analyze-ctp` writes)",
                       "path parameters over the intersection's (ratios given here override them)") +
                   row("planner.profile", "", "comfort", "comfort or paper",
                       "a set of values applied first (the other fields given override it): comfort, the defaults (within "
                       "nuPlan's comfort bounds: jerk-limited motion, actions -4 to 2 m/s^2, paths.transition_m 3, yaw bounds, "
                       "emergency braking, the shield's comfort rules, the road-geometry path among the candidates and path "
                       "choice at its CTP); paper, the paper's planner (actions -4 to 4 m/s^2 applied at once, line-arc-line "
                       "paths at the ratios alone, the paper's shield) for reproducing the paper (docs/planner.md)"));
  out += "#### `planner.budget` (per decision; whichever limit is reached first)\n\n" + table(s.budget, "planner.budget");
  out += "#### `run`\n\n" + table(s.world, "run", row("run.seed", "", "1", "0 to 2^64 - 1", "seeds the planner and the world's behaviours"));
  return out;
}

std::string intersection_tables() {
  intersection::IntersectionSpec x;
  std::string out = "### Intersection files\n\n" + table(x, "");
  out += "#### `arms.north`, `arms.east`, `arms.south`, `arms.west` (and `arms.all`, under each of them)\n\n" +
         table(intersection::ArmSpec{}, "arms.<arm>");
  intersection::EgoLaneSection ego{x};
  out += "#### `ego`\n\n" + table(ego, "ego");
  out += "#### `paths`\n\n" + table(x.paths, "paths");
  return out;
}

std::string sweep_tables() {
  const eval::SweepSpec s;
  std::string out = "### Sweep files\n\n" +
                    table(s, "", row("planner", "", "", "a scenario file's `planner` section without `paths`, `solver`, `oracle`, "
                                                        "`told_within_m`, `profile` (chosen per planner) and `ratios`, `paths_file` (per intersection)",
                                     "shared by every planner; `budget` is required") +
                                     row("run", "", "", "a scenario file's `run` section without `seed`", "shared by every episode"));
  out += "#### `planners` (a list of at most 64; the rule fields only for `gap_acceptance` and `cautious`)\n\n" +
         table(eval::PlannerSpec{}, "planners[]");
  out += "#### `scenarios` (a grid's axes, or the values random draws pick from)\n\n" +
         table(s.space, "scenarios",
               row("scenarios.intersections", "", "the shipped default", "a list of at most 256 intersection files, inline intersections or map movements",
                   "the intersections") +
                   row("scenarios.approach", "", "opposite", "opposite, north, east, south or west", "the arm the oncoming vehicles arrive on"));
  return out;
}

}  // namespace

std::string params_markdown() { return scenario_tables() + intersection_tables() + sweep_tables(); }

Runner register_params(CLI::App& /*app*/) {
  return [] {
    std::cout << params_markdown();
    return 0;
  };
}

}  // namespace ctp::app
