#include "flags.h"

#include <ostream>
#include <streambuf>
#include <vector>

#include "cli.h"

namespace ctp::fuzz {

void parse_flags(const std::string& bytes) {
  std::vector<std::string> words = {"ctp"};
  std::size_t start = 0;
  while (start <= bytes.size() && words.size() < 64) {
    const std::size_t end = std::min(bytes.find('\n', start), bytes.size());
    words.push_back(bytes.substr(start, end - start));
    start = end + 1;
  }
  std::vector<const char*> argv;
  for (const std::string& w : words) argv.push_back(w.c_str());
  struct Null : std::streambuf {
    int overflow(int c) override { return c; }
  } null_buf;
  std::ostream null(&null_buf);
  const auto cl = app::make_command_line();
  (void)app::parse_command_line(*cl, static_cast<int>(argv.size()), argv.data(), null, null);
}

}  // namespace ctp::fuzz
