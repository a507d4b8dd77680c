// ctp: left turns at unsignalized intersections with critical turning points.
// Exit status: 0 success, 1 runtime failure, 2 bad input (flags, files, impossible geometry).

#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>
#include <map>
#include <string>

#include "commands.h"
#include "ctp/common/error.h"

int main(int argc, char** argv) {
  CLI::App app{"ctp: critical-turning-point left-turn planning at unsignalized intersections"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "ctp 0.1.0");
  std::map<CLI::App*, ctp::app::Runner> runners;
  auto add = [&](CLI::App* sub, ctp::app::Runner run) { runners.emplace(sub, std::move(run)); };
  {
    auto* sub = app.add_subcommand("paths", "Critical zone, CTPs, candidate paths and oncoming routes of an intersection");
    add(sub, ctp::app::register_paths(*sub));
  }
  {
    auto* sub = app.add_subcommand("simulate", "A closed-loop left turn from a scenario file, with its figures");
    add(sub, ctp::app::register_simulate(*sub));
  }
  {
    auto* sub = app.add_subcommand("solve", "Benchmark episodes of Tiger, RockSample or Tag with ABT or POMCP");
    add(sub, ctp::app::register_solve(*sub));
  }
  {
    auto* sub = app.add_subcommand("analyze-ctp", "Turn onsets and critical ratios of recorded left turns (paper, Fig. 3)");
    add(sub, ctp::app::register_analyze_ctp(*sub));
  }
  {
    auto* sub = app.add_subcommand("sweep", "Compare planners over a scenario sweep (episodes.csv, summary.md, figures)");
    add(sub, ctp::app::register_sweep(*sub));
  }
  {
    auto* sub = app.add_subcommand("merge", "Join the outputs of sweep shards (ctp sweep --shard I/N)");
    add(sub, ctp::app::register_merge(*sub));
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  try {
    for (auto& [sub, run] : runners) {
      if (sub->parsed()) return run();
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
