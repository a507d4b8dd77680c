#pragma once
/// The files of one closed-loop episode (`ctp simulate`, and `ctp sweep --episode K --out DIR`):
/// DIR/steps.csv, DIR/summary.json, DIR/replay.html (the viewer, replay_html.h) and, unless
/// `figures` is false, DIR/trajectory.png, belief.png and speed.png (format in docs/scenarios.md).

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "ctp/eval/scenario.h"

namespace ctp::app {

/// Writes the episode's files into `dir` (which must exist); `extra` is merged into summary.json
/// (for instance the sweep, episode and planner of a sweep episode).
void write_episode_outputs(const std::filesystem::path& dir, const eval::Scenario& s, const sim::EpisodeResult& r,
                           bool figures, const nlohmann::json& extra = nlohmann::json::object());

/// The names of the files write_episode_outputs writes (an OutputDir checks them against the inputs).
std::vector<std::string> episode_file_names();

/// "wrote DIR/{steps.csv, summary.json, ...}" (one line, no newline): the files write_episode_outputs wrote.
std::string episode_files_line(const std::filesystem::path& dir, bool figures);

/// "going_straight: goal via ctp1, passed the intersection at 8.4 s, ..." (one line, no newline).
std::string episode_headline(const sim::Scenario& s, const sim::EpisodeResult& r);

}  // namespace ctp::app
