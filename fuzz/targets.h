#pragma once
// The fuzz targets (docs/evaluation.md, "Fuzzing"): each feeds bytes to one of the tool's parsers.
// The project's errors (ctp::Error: bad input, impossible geometry) are the expected outcome for
// malformed bytes; anything else escaping a parser (std::bad_alloc, std::out_of_range, ...) is a
// bug, and so is a crash, a sanitizer report or a hang. Built twice: into one libFuzzer binary
// per target (fuzz_main.cc, -DCTP_FUZZ=ON with clang) and into ctp_fuzz_replay (replay.cc), which
// runs kept inputs through the same code in the normal build.

#include <span>
#include <string>
#include <string_view>

namespace ctp::fuzz {

struct Target {
  const char* name;
  void (*parse)(const std::string& bytes);
};

/// Every target (their names: CTP_FUZZ_TARGETS in fuzz/CMakeLists.txt, the one list of them).
std::span<const Target> targets();
const Target* find_target(std::string_view name);

/// Runs a target on `bytes`; returns an empty string when it ended normally (parsed, or refused
/// with a ctp::Error), else what escaped (the bug).
std::string run_target(const Target& t, const std::string& bytes);

}  // namespace ctp::fuzz
