#pragma once
/// Intersection files (YAML): format in docs/intersection.md.

#include <string>

#include "ctp/intersection/intersection.h"
#include "ctp/io/yaml_reader.h"

namespace ctp::io {

/// Reads an intersection description from a YAML map (a whole file, or a section of a scenario
/// file). Unknown fields, wrong types and impossible values throw InvalidInputError naming the
/// file, line, field and expectation. The result has passed IntersectionSpec::validate().
ix::IntersectionSpec parse_intersection(const YamlValue& root);

/// Reads and validates an intersection file (including the checks of the Intersection
/// constructor, such as stop lines outside the crossing road).
ix::IntersectionSpec load_intersection_file(const std::string& path);

/// The spec written back as YAML in the same format, every field resolved (stop lines included).
std::string to_yaml(const ix::Intersection& intersection);

/// Parses "0.2,0.4,0.6" (the --ratios flag); throws InvalidInputError naming `field`.
std::vector<double> parse_ratio_list(const std::string& text, const std::string& field);

}  // namespace ctp::io
