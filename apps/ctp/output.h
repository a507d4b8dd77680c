#pragma once
/// Small helpers of the command-line tools for writing result files.

#include <filesystem>
#include <fstream>
#include <string>

#include "ctp/common/error.h"

namespace ctp::app {

/// Creates the directory (and parents); throws InvalidInputError naming it when it cannot.
inline std::filesystem::path prepare_out_dir(const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir)) {
    throw InvalidInputError("--out " + dir + ": cannot create the output directory" + (ec ? ": " + ec.message() : ""));
  }
  return dir;
}

inline void write_text(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
  if (!out) throw cannot_write(path);
}

/// A CSV file written row by row; throws InvalidInputError (cannot_write) when it cannot be opened.
class CsvFile {
 public:
  CsvFile(const std::filesystem::path& path, const std::string& header) : path_(path), out_(path) {
    if (!out_) throw cannot_write(path);
    out_ << header << '\n';
  }
  void row(const std::string& line) { out_ << line << '\n'; }
  ~CsvFile() = default;

 private:
  std::filesystem::path path_;
  std::ofstream out_;
};

}  // namespace ctp::app
