#pragma once
/// replay.html: one episode as a page that needs nothing else (no network, no server; data and
/// script inline): the road, the ego's candidate paths and the conflict regions, every vehicle's
/// footprint over time with play/pause, a time slider and speed control, and beside it at the
/// current step the belief over each vehicle's intention, the chosen action and the root action
/// values. The page's template is apps/ctp/replay/viewer.html, built into the tool.

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "ctp/eval/scenario.h"

namespace ctp::app {

/// The episode as the viewer reads it (docs/interop.md, "The replay viewer"): the geometry, and
/// one entry per decision step with the positions of steps.csv.
nlohmann::json replay_data(const eval::Scenario& s, const sim::EpisodeResult& r);

/// The viewer page with `data` inline.
std::string replay_html(const nlohmann::json& data);

/// Writes dir/replay.html for the episode; throws InvalidInputError when it cannot.
void write_replay_html(const std::filesystem::path& dir, const eval::Scenario& s, const sim::EpisodeResult& r);

}  // namespace ctp::app
