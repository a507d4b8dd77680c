#pragma once
/// Scenario files (YAML) for `ctp simulate`: format in docs/scenarios.md.

#include <nlohmann/json.hpp>
#include <string>

#include "ctp/io/yaml_reader.h"
#include "ctp/sim/episode.h"

namespace ctp::io {

/// Parses a scenario; `base_dir` resolves a relative `intersection:` file name. Unknown fields and
/// impossible values throw InvalidInputError naming the file, line, field and expectation.
sim::Scenario parse_scenario(const YamlValue& root, const std::string& base_dir);
sim::Scenario load_scenario_file(const std::string& path);

/// Every parameter of the scenario, resolved (written beside results).
nlohmann::json to_json(const sim::Scenario& s);

/// Parses a planner section (also used by sweep files).
void parse_planner(const YamlValue& v, sim::Scenario& s);

}  // namespace ctp::io
