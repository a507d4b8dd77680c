#pragma once
/// Reading a whole input file into a string, with the project's errors: a path that is not a
/// regular file (a directory, a FIFO, a device such as /dev/zero), a file larger than its limit,
/// or one that cannot be opened or read is bad input (InvalidInputError naming the path, what was
/// expected and why), refused before its bytes are held in memory.

#include <cerrno>
#include <cstddef>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>

#include "ctp/common/error.h"

namespace ctp {

/// The size limits of input files (docs/scenarios.md, "Limits"). Each is far above what the tool
/// itself writes or the INTERACTION dataset ships, and low enough that parsing a file of that size
/// stays within a few hundred MB.
inline constexpr std::size_t kMiB = std::size_t{1} << 20;
inline constexpr std::size_t kMaxYamlBytes = 1 * kMiB;           ///< scenario, intersection, path and sweep files
inline constexpr std::size_t kMaxJsonBytes = 16 * kMiB;          ///< sweep.json, ctp solve --json reports
inline constexpr std::size_t kMaxMapBytes = 512 * kMiB;          ///< a Lanelet2 map (OSM XML)
inline constexpr std::size_t kMaxTracksBytes = 256 * kMiB;       ///< one INTERACTION tracks CSV
inline constexpr std::size_t kMaxEpisodesCsvBytes = 1024 * kMiB;  ///< a sweep's episodes.csv

/// What kind of file `t` is, for "PATH: is a FIFO (named pipe), not a regular file".
inline const char* file_kind(std::filesystem::file_type t) {
  using T = std::filesystem::file_type;
  switch (t) {
    case T::directory: return "a directory";
    case T::fifo: return "a FIFO (named pipe)";
    case T::character: return "a character device";
    case T::block: return "a block device";
    case T::socket: return "a socket";
    default: return "not a regular file";
  }
}

/// The size limit in words: "1 MiB".
inline std::string size_text(std::size_t bytes) {
  return bytes >= kMiB ? std::to_string(bytes / kMiB) + " MiB" : std::to_string(bytes) + " bytes";
}

/// The bytes of `path`, which must be a regular file (symbolic links followed) of at most
/// `max_bytes`. `what` names the file in errors ("the map file", "a YAML file").
inline std::string read_text_file(const std::filesystem::path& path, const std::string& what, std::size_t max_bytes) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  // A directory opens as an empty stream, /dev/zero never ends and a FIFO blocks: refused unread.
  // (A missing file falls through to the open, whose error says why.)
  if (st.type() == fs::file_type::directory) throw InvalidInputError(path.string() + ": is a directory; expected " + what);
  if (!ec && st.type() != fs::file_type::regular) {
    throw InvalidInputError(path.string() + ": is " + file_kind(st.type()) + ", not a regular file; expected " + what);
  }
  const std::uintmax_t size = fs::file_size(path, ec);
  const auto too_large = [&](std::uintmax_t n) {
    return InvalidInputError(path.string() + ": " + std::to_string(n) + " bytes, larger than " + size_text(max_bytes) +
                             ", the limit for " + what + " (is it the right file?)");
  };
  if (!ec && size > max_bytes) throw too_large(size);
  errno = 0;
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    const int err = errno;
    throw InvalidInputError(path.string() + ": cannot open " + what + (err != 0 ? std::string(": ") + std::strerror(err) : ""));
  }
  std::string text;
  if (!ec) text.reserve(static_cast<std::size_t>(size));
  char buf[1 << 16];
  // in.read sets badbit on an I/O error (a stream insertion of rdbuf() would swallow it).
  while (in.read(buf, sizeof buf) || in.gcount() > 0) {
    text.append(buf, static_cast<std::size_t>(in.gcount()));
    if (text.size() > max_bytes) throw too_large(text.size());  // a file that grew while read
  }
  if (in.bad()) throw InvalidInputError(path.string() + ": cannot read " + what);
  return text;
}

}  // namespace ctp
