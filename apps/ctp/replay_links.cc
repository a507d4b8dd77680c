#include "replay_links.h"

#include <fmt/format.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <sstream>
#include <vector>

#include "ctp/eval/results.h"
#include "output.h"

namespace ctp::app {

namespace fs = std::filesystem;

namespace {

constexpr std::string_view kHeading = "\n## Replays\n";

/// The episode indices K with a DIR/episodes/K/replay.html, ascending.
std::vector<std::size_t> viewers(const fs::path& sweep_dir) {
  std::vector<std::size_t> out;
  std::error_code ec;
  for (const fs::directory_entry& e : fs::directory_iterator(sweep_dir / "episodes", ec)) {
    const std::string name = e.path().filename().string();
    if (name.empty() || !std::all_of(name.begin(), name.end(), [](char c) { return c >= '0' && c <= '9'; })) continue;
    if (fs::exists(e.path() / "replay.html")) out.push_back(std::stoull(name));
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::string replays_section(const fs::path& sweep_dir, const std::vector<std::size_t>& episodes) {
  std::map<std::size_t, eval::EpisodeRow> rows;
  if (fs::exists(sweep_dir / "episodes.csv")) {
    for (eval::EpisodeRow& r : eval::read_episodes((sweep_dir / "episodes.csv").string())) rows[r.episode] = std::move(r);
  }
  std::string md = std::string(kHeading) + "\nThe episodes' viewers (open in a browser; `ctp sweep SWEEP.yaml --episode K --out "
                   "DIR/episodes/K` writes one):\n\n| episode | planner | scenario | outcome | viewer |\n|---|---|---|---|---|\n";
  for (std::size_t k : episodes) {
    const auto it = rows.find(k);
    const std::string link = fmt::format("[episodes/{0}/replay.html](episodes/{0}/replay.html)", k);
    if (it == rows.end()) {
      md += fmt::format("| {} | | | | {} |\n", k, link);
    } else {
      const eval::EpisodeRow& r = it->second;
      md += fmt::format("| {} | {} | {} | {} | {} |\n", k, r.planner, r.scenario, sim::to_string(r.metrics.outcome), link);
    }
  }
  return md;
}

}  // namespace

void link_replays(const fs::path& sweep_dir) {
  const fs::path summary = sweep_dir / "summary.md";
  std::ifstream in(summary);
  if (!in) return;
  std::stringstream text;
  text << in.rdbuf();
  in.close();
  std::string md = text.str();
  const auto at = md.find(kHeading);
  if (at != std::string::npos) md.erase(at);
  const std::vector<std::size_t> episodes = viewers(sweep_dir);
  if (!episodes.empty()) md += replays_section(sweep_dir, episodes);
  write_text(summary, md);
}

std::optional<fs::path> sweep_dir_of(const fs::path& episode_dir) {
  const fs::path dir = fs::absolute(episode_dir).lexically_normal();
  const fs::path parent = (dir.filename().empty() ? dir.parent_path() : dir).parent_path();
  if (parent.filename() != "episodes" || !fs::exists(parent.parent_path() / "summary.md")) return std::nullopt;
  return parent.parent_path();
}

}  // namespace ctp::app
