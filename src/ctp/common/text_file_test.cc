// read_text_file: the whole file, byte for byte, or a clear error naming the path.

#include "ctp/common/text_file.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

namespace ctp {
namespace {

std::string error_of(const std::filesystem::path& p) {
  try {
    (void)read_text_file(p, "a test file");
  } catch (const InvalidInputError& e) {
    return e.what();
  }
  return "";
}

TEST(TextFile, ReadsEveryByteAndNamesThePathOnError) {
  // Per process: a release and a sanitizer run of the tests may run at once.
  const auto dir = std::filesystem::temp_directory_path() / ("ctp_text_file_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto file = dir / "x.txt";
  std::string content = "line one\r\nline two\n";
  content.push_back('\0');  // binary-safe: nothing is translated or cut
  content += "tail without newline";
  content += std::string(200000, 'x');  // longer than one read
  {
    std::ofstream out(file, std::ios::binary);
    out << content;
  }
  EXPECT_EQ(read_text_file(file, "a test file"), content);
  {
    std::ofstream out(dir / "empty.txt", std::ios::binary);
  }
  EXPECT_EQ(read_text_file(dir / "empty.txt", "a test file"), "");
  EXPECT_EQ(error_of(dir), dir.string() + ": is a directory; expected a test file");
  EXPECT_EQ(error_of(dir / "missing.txt"), (dir / "missing.txt").string() + ": cannot open a test file: No such file or directory");
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace ctp
