#include "ctp/replay/catalogue.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <map>
#include <set>

#include "ctp/common/error.h"
#include "ctp/interaction/passage.h"
#include "ctp/replay/inserted.h"
#include "ctp/scene/stop_line.h"

namespace ctp::replay {

std::string map_refusal(const maps::LaneletMap& map, const maps::LaneletGraph& graph, const maps::Junction& junction,
                        const maps::MapTurn& turn) {
  const int in = turn.geometry.entry_lanelet;
  const int out = turn.geometry.exit_lanelet;
  const auto id = [&](int i) { return map.lanelets[static_cast<std::size_t>(i)].id; };
  // Successors from the entry lanelet, through the junction area, must reach the exit lanelet.
  const std::set<int> area(junction.area.begin(), junction.area.end());
  std::set<int> seen{in};
  std::deque<int> todo{in};
  while (!todo.empty()) {
    const int l = todo.front();
    todo.pop_front();
    if (l == out) return "";
    for (int s : graph.successors[static_cast<std::size_t>(l)]) {
      if ((area.count(s) || s == out) && seen.insert(s).second) todo.push_back(s);
    }
  }
  return fmt::format("the map's lanelets do not lead from its entry lanelet {} to its exit lanelet {} in the direction of travel",
                     id(in), id(out));
}

std::pair<double, int> wrong_way_share(const maps::LaneletMap& map, const maps::LaneletGraph& graph, const maps::MapTurn& turn,
                                       const std::vector<interaction::Track>& tracks) {
  constexpr double kBeforeM = 30.0;
  constexpr double kMovingMps = 1.0;
  constexpr int kPredecessorLevels = 3;
  const geometry::Vec2 a = turn.spec.start.position;
  const geometry::Vec2 h = geometry::unit(turn.spec.start.heading_rad);
  // The entry lanelet and the lanelets that lead into it (the approach lane before the stop line).
  std::set<int> lane{turn.geometry.entry_lanelet};
  std::vector<int> level{turn.geometry.entry_lanelet};
  for (int k = 0; k < kPredecessorLevels; ++k) {
    std::vector<int> next;
    for (int l : level) {
      for (int p : graph.predecessors[static_cast<std::size_t>(l)]) {
        if (lane.insert(p).second) next.push_back(p);
      }
    }
    level = std::move(next);
  }
  const auto on_lane = [&](geometry::Vec2 p) {
    return std::any_of(lane.begin(), lane.end(), [&](int l) { return map.lanelets[static_cast<std::size_t>(l)].contains(p); });
  };
  int seen = 0, against = 0;
  for (const interaction::Track& t : tracks) {
    int with = 0, wrong = 0;
    for (const interaction::TrackSample& p : t.samples) {
      const double s = (p.position - a).dot(h);
      if (s < -kBeforeM || s > 0.0 || p.velocity.norm() < kMovingMps || !on_lane(p.position)) continue;
      (p.velocity.dot(h) >= 0.0 ? with : wrong) += 1;
    }
    if (with + wrong == 0) continue;
    ++seen;
    if (wrong > with) ++against;
  }
  return {seen ? static_cast<double>(against) / seen : 0.0, seen};
}

namespace {

/// The movement's arm for every junction approach (by the site's arm names).
std::vector<std::optional<intersection::Arm>> arms_of(const maps::Junction& j, const maps::MapSite& site) {
  std::vector<std::optional<intersection::Arm>> out(j.approaches.size());
  for (std::size_t a = 0; a < j.approaches.size(); ++a) {
    for (intersection::Arm arm : intersection::kArms) {
      if (site.site->arm_names[static_cast<int>(arm)] == j.approaches[a].name) out[a] = arm;
    }
  }
  return out;
}

ReplayMovement make_movement(const Catalogue& c, const maps::LaneletGraph& graph, const maps::LaneletRules& rules,
                             const maps::MapTurn& turn, const std::vector<interaction::Track>& tracks, const ReplayParams& params) {
  ReplayMovement m;
  m.name = turn.movement.name;
  m.turn = turn;
  m.rule = maps::movement_rule(c.map, graph, rules, turn.geometry);
  const maps::Junction& j = maps::junction_of(c.junctions, turn);
  m.refused = map_refusal(c.map, graph, j, turn);
  if (m.refused.empty() && !tracks.empty()) {
    const auto [share, seen] = wrong_way_share(c.map, graph, turn, tracks);
    if (seen > 0 && share > params.min_wrong_way_share) {
      m.refused = fmt::format("recorded traffic drives its entry lane the other way ({:.0f} % of {} tracks there)", 100.0 * share, seen);
    }
  }
  if (m.refused.empty() && !turn.zone) m.refused = turn.zone_error;
  if (!m.refused.empty()) return m;
  try {
    m.site = maps::build_map_site(c.map, turn.movement.name);
    m.spec.name = std::filesystem::path(c.map.file).filename().string() + " " + m.name;
    m.spec.ego_approach = m.site.ego_arm;
    m.spec.site = m.site.site;
    intersection::Intersection check{m.spec};  // the paths must build
    (void)check.ego_paths();
    m.arm_of_approach = arms_of(j, m.site);
  } catch (const Error& e) {
    m.refused = e.what();
  }
  return m;
}

/// The track's movement through the first junction it passes (or why none).
void classify(const Catalogue& c, TrackInfo& t, const maps::JunctionParams& jp) {
  if (t.track.agent_type != "car") {
    t.reason = "agent type " + t.track.agent_type + " (only cars are replayed as drivers)";
    return;
  }
  for (const maps::Junction& j : c.junctions) {
    const auto p = interaction::find_passage(t.track, j, jp);
    if (!p) continue;
    const maps::Movement m = maps::make_movement(j, p->approach, p->exit, jp);
    const auto time_of = [&](std::size_t i) { return 1e-3 * static_cast<double>(t.track.samples[i].timestamp_ms); };
    t.passages.push_back({j.index, m.name, p->approach, p->exit, m.kind, time_of(p->entry_sample), time_of(p->exit_sample)});
    if (!t.movement.empty()) continue;
    t.movement = m.name;
    t.kind = m.kind;
    t.junction = j.index;
    t.approach = p->approach;
    t.exit = p->exit;
    t.exit_time_s = t.passages.back().exit_time_s;
  }
  if (!t.movement.empty()) return;
  std::set<int> area;
  for (const maps::Junction& j : c.junctions) area.insert(j.area.begin(), j.area.end());
  bool inside = false;
  for (const interaction::TrackSample& s : t.track.samples) {
    const int l = c.map.find_lanelet(s.position);
    if (l >= 0 && area.count(l)) inside = true;
  }
  t.reason = inside ? "in the junction area, but it does not cross both an entry and an exit gate (it starts or ends inside, or leaves the lanes)"
                    : "never in the junction area";
}

/// The episode of left-turner `k` on movement `mi`, or the reason there is none.
std::optional<ReplayEpisode> episode_of(const Catalogue& c, std::size_t k, std::size_t mi, const ReplayParams& params,
                                        std::string& reason) {
  const TrackInfo& t = c.tracks[k];
  const maps::MapTurn& turn = c.movements[mi].turn;
  const geometry::Vec2 a = turn.spec.start.position;
  const geometry::Vec2 h0 = geometry::unit(turn.spec.start.heading_rad);
  const auto& samples = t.track.samples;
  const auto s_of = [&](std::size_t i) { return (samples[i].position - a).dot(h0); };
  std::size_t start = samples.size();
  for (std::size_t i = 0; i < samples.size(); ++i) {
    if (s_of(i) >= -params.start_distance_m) {
      start = i;
      break;
    }
  }
  if (start == samples.size() || s_of(start) > 0.0 || (start == 0 && s_of(0) > -params.start_distance_m + 1.0)) {
    reason = fmt::format("left turn {}, recorded from only {:.1f} m before its stop line (the ego starts {:.0f} m before)", c.movements[mi].name,
                         -s_of(0), params.start_distance_m);
    return std::nullopt;
  }
  ReplayEpisode e;
  e.movement = mi;
  e.file = t.file;
  e.track = k;
  e.start_time_s = 1e-3 * static_cast<double>(samples[start].timestamp_ms);
  e.start_speed_mps = std::min(samples[start].velocity.norm(), 20.0);
  e.start_s_m = s_of(start);
  const geometry::Vec2 h1 = geometry::unit(turn.spec.exit.heading_rad);
  for (std::size_t i = start; i < samples.size(); ++i) {
    if ((samples[i].position - turn.spec.exit.position).dot(h1) >= 0.0 && s_of(i) > 0.0) {
      e.human_time_to_pass_s = 1e-3 * static_cast<double>(samples[i].timestamp_ms) - e.start_time_s;
      break;
    }
  }
  // The stop the driver owed, scored by the ego's rule, from the ego's start until it is made or missed.
  if (const auto at = stop_at_s_m(c.movements[mi].rule, t.rec.length_m())) {
    scene::StopLine stop = scene::StopLine::owed(*at);
    for (std::size_t i = start; i < samples.size(); ++i) {
      stop.update(1e-3 * static_cast<double>(samples[i].timestamp_ms), s_of(i), samples[i].velocity.norm(), i > start ? interaction::kTrackDt_s : 0.0,
                  params.world.stop_speed_mps, params.world.stop_zone_m);
      if (s_of(i) > *at + params.world.stop_zone_m) break;
    }
    e.human_stopped = stop.made;
    e.human_stop_s = stop.stopped_s;
  }
  return e;
}

/// The episode of left-turner `k` on `movement`, or its reason in unclassified.
void add_episode(Catalogue& c, std::size_t k, const std::string& movement, const ReplayParams& params) {
  bool found = false;
  for (std::size_t mi = 0; mi < c.movements.size(); ++mi) {
    const ReplayMovement& m = c.movements[mi];
    if (m.turn.movement.name != movement) continue;
    found = true;
    if (!m.refused.empty()) {
      c.unclassified.push_back({k, "left turn " + movement + ", a movement refused: " + m.refused});
      continue;
    }
    std::string reason;
    if (auto e = episode_of(c, k, mi, params, reason)) {
      e->index = c.episodes.size();
      c.episodes.push_back(*e);
    } else {
      c.unclassified.push_back({k, reason});
    }
  }
  if (!found) c.unclassified.push_back({k, "left turn " + movement + ", a movement not replayed (not asked for)"});
}

void list_episodes(Catalogue& c, const ReplayParams& params) {
  for (std::size_t k = 0; k < c.tracks.size(); ++k) {
    const TrackInfo& t = c.tracks[k];
    if (t.movement.empty()) {
      c.unclassified.push_back({k, t.reason});
      continue;
    }
    for (const JunctionPassage& p : t.passages) {
      if (p.kind == maps::TurnKind::kLeft) add_episode(c, k, p.movement, params);
    }
  }
}

}  // namespace

std::optional<double> stop_at_s_m(const maps::MovementRule& rule, double length_m) {
  if (!maps::requires_stop(rule.rule)) return std::nullopt;
  return rule.stop_line_s_m - 0.5 * length_m;
}

Catalogue catalogue(maps::LaneletMap map, std::vector<interaction::Track> tracks, const std::string& movement,
                    const ReplayParams& params) {
  params.validate();
  Catalogue c;
  c.map = std::move(map);
  const maps::JunctionParams jp{};
  const maps::MapTurns all = maps::find_map_turns(c.map, jp, "map " + c.map.file);
  c.junctions = all.junctions;
  const maps::LaneletGraph graph = maps::build_lanelet_graph(c.map, jp.join_tolerance_m);
  const maps::LaneletRules rules = maps::lanelet_rules(c.map);
  if (movement == "all") {
    for (const maps::MapTurn& t : all.turns) c.movements.push_back(make_movement(c, graph, rules, t, tracks, params));
  } else {
    c.movements.push_back(make_movement(c, graph, rules, maps::find_map_turn(all.turns, movement), tracks, params));
    if (!c.movements.back().refused.empty()) {
      throw InvalidInputError("map " + c.map.file + ": movement " + movement + " is refused: " + c.movements.back().refused);
    }
  }
  std::map<std::string, std::size_t> file_index;
  for (interaction::Track& t : tracks) {
    const auto [it, fresh] = file_index.emplace(t.file, c.files.size());
    if (fresh) {
      c.files.push_back(t.file);
      c.tracks_of_file.emplace_back();
    }
    c.tracks_of_file[it->second].push_back(c.tracks.size());
    RecordedVehicle rec(t);
    c.tracks.push_back({it->second, std::move(t), std::move(rec), "", maps::TurnKind::kStraight, -1, -1, -1, 0.0, "", {}});
    classify(c, c.tracks.back(), jp);
  }
  list_episodes(c, params);
  list_inserted_episodes(c, params);
  return c;
}

Catalogue catalogue(const std::filesystem::path& map_file, const std::vector<std::filesystem::path>& track_paths,
                    const std::string& movement, const ReplayParams& params) {
  return catalogue(maps::load_lanelet_map(map_file), interaction::load_tracks(track_paths), movement, params);
}

}  // namespace ctp::replay
