#pragma once
// Helpers of the end-to-end CLI tests: run the ctp executable (CTP_BINARY) and read its files.

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace ctp::clitest {

struct Result {
  int status = -1;       ///< exit status (-1: did not exit normally)
  std::string output;    ///< stdout and stderr together
};

/// Runs `ctp ARGS` through the shell.
inline Result run(const std::string& args) {
  const std::string cmd = std::string(CTP_BINARY) + " " + args + " 2>&1";
  Result r;
  FILE* p = popen(cmd.c_str(), "r");
  if (p == nullptr) return r;
  std::array<char, 4096> buf{};
  while (fgets(buf.data(), buf.size(), p) != nullptr) r.output += buf.data();
  const int st = pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

/// The whole file as text ("" if it cannot be read).
inline std::string read(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace ctp::clitest
