#pragma once
/// Sweep files (YAML): format in docs/evaluation.md.

#include <string>

#include "ctp/eval/sweep.h"
#include "ctp/io/yaml_reader.h"

namespace ctp::io {

/// Strict parse (unknown fields and impossible values throw InvalidInputError with file:line:col);
/// `base_dir` resolves relative intersection files and maps.
eval::SweepSpec parse_sweep(const YamlValue& root, const std::string& base_dir);
eval::SweepSpec load_sweep_file(const std::string& path);

}  // namespace ctp::io
