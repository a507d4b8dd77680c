#include "ctp/figures/paired_figure.h"

#include <fmt/format.h>

#include <filesystem>
#include <algorithm>
#include <functional>
#include <map>

#include "ctp/viz/chart.h"

namespace ctp::figures {

namespace {

/// A group of paired scenarios: its place on the x axis and its label.
struct Group {
  double x = 0.0;
  std::string label;
  auto operator<=>(const Group&) const = default;
};

/// One grouping's figure (nothing when the grouping has one group).
bool write_grouping(const std::vector<eval::PairedScenario>& ss, const eval::Twin& t, const std::string& what,
                    const std::function<Group(const eval::PairedScenario&)>& key, bool categorical, const std::string& file) {
  std::map<Group, std::vector<eval::PairedScenario>> groups;
  for (const eval::PairedScenario& s : ss) groups[key(s)].push_back(s);
  if (groups.size() < 2) return false;
  double spacing = 1.0;  // the bars of a group sit either side of its x, within the nearest neighbour's
  if (!categorical) {
    spacing = 1e9;
    for (auto it = std::next(groups.begin()); it != groups.end(); ++it) spacing = std::min(spacing, it->first.x - std::prev(it)->first.x);
  }
  viz::Panel share{"scenarios won, %", 0.0, 100.0, {}, {}};
  viz::Panel diff{"mean ours - baseline, s", std::nullopt, std::nullopt, {}, {}};
  viz::Series zero{"", {}, {}, viz::Stroke{viz::Color::hex(0x888888), 1.0}};
  viz::Series mean{"mean difference", {}, {}, viz::Stroke{viz::palette(2), 2.0}};
  mean.markers = true;
  for (const auto& [g, members] : groups) {
    const eval::PairedComparison c = eval::compare_paired(members, t);
    if (c.pairs == 0) continue;
    const double n = static_cast<double>(c.pairs);
    const bool first = share.series.empty();
    share.series.push_back({first ? t.ours + " wins" : "", {g.x - 0.15 * spacing, g.x - 0.15 * spacing},
                            {0.0, 100.0 * static_cast<double>(c.ours_wins) / n}, viz::Stroke{viz::palette(0), 12.0}});
    share.series.push_back({first ? t.baseline + " wins" : "", {g.x + 0.15 * spacing, g.x + 0.15 * spacing},
                            {0.0, 100.0 * static_cast<double>(c.baseline_wins) / n}, viz::Stroke{viz::palette(1), 12.0}});
    mean.x.push_back(g.x);
    mean.y.push_back(c.diff_mean_s);
    if (categorical) {
      share.vlines.emplace_back(g.x, g.label);
      diff.vlines.emplace_back(g.x, g.label);
    }
  }
  if (mean.x.empty()) return false;
  const double lo = groups.begin()->first.x - 0.5 * spacing, hi = std::prev(groups.end())->first.x + 0.5 * spacing;
  zero.x = {lo, hi};
  zero.y = {0.0, 0.0};
  diff.series = {zero, mean};
  viz::FigureSpec fig{fmt::format("Where {} and {} win (ties |d| <= {:.1f} s are neither), by {}", t.ours, t.baseline, eval::kTie_s, what),
                      categorical ? "" : what, lo, hi, 1000, 260, {share, diff}};
  viz::write_chart(fig, file);
  return true;
}

}  // namespace

std::vector<std::string> write_paired_figures(const std::vector<eval::EpisodeRow>& rows, const std::vector<eval::Twin>& twins,
                                              const std::string& dir) {
  namespace fs = std::filesystem;
  std::vector<std::string> out;
  std::map<std::string, double> intention_x{{"left", 1.0}, {"straight", 2.0}, {"right", 3.0}};
  for (const eval::Twin& t : twins) {
    const std::vector<eval::PairedScenario> ss = eval::pair_rows(rows, t);
    auto file = [&](const std::string& what) { return (fs::path(dir) / fmt::format("{}{}_by_{}.png", eval::twin_prefix(t.paths), t.ours, what)).string(); };
    auto number = [](double x) { return Group{x, fmt::format("{:g}", x)}; };
    const struct {
      std::string name, what;
      std::function<Group(const eval::PairedScenario&)> key;
      bool categorical;
    } groupings[] = {
        {"vehicles", "number of oncoming vehicles", [&](const eval::PairedScenario& s) { return number(s.oncoming); }, false},
        {"intention", "the first vehicle's intention",
         [&](const eval::PairedScenario& s) { return Group{intention_x.count(s.intention) ? intention_x[s.intention] : 4.0, s.intention}; },
         true},
        {"speed", "oncoming speed, m/s", [&](const eval::PairedScenario& s) { return number(s.speed_mps); }, false},
        {"gap", "first vehicle's start gap, m", [&](const eval::PairedScenario& s) { return number(s.gap_m); }, false},
    };
    for (const auto& g : groupings) {
      if (write_grouping(ss, t, g.what, g.key, g.categorical, file(g.name))) out.push_back(file(g.name));
    }
  }
  return out;
}

}  // namespace ctp::figures
