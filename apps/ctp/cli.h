#pragma once
/// The `ctp` command line: its subcommands and options (commands.h), and the parse that names an
/// unknown command or a value of the wrong kind in one line. main.cc runs what was parsed; the
/// flags fuzz target (fuzz/) parses without running.

#include <CLI/CLI.hpp>
#include <map>
#include <memory>
#include <optional>
#include <ostream>

#include "commands.h"

namespace ctp::app {

struct CommandLine {
  CLI::App app{"ctp: critical-turning-point left-turn planning at unsignalized intersections"};
  bool huge_pages = false;
  std::map<CLI::App*, Runner> runners;  ///< by subcommand
};

/// Every subcommand and option of `ctp`.
std::unique_ptr<CommandLine> make_command_line();

/// Parses argv; nullopt when a command is to run, else the exit status (0 for --help or
/// --version, written to `out`; 2 for bad flags, the message written to `err`).
std::optional<int> parse_command_line(CommandLine& cl, int argc, const char* const* argv, std::ostream& out, std::ostream& err);

}  // namespace ctp::app
