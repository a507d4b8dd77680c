// TEMPORARY (branch pomdp): a stand-in for apps/ctp/main.cc with only the `solve` subcommand,
// until cmd_solve.cc is wired into the real `ctp` executable. Same exit statuses as main.cc:
// 0 success, 1 runtime failure, 2 bad input.

#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>

#include "commands.h"
#include "ctp/common/error.h"

int main(int argc, char** argv) {
  CLI::App app{"ctp (solve only, temporary build of branch pomdp)"};
  app.require_subcommand(1);
  auto* sub = app.add_subcommand("solve", "Benchmark episodes of Tiger / RockSample / Tag with ABT or POMCP");
  const ctp::app::Runner run = ctp::app::register_solve(*sub);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  try {
    return run();
  } catch (const ctp::InvalidInputError& e) {
    std::cerr << "ctp: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "ctp: failed: " << e.what() << "\n";
    return 1;
  }
}
