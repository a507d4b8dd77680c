#pragma once
/// Small helpers of the command-line tools for writing result files; every file goes through
/// common/safe_file.h (temporary file, flush, rename; checked; no links followed).

#include <filesystem>
#include <string>
#include <vector>

#include "ctp/common/error.h"
#include "ctp/common/safe_file.h"

namespace ctp::app {

/// Creates the output folder (and parents) without following links (make_output_dir); throws
/// InvalidInputError naming it when it cannot, or when it or a folder inside an output folder on
/// its path is a symbolic link.
inline std::filesystem::path prepare_out_dir(const std::string& dir) {
  make_output_dir(dir);
  return dir;
}

/// Writes `text` as the whole of `path`, crash-safe (write_file_atomic); throws naming the file.
inline void write_text(const std::filesystem::path& path, const std::string& text) { write_file_atomic(path, text); }

/// Refuses, before any work, a command whose output file `dir/NAME` (NAME one of `names`) would be
/// one of its own `inputs` (the same file by any path, links included), or is a symbolic link.
inline void refuse_overwriting_inputs(const std::filesystem::path& dir, const std::vector<std::string>& names,
                                      const std::vector<std::filesystem::path>& inputs) {
  for (const std::string& n : names) {
    const std::filesystem::path out = dir / n;
    for (const std::filesystem::path& in : inputs) {
      std::error_code ec;
      if (!in.empty() && std::filesystem::equivalent(out, in, ec) && !ec) {
        throw InvalidInputError("--out " + dir.string() + ": its " + n + " would overwrite the input " + in.string() +
                                "; use another --out");
      }
    }
    refuse_link(out);
  }
}

/// The output folder of a command: created, locked against a second writer while this object
/// lives (DirLock), and checked before any work not to overwrite one of the command's inputs.
class OutputDir {
 public:
  OutputDir(const std::string& dir, const std::vector<std::string>& names, const std::vector<std::filesystem::path>& inputs)
      : path_(prepare_out_dir(dir)), lock_(path_) {
    refuse_overwriting_inputs(path_, names, inputs);
  }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
  DirLock lock_;
};

/// A CSV file built row by row in memory and written whole by close() (write_text): a file not
/// closed (an error on the way) is not written at all, and a kill leaves the old file or the new.
class CsvFile {
 public:
  CsvFile(std::filesystem::path path, const std::string& header) : path_(std::move(path)), text_(header + '\n') {}
  void row(const std::string& line) {
    text_ += line;
    text_ += '\n';
  }
  void close() { write_text(path_, text_); }

 private:
  std::filesystem::path path_;
  std::string text_;
};

}  // namespace ctp::app
