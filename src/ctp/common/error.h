#pragma once
/// Error types of the project. Bad input (files, flags, impossible geometry) throws one of these;
/// expected outcomes (timeouts, no feasible path) are status values instead.

#include <stdexcept>
#include <string>

namespace ctp {

/// Root of the project's errors. The message names what was wrong and what was expected.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Input that breaks the documented format or constraints (file, line, field, expectation).
class InvalidInputError : public Error {
 public:
  using Error::Error;
};

/// Geometry that cannot be built (a path that cannot reach its goal, a radius too small, ...).
class GeometryError : public Error {
 public:
  using Error::Error;
};

}  // namespace ctp
