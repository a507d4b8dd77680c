#pragma once
/// Scenario files (YAML) for `ctp simulate`: format in docs/scenarios.md.

#include <nlohmann/json.hpp>
#include <string>

#include "ctp/io/yaml_reader.h"
#include "ctp/sim/episode.h"

namespace ctp::io {

/// Parses a scenario; `base_dir` resolves a relative `intersection:` file name (or map file). Unknown fields and
/// impossible values throw InvalidInputError naming the file, line, field and expectation.
sim::Scenario parse_scenario(const YamlValue& root, const std::string& base_dir);
sim::Scenario load_scenario_file(const std::string& path);

/// Every parameter of the scenario, resolved (written beside results).
nlohmann::json to_json(const sim::Scenario& s);

/// `${NAME}` and `${NAME:-default}` replaced by the environment variable NAME (or the default when
/// it is unset or empty), as in a scenario's `intersection.map`; throws InvalidInputError naming
/// `where` for an unset variable without a default or a malformed reference.
std::string expand_variables(const std::string& text, const std::string& where);

/// `intersection: {map: FILE.osm, movement: S>E, route_beyond_m: 30}`: a left-turn movement of a
/// Lanelet2 map as an intersection (ix::IntersectionSpec::site); `map` may hold ${VAR} references
/// and is taken relative to `base_dir`. Errors name the file, line and field.
ix::IntersectionSpec parse_map_intersection(const YamlValue& x, const std::string& base_dir);

/// `paths: ctp|baseline` and `solver: abt|pomcp` (scenario and sweep files); other values fail
/// naming the file, line and field.
lt::PathFamily parse_path_family(const YamlValue& v);
lt::SolverKind parse_solver_kind(const YamlValue& v);

/// Parses a planner section (also used by sweep files); `base_dir` resolves a relative `paths_file`.
void parse_planner(const YamlValue& v, sim::Scenario& s, const std::string& base_dir);

}  // namespace ctp::io
