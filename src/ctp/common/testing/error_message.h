#pragma once
/// For tests only: the message of the error a call throws, to check what it names (file, line,
/// field, expectation) in one expression.

#include <string>
#include <utility>

#include "ctp/common/error.h"

namespace ctp::testing {

/// The message (what()) of the E that `f()` throws, or "(no error)" when it returns. Other
/// exceptions pass through and fail the test.
template <class E = InvalidInputError, class F>
std::string error_message(F&& f) {
  try {
    static_cast<void>(std::forward<F>(f)());
  } catch (const E& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace ctp::testing
