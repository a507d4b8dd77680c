#pragma once
/// Intersection files (YAML): format in docs/intersection.md.

#include <string>

#include "ctp/intersection/intersection.h"
#include "ctp/io/yaml_reader.h"

namespace ctp::io {

/// Reads an intersection description from a YAML map (a whole file, or a section of a scenario
/// file). Unknown fields, wrong types and impossible values throw InvalidInputError naming the
/// file, line, field and expectation. The result has passed IntersectionSpec::validate().
intersection::IntersectionSpec parse_intersection(const YamlValue& root);

/// Reads and validates an intersection file (including the checks of the Intersection
/// constructor, such as stop lines outside the crossing road).
intersection::IntersectionSpec load_intersection_file(const std::string& path);

/// The spec written back as YAML in the same format, every field resolved (stop lines included).
std::string to_yaml(const intersection::Intersection& intersection);

/// Reads a `paths:` section (ratios, min_turn_radius_m, goal_beyond_exit_m, conflict_distance_m)
/// over `base`; unknown fields and wrong types throw InvalidInputError. Not validated.
intersection::PathParams parse_path_params(const YamlValue& paths, intersection::PathParams base);

/// A path parameter file: a YAML map holding only a `paths:` section (the `ratios_<movement>.yaml`
/// files of `ctp analyze-ctp`, or an intersection file's section copied alone), over `base`, validated
/// (messages name the file, line and field).
intersection::PathParams load_path_params_file(const std::string& path, intersection::PathParams base = {});

/// Parses "0.2,0.4,0.6" (the --ratios flag); throws InvalidInputError naming `field`.
std::vector<double> parse_ratio_list(const std::string& text, const std::string& field);

}  // namespace ctp::io
