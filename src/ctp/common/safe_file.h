#pragma once
/// Crash-safe output files (docs/evaluation.md, "What a kill, a full disk or a second run can do").
///
/// - A whole file is written to a temporary file beside its target (`.NAME.tmp.PID.N`, same
///   folder), every write checked, flushed to disk (fsync), closed (checked) and renamed into
///   place, and the folder is flushed: a kill at any instant leaves the old file (or none) or the
///   new one, never a part of either.
/// - Rows are appended whole (AppendFile), one write(2) per row, each checked; a failed append
///   takes back its own partial bytes, never an earlier row.
/// - Inside an output folder no write follows a symbolic link (refused, naming the path), and no
///   output folder is one: make_output_dir refuses `--out DIR` when DIR is a link, or when a folder
///   of its path inside another output folder (DIR/episodes of a sweep's DIR) is one, and creates
///   the missing folders one by one without following links.
/// - An output folder is locked (DirLock: flock on DIR/.ctp.lock) while a command writes it; a
///   second writer is refused with one line. The kernel drops the lock when the process ends,
///   however it ends (kill -9 included).
///
/// A failure throws: WriteError (a full disk, an I/O error: the path is fine, the device is not)
/// or InvalidInputError (the path cannot be written: a directory, a link, no permission); both
/// name the file.

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

#include "ctp/common/error.h"

namespace ctp {

/// An output file that could not be written although its path is fine: a full disk, an I/O error.
/// The command ends with one line naming the file and exit status 1.
class WriteError : public Error {
 public:
  using Error::Error;
};

/// How a write treats a symbolic link at its target path.
enum class Links {
  refuse,  ///< a file of an output folder: a link there is refused
  follow,  ///< a file the user named (--json FILE): the link's target is written (/dev/stdout too)
};

/// Writes `text` as the whole of `path` (crash-safe, as above). A target that is not a regular
/// file (a pipe, a terminal, /dev/null, /dev/full) is written in place, every write checked.
void write_file_atomic(const std::filesystem::path& path, std::string_view text, Links links = Links::refuse);

/// Throws InvalidInputError naming `path` when it is a symbolic link (files of an output folder).
void refuse_link(const std::filesystem::path& path);

/// Creates output folder `dir` (its missing parents too, each by mkdir(2), which never follows a
/// link) and checks it before anything is written: InvalidInputError "OPTION DIR: ..." when DIR
/// is a symbolic link (the message names its target, to give instead), when a folder of its path
/// inside an output folder (one holding `.ctp.lock`, e.g. the `episodes` of `--out
/// SWEEP_DIR/episodes/K`) is a link, or when DIR cannot be created or is not a folder. The folders
/// above it that are not output folders (`/home`, a scratch link) are the user's, followed.
void make_output_dir(const std::filesystem::path& dir, std::string_view option = "--out");

/// A file appended to in whole rows, opened without following a link. The file must exist (create
/// it, with its header, by write_file_atomic: a kill then never leaves it empty).
class AppendFile {
 public:
  explicit AppendFile(std::filesystem::path path);
  AppendFile(const AppendFile&) = delete;
  AppendFile& operator=(const AppendFile&) = delete;
  ~AppendFile();
  /// Appends `row` (which ends in its newline) in one write and flushes it to disk; on a failure
  /// cuts the file back to where it ended before (its own bytes only) and throws naming the file.
  void append(std::string_view row);
  /// Closes the file; throws naming it when the close fails.
  void close();

 private:
  std::filesystem::path path_;
  int fd_ = -1;
};

/// Shortens `path` to its first `size` bytes (to its last complete row: the caller computed `size`
/// from a read of the file) and flushes it; one ftruncate, so a kill leaves the file before or
/// after, with every row up to `size` whole either way.
void truncate_file(const std::filesystem::path& path, std::uint64_t size);

/// An exclusive lock on output folder `dir` (flock on DIR/.ctp.lock), held while the object lives.
/// Another process holding it: InvalidInputError "OPTION DIR: another ctp command is writing this
/// folder ...". Nested locks of one folder in one process share the first (run_sweep inside the
/// command that also writes the figures). Taking the lock removes the temporary files a killed
/// writer left in `dir`.
class DirLock {
 public:
  explicit DirLock(const std::filesystem::path& dir, std::string_view option = "--out");
  DirLock(const DirLock&) = delete;
  DirLock& operator=(const DirLock&) = delete;
  ~DirLock();

 private:
  std::uint64_t dev_ = 0;
  std::uint64_t ino_ = 0;
};

}  // namespace ctp
