#pragma once
/// The links from a sweep's summary.md to the viewers of its episodes: the episode K of a sweep in
/// DIR has its viewer at DIR/episodes/K/replay.html when it was written there
/// (`ctp sweep SWEEP.yaml --episode K --out DIR/episodes/K`); summary.md ends in a section
/// "Replays" that links each one found.

#include <filesystem>
#include <optional>

namespace ctp::app {

/// Rewrites the "Replays" section at the end of sweep_dir/summary.md from the viewers under
/// sweep_dir/episodes/ (no section when there are none). Does nothing without a summary.md.
void link_replays(const std::filesystem::path& sweep_dir);

/// The sweep directory of an episode directory DIR/episodes/K (DIR holding a summary.md), if
/// `episode_dir` is one.
std::optional<std::filesystem::path> sweep_dir_of(const std::filesystem::path& episode_dir);

}  // namespace ctp::app
