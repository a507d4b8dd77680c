#pragma once
/// Scenario files (YAML) for `ctp simulate`: format in docs/scenarios.md.

#include <string>

#include "ctp/eval/scenario.h"
#include "ctp/io/params_yaml.h"
#include "ctp/io/yaml_reader.h"

namespace ctp::io {

/// Parses a scenario; `base_dir` resolves a relative `intersection:` file name (or map file).
/// Unknown fields and impossible values throw InvalidInputError naming the file, line, field and
/// expectation.
eval::Scenario parse_scenario(const YamlValue& root, const std::string& base_dir);
eval::Scenario load_scenario_file(const std::string& path);

/// `${NAME}` and `${NAME:-default}` replaced by the environment variable NAME (or the default when
/// it is unset or empty), as in a scenario's `intersection.map`; throws InvalidInputError naming
/// `where` for an unset variable without a default or a malformed reference.
std::string expand_variables(const std::string& text, const std::string& where);

/// `intersection: {map: FILE.osm, movement: S>E, route_beyond_m: 30}`: a left-turn movement of a
/// Lanelet2 map as an intersection (intersection::IntersectionSpec::site); `map` may hold ${VAR} references
/// and is taken relative to `base_dir`. Errors name the file, line and field.
intersection::IntersectionSpec parse_map_intersection(const YamlValue& x, const std::string& base_dir);

/// An `intersection:` entry of a scenario or sweep file: a file name, a map movement or an inline
/// intersection.
intersection::IntersectionSpec parse_intersection_entry(const YamlValue& x, const std::string& base_dir);

/// Reads a `planner:` section (also used by sweep files) into `s.planner`, `s.budget` and (for
/// `ratios` and `paths_file`) `s.intersection.paths`, recording where each field was; `base_dir`
/// resolves a relative `paths_file`. Not validated: the caller validates the whole file.
void read_planner(const YamlValue& v, eval::Scenario& s, const std::string& base_dir, FieldLocations& where);

/// The checks of a whole scenario: each section's fields, then that the intersection can be built
/// and holds every vehicle's routes. Throws FieldError (or InvalidInputError, GeometryError).
void validate_scenario(const eval::Scenario& s);

}  // namespace ctp::io
