#pragma once
/// A replay's figures: each planner's time to pass against the replaced human's, episode by
/// episode (time_to_pass.png), the outcomes per planner (outcomes.png), and one episode's
/// trajectories over the map with the replayed vehicles (trajectory.png).

#include <string>
#include <vector>

#include "ctp/replay/run.h"

namespace ctp::replay {

/// DIR/time_to_pass.png and DIR/outcomes.png from DIR/episodes.csv.
void write_replay_figures(const std::string& dir);
/// The ego's path and the replayed vehicles' (footprints every 1 s) over the map.
void write_replay_trajectory(const Catalogue& c, const std::vector<ReplayStep>& steps, const std::string& caption,
                             const std::string& png_path);

}  // namespace ctp::replay
