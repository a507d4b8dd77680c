#include "flags.h"

#include <memory>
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
  // Built once: making every subcommand and option costs far more than a parse, and CLI11 clears
  // a parsed App (every option's results and counts) before it parses again, so that each input
  // meets the command line as ctp's one parse does. What the options are bound to keeps the last
  // input's values, which no check of the parse reads (the commands are not run).
  static const std::unique_ptr<app::CommandLine> cl = app::make_command_line();
  (void)app::parse_command_line(*cl, static_cast<int>(argv.size()), argv.data(), null, null);
}

}  // namespace ctp::fuzz
