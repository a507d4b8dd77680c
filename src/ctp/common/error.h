#pragma once
/// Error types of the project. Bad input (files, flags, impossible geometry) throws one of these;
/// expected outcomes (timeouts, no feasible path) are status values instead.

#include <cerrno>
#include <cstring>
#include <filesystem>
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

/// A parameter outside what it may be: names the field by its path (`planner.model.step_s`), the
/// value given and what was expected. A file reader catches it to add the file, line and column of
/// that field.
class FieldError : public InvalidInputError {
 public:
  FieldError(std::string field, const std::string& expectation)
      : InvalidInputError(field + ": " + expectation), field_(std::move(field)) {}
  FieldError(std::string field, const std::string& value, const std::string& expectation)
      : InvalidInputError(field + " = " + value + ": " + expectation), field_(std::move(field)) {}
  /// The field's path, e.g. `planner.model.step_s` or `oncoming[1].speed_mps`.
  const std::string& field() const { return field_; }

 private:
  std::string field_;
};

/// The error for an output file that cannot be written (right after the failed open or write,
/// while errno still says why): bad input, since the path is the user's.
inline InvalidInputError cannot_write(const std::filesystem::path& path) {
  const int err = errno;
  std::error_code ec;
  const std::string why = std::filesystem::is_directory(path, ec) ? "it is a directory"
                          : err != 0                               ? std::strerror(err)
                                                                   : "write failed";
  return InvalidInputError(path.string() + ": cannot write the file: " + why);
}

/// Geometry that cannot be built (a path that cannot reach its goal, a radius too small, ...).
class GeometryError : public Error {
 public:
  using Error::Error;
};

}  // namespace ctp
