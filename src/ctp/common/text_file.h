#pragma once
/// Reading a whole input file into a string, with the project's errors: a file that cannot be
/// opened or read, or a directory where a file is expected, is bad input (InvalidInputError
/// naming the path, what was expected and why).

#include <cerrno>
#include <cstddef>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>

#include "ctp/common/error.h"

namespace ctp {

/// The bytes of `path`. `what` names the file in errors ("the map file", "a YAML file").
inline std::string read_text_file(const std::filesystem::path& path, const std::string& what) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    // A directory opens as an empty stream, which would read as an empty file.
    throw InvalidInputError(path.string() + ": is a directory; expected " + what);
  }
  errno = 0;
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    const int err = errno;
    throw InvalidInputError(path.string() + ": cannot open " + what + (err != 0 ? std::string(": ") + std::strerror(err) : ""));
  }
  std::string text;
  char buf[1 << 16];
  // in.read sets badbit on an I/O error (a stream insertion of rdbuf() would swallow it).
  while (in.read(buf, sizeof buf) || in.gcount() > 0) text.append(buf, static_cast<std::size_t>(in.gcount()));
  if (in.bad()) throw InvalidInputError(path.string() + ": cannot read " + what);
  return text;
}

}  // namespace ctp
