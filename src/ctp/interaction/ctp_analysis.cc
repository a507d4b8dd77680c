#include "ctp/interaction/ctp_analysis.h"

#include <fmt/format.h>

#include <chrono>
#include <map>
#include <nlohmann/json.hpp>

#include "ctp/common/error.h"
#include "ctp/common/safe_file.h"

namespace ctp::interaction {

MovementFrame movement_frame(const maps::MapTurn& turn) {
  MovementFrame f;
  f.A = turn.spec.start.position;
  f.heading_rad = turn.spec.start.heading_rad;
  f.L_m = turn.zone ? turn.zone->L_m : 0.0;
  return f;
}

namespace {

/// The result of one left-turn movement of the map from its left turns (`turns`, indices into
/// `left_turns`); its turn points are appended to `points`.
MovementResult analyze_map_turn(const maps::MapTurn& mt, const std::vector<std::size_t>& turns,
                                const std::vector<LeftTurn>& left_turns, const std::vector<Track>& tracks,
                                const AnalysisParams& params, std::vector<TurnPoint>& points) {
  const MovementFrame frame = movement_frame(mt);
  std::vector<TurnPoint> pts;
  for (std::size_t i : turns) {
    const LeftTurn& lt = left_turns[i];
    if (lt.onset) pts.push_back(measure_turn_point(tracks[lt.track], lt, frame));
  }
  MovementResult r;
  if (!mt.zone) {
    r.name = mt.movement.name;
    r.junction = mt.junction;
    r.frame = frame;
    r.left_turns = static_cast<int>(turns.size());
    r.onsets = static_cast<int>(pts.size());
    r.summary = mt.movement.name + ": no critical zone (" + mt.zone_error + "); ratios not computed.";
  } else {
    r = analyze_movement(mt.movement.name, mt.junction, frame, static_cast<int>(turns.size()), pts, params);
  }
  points.insert(points.end(), pts.begin(), pts.end());
  return r;
}

}  // namespace

CtpAnalysis analyze_ctp(const maps::LaneletMap& map, const std::vector<Track>& tracks, const AnalysisParams& params) {
  params.validate();
  const auto t0 = std::chrono::steady_clock::now();
  CtpAnalysis a;
  a.tracks = tracks.size();
  a.junctions = maps::find_junctions(map, params.junction);
  a.map_turns = maps::left_turns_of_map(map, a.junctions, params.junction);
  a.coverage = lanelet_coverage(map, tracks);
  a.movement_counts = count_movements(a.junctions, tracks, params.junction);
  a.turns = find_left_turns(a.junctions, tracks, params);
  std::map<std::string, std::vector<std::size_t>> by_movement;
  for (std::size_t i = 0; i < a.turns.size(); ++i) by_movement[a.turns[i].movement.name].push_back(i);
  for (const maps::MapTurn& mt : a.map_turns) {
    const auto it = by_movement.find(mt.movement.name);
    if (it == by_movement.end()) continue;
    a.movements.push_back(analyze_map_turn(mt, it->second, a.turns, tracks, params, a.points));
  }
  a.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return a;
}

namespace {

using nlohmann::json;

json v2(geometry::Vec2 p) { return json::array({p.x, p.y}); }

json parameters_json(const AnalysisParams& params) {
  json p;
  p["feature"] = name_of(params.feature);
  p["k"] = params.k;
  p["k_max"] = params.k_max;
  p["seed"] = params.seed;
  p["restarts"] = params.restarts;
  p["bootstrap_samples"] = params.bootstrap_samples;
  p["confidence"] = params.confidence;
  p["evenness_tolerance"] = params.evenness_tolerance;
  p["min_onsets"] = params.min_onsets;
  p["onset"] = {{"signal", name_of(params.onset.signal)},
                {"smoothing_window_s", params.onset.smoothing_window_s},
                {"yaw_rate_threshold_radps", params.onset.yaw_rate_threshold_radps},
                {"curvature_threshold_1pm", params.onset.curvature_threshold_1pm},
                {"min_speed_mps", params.onset.min_speed_mps},
                {"search_before_entry_m", params.onset.search_before_entry_m}};
  const maps::JunctionParams& jp = params.junction;
  p["intersection"] = {{"join_tolerance_m", jp.join_tolerance_m},
                       {"min_crossing_angle_rad", jp.min_crossing_angle_rad},
                       {"approach_heading_tolerance_rad", jp.approach_heading_tolerance_rad},
                       {"approach_gap_m", jp.approach_gap_m},
                       {"gate_margin_m", jp.gate_margin_m},
                       {"heading_window_m", jp.heading_window_m},
                       {"stop_line_search_m", jp.stop_line_search_m},
                       {"left_turn_min_rad", jp.left_turn_min_rad},
                       {"left_turn_max_rad", jp.left_turn_max_rad}};
  return p;
}

json road_ends_json(const std::vector<maps::RoadEnd>& ends) {
  json out = json::array();
  for (const auto& e : ends) {
    out.push_back({{"name", e.name}, {"heading_rad", e.heading_rad}, {"lanes", e.gates.size()}});
  }
  return out;
}

json junctions_json(const std::vector<maps::Junction>& junctions) {
  json out = json::array();
  for (const maps::Junction& j : junctions) {
    out.push_back({{"index", j.index}, {"control", j.control}, {"area_lanelets", j.area.size()},
                   {"approaches", road_ends_json(j.approaches)}, {"exits", road_ends_json(j.exits)}});
  }
  return out;
}

json clusters_json(const std::vector<ClusterStat>& clusters) {
  json out = json::array();
  for (const ClusterStat& c : clusters) {
    out.push_back({{"ratio", c.centre_ratio},
                   {"distance_m", c.centre_distance_m},
                   {"position", v2(c.centre_position)},
                   {"size", c.size},
                   {"spread_ratio", c.spread_ratio},
                   {"spread_m", c.spread_m},
                   {"ci_low", c.ci_low},
                   {"ci_high", c.ci_high}});
  }
  return out;
}

json movement_json(const MovementResult& m, const std::vector<maps::MapTurn>& map_turns) {
  json jm;
  jm["movement"] = m.name;
  jm["intersection"] = m.junction;
  jm["L_m"] = m.frame.L_m;
  jm["A"] = v2(m.frame.A);
  jm["start_heading_rad"] = m.frame.heading_rad;
  for (const maps::MapTurn& mt : map_turns) {
    if (mt.movement.name != m.name) continue;
    jm["entry_lanelet"] = mt.geometry.entry_lanelet;
    jm["A_on_stop_line"] = mt.geometry.on_stop_line;
    if (mt.zone) {
      jm["C"] = v2(mt.zone->C);
      jm["E"] = v2(mt.zone->E);
      jm["turn_angle_rad"] = mt.zone->turn_angle_rad;
    }
  }
  jm["left_turns"] = m.left_turns;
  jm["onsets"] = m.onsets;
  jm["clustered"] = m.clustered;
  jm["clusters"] = clusters_json(m.clusters);
  json fits = json::array();
  for (const FitForK& f : m.fits) {
    fits.push_back({{"k", f.k}, {"inertia", f.inertia}, {"silhouette", f.silhouette ? json(*f.silhouette) : json(nullptr)}});
  }
  jm["fit_per_k"] = fits;
  jm["best_k_by_silhouette"] = m.best_k;
  if (m.spacing) {
    jm["spacing"] = {{"gaps", m.spacing->gaps},
                     {"relative_deviation", m.spacing->relative_deviation},
                     {"ci_low", m.spacing->ci_low},
                     {"ci_high", m.spacing->ci_high},
                     {"verdict", name_of(m.spacing->verdict)}};
  }
  jm["summary"] = m.summary;
  return jm;
}

}  // namespace

void write_turn_points_csv(const std::string& path, const std::vector<TurnPoint>& points) {
  std::string out = "file,track_id,movement,onset_x_m,onset_y_m,distance_m,ratio,time_s,peak_yaw_rate_radps,cluster\n";
  for (const TurnPoint& p : points) {
    out += fmt::format("{},{},{},{:.3f},{:.3f},{:.3f},{:.4f},{:.2f},{:.4f},{}\n", p.file, p.track_id, p.movement,
                       p.onset.x, p.onset.y, p.distance_m, p.ratio, p.time_s, p.peak_yaw_rate_radps, p.cluster);
  }
  write_file_atomic(path, out);
}

void write_clusters_json(const std::string& path, const CtpAnalysis& a, const AnalysisParams& params,
                         const std::string& map_file, const std::vector<std::string>& track_inputs) {
  json j;
  j["map"] = map_file;
  j["tracks_inputs"] = track_inputs;
  j["tracks"] = a.tracks;
  j["analysis_seconds"] = a.seconds;
  j["positions"] = a.coverage.positions;
  j["positions_in_lanelet"] = a.coverage.inside;
  j["fraction_in_lanelet"] = a.coverage.fraction();
  j["parameters"] = parameters_json(params);
  j["intersections"] = junctions_json(a.junctions);
  json counts = json::array();
  for (const auto& c : a.movement_counts) {
    counts.push_back({{"movement", c.name}, {"kind", maps::to_string(c.kind)}, {"tracks", c.tracks}});
  }
  j["movement_counts"] = counts;
  json ms = json::array();
  for (const MovementResult& m : a.movements) ms.push_back(movement_json(m, a.map_turns));
  j["movements"] = ms;
  write_file_atomic(path, j.dump(2) + "\n");
}

bool write_ratio_params(const std::string& path, const MovementResult& m, std::string* why) {
  intersection::PathParams pp;
  pp.ratios.clear();
  for (const ClusterStat& c : m.clusters) pp.ratios.push_back(c.centre_ratio);
  try {
    if (pp.ratios.empty()) throw InvalidInputError("no clusters");
    pp.validate("paths");
  } catch (const InvalidInputError& e) {
    if (why) *why = e.what();
    return false;
  }
  std::string out = fmt::format("# Critical ratios learnt from recorded left turns ({}: {} onsets, L = {:.2f} m).\n", m.name,
                                m.onsets, m.frame.L_m);
  out += "# Written by ctp analyze-ctp; the section has the format of the intersection files' paths section.\n";
  out += "paths:\n  ratios: [";
  for (std::size_t i = 0; i < pp.ratios.size(); ++i) out += (i ? ", " : "") + fmt::format("{:.3f}", pp.ratios[i]);
  out += "]\n";
  out += fmt::format("  min_turn_radius_m: {}\n  goal_beyond_exit_m: {}\n  conflict_distance_m: {}\n", pp.min_turn_radius_m,
                     pp.goal_beyond_exit_m, pp.conflict_distance_m);
  write_file_atomic(path, out);
  return true;
}

}  // namespace ctp::interaction
