// read_text_file: the whole file, byte for byte, or a clear error naming the path.

#include "ctp/common/text_file.h"
#include "ctp/common/testing/error_message.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <sys/stat.h>
#include <unistd.h>

namespace ctp {
namespace {

std::string error_of(const std::filesystem::path& p, std::size_t max_bytes = kMaxYamlBytes) {
  return testing::error_message([&] { return read_text_file(p, "a test file", max_bytes); });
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
  EXPECT_EQ(read_text_file(file, "a test file", kMaxYamlBytes), content);
  {
    std::ofstream out(dir / "empty.txt", std::ios::binary);
  }
  EXPECT_EQ(read_text_file(dir / "empty.txt", "a test file", kMaxYamlBytes), "");
  EXPECT_EQ(error_of(dir), dir.string() + ": is a directory; expected a test file");
  EXPECT_EQ(error_of(dir / "missing.txt"), (dir / "missing.txt").string() + ": cannot open a test file: No such file or directory");
  std::filesystem::remove_all(dir);
}

// Nothing is read from what is not a regular file: /dev/zero would never end, a FIFO would block.
TEST(TextFile, RefusesWhatIsNotARegularFileUnread) {
  EXPECT_EQ(error_of("/dev/zero"), "/dev/zero: is a character device, not a regular file; expected a test file");
  const auto dir = std::filesystem::temp_directory_path() / ("ctp_text_fifo_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto fifo = dir / "fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_EQ(error_of(fifo), fifo.string() + ": is a FIFO (named pipe), not a regular file; expected a test file");
  std::filesystem::remove_all(dir);
}

// The size limit holds at every size around it: the file is refused before it is read when larger.
TEST(TextFile, RefusesFilesAboveTheirLimit) {
  const auto dir = std::filesystem::temp_directory_path() / ("ctp_text_size_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto file = dir / "x.txt";
  for (std::size_t n : {0, 1, 99, 100, 101, 5000}) {
    std::ofstream(file, std::ios::binary | std::ios::trunc) << std::string(n, 'a');
    const std::string e = error_of(file, 100);
    if (n <= 100) {
      EXPECT_EQ(e, "(no error)") << n;
    } else {
      EXPECT_EQ(e, file.string() + ": " + std::to_string(n) + " bytes, larger than 100 bytes, the limit for a test file (is it the right file?)");
    }
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace ctp
