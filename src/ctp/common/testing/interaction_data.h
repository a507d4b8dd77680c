#pragma once
/// For tests and benchmarks only: where the recorded INTERACTION data (maps and tracks) is found.
/// Its licence keeps it out of the repository, so what needs it skips, saying why, without it.

#include <cstdlib>
#include <filesystem>
#include <initializer_list>
#include <string>

#ifndef CTP_SOURCE_DIR
#error "CTP_SOURCE_DIR (the source tree) is defined for the tests and benchmarks (cmake/CtpTargets.cmake)"
#endif

namespace ctp::testing {

/// The dataset's folder interaction_trajgen/ (maps/, recorded_trackfiles/): under $CTP_DATA_DIR
/// when set and not empty, else under ../shared/data beside the source tree.
inline std::filesystem::path interaction_data_dir() {
  if (const char* d = std::getenv("CTP_DATA_DIR"); d != nullptr && *d != '\0') return std::filesystem::path(d) / "interaction_trajgen";
  return std::filesystem::path(CTP_SOURCE_DIR) / ".." / "shared" / "data" / "interaction_trajgen";
}

/// Why what needs `needed` (paths relative to interaction_data_dir()) cannot run: the first of
/// them that does not exist and how to point at the data; empty when they all exist.
inline std::string missing_interaction_data(std::initializer_list<std::filesystem::path> needed) {
  for (const std::filesystem::path& p : needed) {
    const std::filesystem::path full = interaction_data_dir() / p;
    if (!std::filesystem::exists(full)) {
      return "recorded data not found: " + full.string() + " (set CTP_DATA_DIR to the folder holding interaction_trajgen/)";
    }
  }
  return {};
}

}  // namespace ctp::testing
