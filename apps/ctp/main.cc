// ctp: left turns at unsignalized intersections with critical turning points.
// Exit status: 0 success, 1 runtime failure, 2 bad input (flags, files, impossible geometry).

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <exception>
#include <iterator>
#include <iostream>
#include <map>
#include <string>

#include "commands.h"
#include "ctp/common/error.h"
#include "ctp/pomdp/arena_allocator.h"

namespace {

/// "NAME: expected KIND, got 'VALUE'" for CLI11's "Could not convert: NAME = VALUE", the kind
/// from the option's type in the subcommand being parsed (else the message as it is).
std::string conversion_message(const CLI::App& app, const std::string& what) {
  const std::string head = "Could not convert: ";
  const auto eq = what.find(" = ");
  if (what.rfind(head, 0) != 0 || eq == std::string::npos) return what;
  const std::string name = what.substr(head.size(), eq - head.size());
  const std::string value = what.substr(eq + 3);
  std::string type;
  bool found = false;
  if (const CLI::Option* o = app.get_option_no_throw(name)) {  // ctp's own options (--huge-pages)
    type = o->get_type_name().substr(0, o->get_type_name().find(':'));
    found = true;
  }
  for (const CLI::App* sub : app.get_subcommands()) {
    if (const CLI::Option* o = sub->get_option_no_throw(name)) {
      // CLI11 appends each validator's name ("UINT:UINT", "FLOAT:NUMBER"): the type comes first.
      type = o->get_type_name().substr(0, o->get_type_name().find(':'));
      found = true;
    }
  }
  static const std::map<std::string, std::string> kinds = {
      {"INT", "an integer"}, {"UINT", "a whole number (no sign)"}, {"FLOAT", "a number"}, {"", "no value, or true or false (a flag)"}};
  const auto k = found ? kinds.find(type) : kinds.end();
  const std::string expected = k != kinds.end() ? k->second : (type.empty() ? std::string("another value") : type);
  return name + ": expected " + expected + ", got '" + value + "'";
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"ctp: critical-turning-point left-turn planning at unsignalized intersections"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "ctp 0.1.0");
  bool huge_pages = false;
  app.add_flag("--huge-pages", huge_pages,
               "Put the solvers' large arenas on transparent huge pages (default: 4 KiB pages, whose first touches "
               "cost a search little at a time; docs/solvers.md, \"Page size\"); allowed before or after the command");
  app.fallthrough();
  struct Command {
    const char* name;
    const char* what;
    ctp::app::Runner (*registrar)(CLI::App&);
  };
  const Command commands[] = {
      {"paths", "Critical zone, CTPs, candidate paths and oncoming routes of an intersection", ctp::app::register_paths},
      {"simulate", "A closed-loop left turn from a scenario file, with its figures", ctp::app::register_simulate},
      {"solve", "Benchmark episodes of Tiger, RockSample or Tag with ABT or POMCP", ctp::app::register_solve},
      {"pool", "Pool the episodes of ctp solve --json reports that differ only in seed and runs", ctp::app::register_pool},
      {"analyze-ctp", "Turn onsets and critical ratios of recorded left turns (paper, Fig. 3)", ctp::app::register_analyze_ctp},
      {"intentions", "The planner's intention filter on recorded drivers: accuracy, log loss, calibration against baselines",
       ctp::app::register_intentions},
      {"sweep", "Compare planners over a scenario sweep (episodes.csv, summary.md, figures)", ctp::app::register_sweep},
      {"merge", "Join the outputs of sweep or replay shards (ctp sweep/replay --shard I/N)", ctp::app::register_merge},
      {"paper-figures", "The paper's Fig. 7 and 8 (marching ratio, speed), CTP and baseline paths, under its assumptions and ours",
       ctp::app::register_paper_figures},
      {"replay", "Planners in place of recorded drivers among recorded INTERACTION traffic (docs/replay.md)", ctp::app::register_traffic_replay},
      {"params", "Every parameter of scenario, intersection and sweep files: unit, default, allowed values, meaning",
       ctp::app::register_params},
  };
  std::map<CLI::App*, ctp::app::Runner> runners;
  std::string known;
  for (const Command& c : commands) {
    CLI::App* sub = app.add_subcommand(c.name, c.what);
    runners.emplace(sub, c.registrar(*sub));
    known += (known.empty() ? "" : ", ") + std::string(c.name);
  }
  // The first word that is not an option names the command: an unknown one is named, with the
  // commands there are (CLI11 would only say that a subcommand is required).
  for (int i = 1; i < argc; ++i) {
    const std::string word = argv[i];
    if (word.empty() || word[0] == '-') continue;
    const bool is_command = std::any_of(std::begin(commands), std::end(commands), [&](const Command& c) { return word == c.name; });
    if (!is_command) {
      std::cerr << "ctp: error: unknown command '" << word << "'; expected one of: " << known << "\n";
      return 2;
    }
    break;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ConversionError& e) {
    // CLI11 says "Could not convert: --runs = abc"; say what was expected as well.
    std::cerr << conversion_message(app, e.what()) << "\nRun with --help for more information.\n";
    return 2;
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  if (huge_pages) ctp::pomdp::BlockCache::instance().set_pages(ctp::pomdp::ArenaPages::kHuge);
  try {
    for (auto& [sub, run] : runners) {
      if (!sub->parsed()) continue;
      const int status = run();
      // What a command prints is part of its result: a full disk or a closed pipe on the
      // standard output is a failure, not a success with cut output.
      std::cout.flush();
      if (!std::cout || std::fflush(stdout) != 0) {
        std::cerr << "ctp: failed: the standard output: cannot write" << (errno != 0 ? std::string(": ") + std::strerror(errno) : "") << "\n";
        return 1;
      }
      return status;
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
