// ctp: left turns at unsignalized intersections with critical turning points.
// Exit status: 0 success, 1 runtime failure, 2 bad input (flags, files, impossible geometry).

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <exception>
#include <iostream>
#include <string>

#include "cli.h"
#include "ctp/common/error.h"
#include "ctp/pomdp/arena_allocator.h"

namespace {

/// What a command prints is part of its result: a full disk or a closed pipe on the standard
/// output is a failure (exit 1), not a success with cut output.
int checked_stdout(int status) {
  std::cout.flush();
  if (!std::cout || std::fflush(stdout) != 0) {
    std::cerr << "ctp: failed: the standard output: cannot write" << (errno != 0 ? std::string(": ") + std::strerror(errno) : "")
              << "\n";
    return 1;
  }
  return status;
}

}  // namespace

int main(int argc, char** argv) {
  const auto cl = ctp::app::make_command_line();
  if (const auto status = ctp::app::parse_command_line(*cl, argc, argv, std::cout, std::cerr)) return *status;
  if (cl->huge_pages) ctp::pomdp::BlockCache::instance().set_pages(ctp::pomdp::ArenaPages::kHuge);
  try {
    for (auto& [sub, run] : cl->runners) {
      if (sub->parsed()) return checked_stdout(run());
    }
  } catch (const ctp::InvalidInputError& e) {
    std::cerr << "ctp: error: " << e.what() << "\n";
    return 2;
  } catch (const ctp::GeometryError& e) {
    std::cerr << "ctp: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "ctp: failed: " << e.what() << "\n";
    return 1;
  }
  return 1;
}
