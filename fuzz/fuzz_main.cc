// One libFuzzer binary per target (CTP_FUZZ_TARGET names it): anything but a ctp::Error escaping
// the parser aborts, so that libFuzzer keeps the input.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "targets.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const ctp::fuzz::Target* target = ctp::fuzz::find_target(CTP_FUZZ_TARGET);
  if (target == nullptr) std::abort();
  const std::string escaped = ctp::fuzz::run_target(*target, std::string(reinterpret_cast<const char*>(data), size));
  if (!escaped.empty()) {
    std::fprintf(stderr, "fuzz target %s: %s\n", target->name, escaped.c_str());
    std::abort();
  }
  return 0;
}
