// ctp_fuzz_replay TARGET PATH...: runs every file (directories: every file below them, in name
// order) through fuzz target TARGET in the normal build, as the fuzzer would; with --prefixes also
// every prefix of each file, cut at every line end and at 64 points between (a cut file must give
// a clear error, never a crash). Exit 0 when each ended normally, 1 naming the file otherwise.
// ctp_fuzz_replay --check-targets NAME...: exit 0 when NAME... (CTP_FUZZ_TARGETS) are exactly
// the targets targets.cc defines, in its order, 1 naming the difference otherwise.
#include <algorithm>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "ctp/common/error.h"
#include "ctp/common/text_file.h"
#include "targets.h"

namespace fs = std::filesystem;

namespace {

std::vector<fs::path> files_of(const std::vector<std::string>& args) {
  std::vector<fs::path> out;
  for (const std::string& a : args) {
    if (fs::is_directory(a)) {
      std::vector<fs::path> here;
      for (const auto& e : fs::recursive_directory_iterator(a)) {
        if (e.is_regular_file()) here.push_back(e.path());
      }
      std::sort(here.begin(), here.end());
      out.insert(out.end(), here.begin(), here.end());
    } else {
      out.emplace_back(a);
    }
  }
  return out;
}

std::vector<std::size_t> cuts(const std::string& text) {
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '\n') out.push_back(i);
  }
  for (std::size_t k = 0; k < 64; ++k) out.push_back(text.size() * k / 64);
  return out;
}

/// --check-targets: the names the build lists against the targets defined.
int check_targets(const std::vector<std::string>& listed) {
  std::vector<std::string> defined;
  for (const ctp::fuzz::Target& t : ctp::fuzz::targets()) defined.emplace_back(t.name);
  if (listed == defined) {
    std::cout << "fuzz targets: " << defined.size() << ", the same in fuzz/CMakeLists.txt and targets.cc\n";
    return 0;
  }
  auto join = [](const std::vector<std::string>& v) {
    std::string s;
    for (const std::string& x : v) s += (s.empty() ? "" : " ") + x;
    return s;
  };
  std::cerr << "ctp_fuzz_replay: CTP_FUZZ_TARGETS (fuzz/CMakeLists.txt) lists '" << join(listed) << "' but targets.cc defines '"
            << join(defined) << "'\n";
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  if (!args.empty() && args.front() == "--check-targets") return check_targets({args.begin() + 1, args.end()});
  const bool prefixes = !args.empty() && args.front() == "--prefixes";
  if (prefixes) args.erase(args.begin());
  if (args.size() < 2) {
    std::cerr << "usage: ctp_fuzz_replay [--prefixes] TARGET PATH... | --check-targets NAME...\n";
    return 2;
  }
  const ctp::fuzz::Target* t = ctp::fuzz::find_target(args.front());
  if (t == nullptr) {
    std::cerr << "ctp_fuzz_replay: unknown target '" << args.front() << "'\n";
    return 2;
  }
  std::size_t runs = 0;
  for (const fs::path& f : files_of({args.begin() + 1, args.end()})) {
    const std::string text = ctp::read_text_file(f, "a fuzz input", ctp::kMaxMapBytes);
    std::vector<std::size_t> at = {text.size()};
    if (prefixes) {
      const auto c = cuts(text);
      at.insert(at.end(), c.begin(), c.end());
    }
    for (std::size_t n : at) {
      ++runs;
      const std::string escaped = ctp::fuzz::run_target(*t, text.substr(0, n));
      if (!escaped.empty()) {
        std::cerr << f.string() << " (first " << n << " bytes): " << t->name << ": " << escaped << "\n";
        return 1;
      }
    }
  }
  std::cout << t->name << ": " << runs << " inputs ended normally\n";
  return 0;
}
