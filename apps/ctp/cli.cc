#include "cli.h"

#include <algorithm>
#include <iterator>
#include <iostream>
#include <string>

namespace ctp::app {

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

struct Command {
  const char* name;
  const char* what;
  Runner (*registrar)(CLI::App&);
};
const Command kCommands[] = {
    {"paths", "Critical zone, CTPs, candidate paths and oncoming routes of an intersection", register_paths},
    {"simulate", "A closed-loop left turn from a scenario file, with its figures", register_simulate},
    {"solve", "Benchmark episodes of Tiger, RockSample or Tag with ABT or POMCP", register_solve},
    {"pool", "Pool the episodes of ctp solve --json reports that differ only in seed and runs", register_pool},
    {"analyze-ctp", "Turn onsets and critical ratios of recorded left turns (paper, Fig. 3)", register_analyze_ctp},
    {"intentions", "The planner's intention filter on recorded drivers: accuracy, log loss, calibration against baselines",
     register_intentions},
    {"sweep", "Compare planners over a scenario sweep (episodes.csv, summary.md, figures)", register_sweep},
    {"merge", "Join the outputs of sweep or replay shards (ctp sweep/replay --shard I/N)", register_merge},
    {"paper-figures", "The paper's Fig. 7 and 8 (marching ratio, speed), CTP and baseline paths, under its assumptions and ours",
     register_paper_figures},
    {"replay", "Planners in place of recorded drivers among recorded INTERACTION traffic (docs/replay.md)", register_traffic_replay},
    {"params", "Every parameter of scenario, intersection and sweep files: unit, default, allowed values, meaning",
     register_params},
};

}  // namespace

std::unique_ptr<CommandLine> make_command_line() {
  auto cl = std::make_unique<CommandLine>();
  cl->app.require_subcommand(1);
  cl->app.set_version_flag("--version", "ctp 0.1.0");
  cl->app.add_flag("--huge-pages", cl->huge_pages,
                   "Put the solvers' large arenas on transparent huge pages (default: 4 KiB pages, whose first touches "
                   "cost a search little at a time; docs/solvers.md, \"Page size\"); allowed before or after the command");
  cl->app.fallthrough();
  for (const Command& c : kCommands) {
    CLI::App* sub = cl->app.add_subcommand(c.name, c.what);
    cl->runners.emplace(sub, c.registrar(*sub));
  }
  return cl;
}

std::optional<int> parse_command_line(CommandLine& cl, int argc, const char* const* argv, std::ostream& out, std::ostream& err) {
  CLI::App& app = cl.app;
  std::string known;
  for (const Command& c : kCommands) known += (known.empty() ? "" : ", ") + std::string(c.name);
  // The first word that is not an option names the command: an unknown one is named, with the
  // commands there are (CLI11 would only say that a subcommand is required).
  for (int i = 1; i < argc; ++i) {
    const std::string word = argv[i];
    if (word.empty() || word[0] == '-') continue;
    const bool is_command = std::any_of(std::begin(kCommands), std::end(kCommands), [&](const Command& c) { return word == c.name; });
    if (!is_command) {
      err << "ctp: error: unknown command '" << word << "'; expected one of: " << known << "\n";
      return 2;
    }
    break;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ConversionError& e) {
    // CLI11 says "Could not convert: --runs = abc"; say what was expected as well.
    err << conversion_message(app, e.what()) << "\nRun with --help for more information.\n";
    return 2;
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e, out, err);
    return code == 0 ? 0 : 2;
  }
  return std::nullopt;
}

}  // namespace ctp::app
