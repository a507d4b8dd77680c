#pragma once
/// Subcommands of the `ctp` executable. Each registers its options on the CLI11 app and returns
/// the function that runs it (returning the process exit status).

#include <CLI/CLI.hpp>
#include <functional>

namespace ctp::app {

using Runner = std::function<int()>;

Runner register_paths(CLI::App& app);
/// `ctp solve`: benchmark episodes of Tiger / RockSample / Tag with ABT or POMCP (cmd_solve.cc).
Runner register_solve(CLI::App& app);
/// `ctp simulate`: one closed-loop left turn from a scenario file (cmd_simulate.cc).
Runner register_simulate(CLI::App& app);
/// `ctp analyze-ctp`: CTP validation on recorded INTERACTION tracks (apps/ctp/cmd_analyze_ctp.cc).
Runner register_analyze_ctp(CLI::App& app);
/// `ctp sweep`: planners compared over a scenario sweep, in parallel, resumable, sharded (cmd_sweep.cc).
Runner register_sweep(CLI::App& app);
/// `ctp merge`: joins the outputs of sweep shards (cmd_sweep.cc).
Runner register_merge(CLI::App& app);

}  // namespace ctp::app
