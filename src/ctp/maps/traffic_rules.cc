#include "ctp/maps/traffic_rules.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <unordered_map>

namespace ctp::maps {
namespace {

/// Stop signs by their Lanelet2 sign subtype: the US R1-1 of the INTERACTION maps, Germany's 206.
bool is_stop_sign(const MapWay* w) {
  if (w == nullptr) return false;
  return w->subtype == "usR1-1" || w->subtype == "de206";
}

/// Where polyline `line` crosses the line through `a` along unit `h` (nearest to a), as s along h;
/// the point of `line` nearest to that line if it does not cross it.
double crossing_s(const std::vector<geometry::Vec2>& line, geometry::Vec2 a, geometry::Vec2 h) {
  const geometry::Vec2 n = h.left();
  double best_s = 0.0, best_score = std::numeric_limits<double>::infinity();
  for (std::size_t i = 1; i < line.size(); ++i) {
    const double d0 = (line[i - 1] - a).dot(n), d1 = (line[i] - a).dot(n);
    if ((d0 <= 0.0) != (d1 <= 0.0) || d0 == 0.0 || d1 == 0.0) {
      const double f = std::abs(d1 - d0) > 1e-12 ? d0 / (d0 - d1) : 0.0;
      const geometry::Vec2 p = line[i - 1] + (line[i] - line[i - 1]) * f;
      const double s = (p - a).dot(h);
      if (std::abs(s) < best_score) best_score = std::abs(s), best_s = s;
    }
  }
  if (std::isfinite(best_score)) return best_s;
  for (const geometry::Vec2& p : line) {
    const double lateral = std::abs((p - a).dot(n));
    if (lateral < best_score) best_score = lateral, best_s = (p - a).dot(h);
  }
  return best_s;
}

}  // namespace

LaneletRules::LaneletRules(std::vector<LaneletRule> rules, std::size_t lanelets) : rules_(std::move(rules)), of_lanelet_(lanelets) {
  for (std::size_t k = 0; k < rules_.size(); ++k) {
    const int li = rules_[k].lanelet;
    if (li >= 0 && static_cast<std::size_t>(li) < lanelets) of_lanelet_[static_cast<std::size_t>(li)].push_back(k);
  }
}

std::span<const std::size_t> LaneletRules::of(int lanelet) const {
  if (lanelet < 0 || static_cast<std::size_t>(lanelet) >= of_lanelet_.size()) return {};
  return of_lanelet_[static_cast<std::size_t>(lanelet)];
}

LaneletRules lanelet_rules(const LaneletMap& map) {
  std::unordered_map<std::int64_t, int> index;
  for (std::size_t i = 0; i < map.lanelets.size(); ++i) index.emplace(map.lanelets[i].id, static_cast<int>(i));
  std::vector<LaneletRule> out;
  const auto add = [&](const RegulatoryElement& re, std::int64_t lanelet, ApproachRule rule, std::optional<std::int64_t> line) {
    const auto it = index.find(lanelet);
    if (it == index.end()) return;  // load_lanelet_map refuses such a member; a hand-built map may hold one
    LaneletRule r{it->second, re.id, rule, line, {}};
    if (rule == ApproachRule::yield || rule == ApproachRule::stop) r.priority_lanelets = re.right_of_way_lanelets;
    out.push_back(std::move(r));
  };
  for (const RegulatoryElement& re : map.regulatory_elements) {
    if (re.subtype == "all_way_stop") {
      for (std::size_t i = 0; i < re.yield_lanelets.size(); ++i) {
        const bool lined = re.ref_lines.size() == re.yield_lanelets.size();
        add(re, re.yield_lanelets[i], ApproachRule::all_way_stop, lined ? std::optional(re.ref_lines[i]) : std::nullopt);
      }
    } else if (re.subtype == "right_of_way") {
      const bool stop = std::any_of(re.refers.begin(), re.refers.end(), [&](std::int64_t w) { return is_stop_sign(map.way(w)); });
      const std::optional<std::int64_t> line = re.ref_lines.empty() ? std::nullopt : std::optional(re.ref_lines.front());
      for (std::int64_t y : re.yield_lanelets) add(re, y, stop ? ApproachRule::stop : ApproachRule::yield, line);
      for (std::int64_t p : re.right_of_way_lanelets) add(re, p, ApproachRule::priority, std::nullopt);
    }
  }
  return LaneletRules(std::move(out), map.lanelets.size());
}

std::string MovementRule::describe() const {
  if (rule == ApproachRule::none) return "none";
  std::string s = fmt::format("{} (regulatory element {} on lanelet {}", to_string(rule), regulatory_element, lanelet);
  if (requires_stop(rule) || rule == ApproachRule::yield) {
    s += stop_line ? fmt::format(", stop line way {} at s = {:.2f} m", *stop_line, stop_line_s_m) : std::string(", at the movement's stop line");
  }
  if (!priority_lanelets.empty()) s += fmt::format(", {} priority lanelet(s)", priority_lanelets.size());
  return s + ")";
}

MovementRule movement_rule(const LaneletMap& map, const LaneletGraph& graph, const LaneletRules& rules,
                           const MovementGeometry& geometry, int depth) {
  MovementRule out;
  if (geometry.entry_lanelet < 0) return out;
  std::deque<std::pair<int, int>> queue{{geometry.entry_lanelet, 0}};
  std::vector<bool> seen(map.lanelets.size(), false);
  seen[static_cast<std::size_t>(geometry.entry_lanelet)] = true;
  const LaneletRule* found = nullptr;
  const LaneletRule* priority = nullptr;
  while (!queue.empty() && found == nullptr) {
    const auto [li, level] = queue.front();
    queue.pop_front();
    for (const std::size_t k : rules.of(li)) {
      const LaneletRule* r = &rules.all()[k];
      if (r->rule != ApproachRule::priority) {
        found = r;
        break;
      }
      if (priority == nullptr) priority = r;
    }
    if (level >= depth) continue;
    for (int p : graph.predecessors[static_cast<std::size_t>(li)]) {
      if (!seen[static_cast<std::size_t>(p)]) seen[static_cast<std::size_t>(p)] = true, queue.emplace_back(p, level + 1);
    }
  }
  const LaneletRule* r = found != nullptr ? found : priority;
  if (r == nullptr) return out;
  out.rule = r->rule;
  out.regulatory_element = r->regulatory_element;
  out.lanelet = map.lanelets[static_cast<std::size_t>(r->lanelet)].id;
  out.stop_line = r->stop_line;
  out.priority_lanelets = r->priority_lanelets;
  if (r->stop_line) {
    if (const MapWay* w = map.way(*r->stop_line); w != nullptr && w->points.size() >= 2) {
      out.stop_line_s_m = crossing_s(w->points, geometry.A, geometry::unit(geometry.start_heading_rad));
    }
  }
  return out;
}

}  // namespace ctp::maps
