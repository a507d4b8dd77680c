#pragma once
#include <string>

namespace ctp::fuzz {
/// The flags target: `bytes` split at line ends into the words of a `ctp` command line, parsed as
/// main() parses it (every subcommand's options and checks), without running the command.
void parse_flags(const std::string& bytes);
}  // namespace ctp::fuzz
