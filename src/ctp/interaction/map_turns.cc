#include "ctp/interaction/map_turns.h"

#include <fmt/format.h>

#include <array>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <nlohmann/json.hpp>

#include "ctp/common/error.h"

namespace ctp::interaction {

ix::TurnSpec turn_spec(const MovementGeometry& g) {
  ix::TurnSpec s;
  s.start = {g.A, g.start_heading_rad};
  s.start_divider = g.B;
  s.exit = {g.E, g.exit_heading_rad};
  s.exit_divider = g.D;
  return s;
}

std::vector<MapTurn> left_turns_of_map(const LaneletMap& map, const std::vector<Intersection>& intersections,
                                       const IntersectionParams& params) {
  params.validate();
  std::vector<MapTurn> out;
  for (const Intersection& ix : intersections) {
    for (const RoadEnd& a : ix.approaches) {
      for (const RoadEnd& e : ix.exits) {
        const Movement m = make_movement(ix, a.index, e.index, params);
        if (m.kind != TurnKind::kLeft) continue;
        MapTurn t;
        t.intersection = ix.index;
        t.movement = m;
        t.geometry = movement_geometry(map, ix, m, params);
        t.spec = turn_spec(t.geometry);
        try {
          t.zone = ix::critical_zone(t.spec);
        } catch (const GeometryError& err) {
          t.zone_error = err.what();
        }
        out.push_back(std::move(t));
      }
    }
  }
  return out;
}

const MapTurn& find_map_turn(const std::vector<MapTurn>& turns, const std::string& name) {
  std::string names;
  for (const MapTurn& t : turns) {
    if (t.movement.name == name) return t;
    names += (names.empty() ? "" : ", ") + t.movement.name;
  }
  throw InvalidInputError("movement '" + name + "': not a left-turn movement of the map; expected one of: " +
                          (names.empty() ? std::string("(none)") : names));
}

namespace {

MapRoute make_route(const LaneletMap& map, const Intersection& ix, const Movement& m, const IntersectionParams& params,
                    double beyond_m, const std::optional<geom::Pose2>& entry) {
  const MovementGeometry g = movement_geometry(map, ix, m, params);
  MapRoute r;
  r.name = "oncoming_" + m.name + "_" + to_string(m.kind);
  r.movement = m;
  r.entry = entry ? *entry : geom::Pose2{g.A, g.start_heading_rad};
  r.exit = {g.E, g.exit_heading_rad};
  if (m.kind == TurnKind::kStraight) {
    r.exit.heading_rad = r.entry.heading_rad;
  }
  try {
    r.path = ix::route_path(r.entry, r.exit, beyond_m);
  } catch (const GeometryError& err) {
    r.error = err.what();
  }
  return r;
}

int opposite_approach(const Intersection& ix, int approach, const IntersectionParams& params) {
  const double own = ix.approaches.at(static_cast<std::size_t>(approach)).heading_rad;
  int opposite = -1;
  double best = params.approach_heading_tolerance_rad;
  for (const RoadEnd& a : ix.approaches) {
    const double off = std::abs(geom::wrap_angle(a.heading_rad - own - std::numbers::pi));
    if (off <= best) {
      best = off;
      opposite = a.index;
    }
  }
  return opposite;
}

}  // namespace

std::vector<MapRoute> oncoming_routes(const LaneletMap& map, const Intersection& ix, const MapTurn& turn,
                                      const IntersectionParams& params, double beyond_m) {
  params.validate();
  const int opposite = opposite_approach(ix, turn.movement.approach, params);
  std::vector<MapRoute> out;
  if (opposite < 0) return out;
  for (const RoadEnd& e : ix.exits) {
    const Movement m = make_movement(ix, opposite, e.index, params);
    if (m.kind == TurnKind::kUTurn) continue;
    out.push_back(make_route(map, ix, m, params, beyond_m, std::nullopt));
  }
  return out;
}

namespace {

// Arms counter-clockwise from east, and the compass angle each one's traffic comes from.
constexpr std::array<ix::Arm, 4> kCcwArms{ix::Arm::east, ix::Arm::north, ix::Arm::west, ix::Arm::south};

int quarter_turns(double angle_rad) {
  const double q = std::round(geom::wrap_angle(angle_rad) / (0.5 * std::numbers::pi));
  return ((static_cast<int>(q) % 4) + 4) % 4;
}

std::vector<geom::Vec2> near_points(const std::vector<geom::Vec2>& pts, geom::Vec2 centre, double radius_m) {
  for (const geom::Vec2& p : pts) {
    if ((p - centre).norm() <= radius_m) return pts;
  }
  return {};
}

}  // namespace

MapSite build_map_site(const LaneletMap& map, const std::string& movement, const IntersectionParams& params,
                       double beyond_m) {
  params.validate();
  const std::string where = "map " + map.file;
  const std::vector<Intersection> ixs = find_intersections(map, params);
  if (ixs.empty()) throw InvalidInputError(where + ": no intersection found (no two lanelets whose centrelines cross)");
  const std::vector<MapTurn> turns = left_turns_of_map(map, ixs, params);
  if (turns.empty()) throw InvalidInputError(fmt::format("{}: no left-turn movement at its {} intersection(s)", where, ixs.size()));
  const MapTurn* turn = &turns.front();
  if (!movement.empty()) {
    try {
      turn = &find_map_turn(turns, movement);
    } catch (const InvalidInputError& e) {
      throw InvalidInputError(where + ": " + e.what());
    }
  }
  if (!turn->zone) throw InvalidInputError(fmt::format("{}: movement {}: {}", where, turn->movement.name, turn->zone_error));
  const Intersection* ix = nullptr;
  for (const auto& i : ixs) {
    if (i.index == turn->intersection) ix = &i;
  }
  if (ix == nullptr) throw Error(fmt::format("movement {}: intersection {} not found", turn->movement.name, turn->intersection));

  MapSite out;
  out.movement = turn->movement.name;
  out.intersection = turn->intersection;
  out.L_m = turn->zone->L_m;
  auto site = std::make_shared<ix::SiteGeometry>();
  site->source = std::filesystem::path(map.file).filename().string() + " movement " + turn->movement.name;
  site->file = map.file;
  site->movement = turn->movement.name;
  site->ego_turn = turn->spec;

  // Arms: the ego's from its compass direction, the others at their angle from it.
  const RoadEnd& own = ix->approaches.at(static_cast<std::size_t>(turn->movement.approach));
  const double own_from = own.heading_rad + std::numbers::pi;
  const int ego_q = quarter_turns(own_from);
  out.ego_arm = kCcwArms[static_cast<std::size_t>(ego_q)];
  site->arm_names[static_cast<int>(out.ego_arm)] = own.name;
  std::array<int, 4> arm_approach{-1, -1, -1, -1};
  std::array<double, 4> arm_error{1e9, 1e9, 1e9, 1e9};
  for (const RoadEnd& a : ix->approaches) {
    if (a.index == own.index) continue;
    const double rel = geom::wrap_angle(a.heading_rad - own.heading_rad);
    const int q = quarter_turns(rel);
    const double err = std::abs(geom::wrap_angle(rel - q * 0.5 * std::numbers::pi));
    if (q == 0) {
      out.notes.push_back("approach " + a.name + " runs beside the ego's (" + own.name + "): not an arm of the site");
      continue;
    }
    const ix::Arm arm = kCcwArms[static_cast<std::size_t>((ego_q + q) % 4)];
    const int k = static_cast<int>(arm);
    if (arm_approach[static_cast<std::size_t>(k)] >= 0) {
      const bool better = err < arm_error[static_cast<std::size_t>(k)];
      const std::string& other = ix->approaches[static_cast<std::size_t>(arm_approach[static_cast<std::size_t>(k)])].name;
      out.notes.push_back(fmt::format("approaches {} and {} both lie on the {} arm; {} is used", a.name, other,
                                      ix::to_string(arm), better ? a.name : other));
      if (!better) continue;
    }
    arm_approach[static_cast<std::size_t>(k)] = a.index;
    arm_error[static_cast<std::size_t>(k)] = err;
  }
  for (ix::Arm arm : ix::kArms) {
    const int ai = arm_approach[static_cast<std::size_t>(arm)];
    if (ai < 0) continue;
    const RoadEnd& a = ix->approaches[static_cast<std::size_t>(ai)];
    site->arm_names[static_cast<int>(arm)] = a.name;
    // Per intention, the exit nearest its nominal turn.
    std::array<std::optional<Movement>, 3> chosen;
    for (const RoadEnd& e : ix->exits) {
      const Movement m = make_movement(*ix, ai, e.index, params);
      int it = -1;
      double nominal = 0.0;
      if (m.kind == TurnKind::kLeft) {
        it = static_cast<int>(ix::Intention::left);
        nominal = 0.5 * std::numbers::pi;
      } else if (m.kind == TurnKind::kStraight) {
        it = static_cast<int>(ix::Intention::straight);
      } else if (m.kind == TurnKind::kRight) {
        it = static_cast<int>(ix::Intention::right);
        nominal = -0.5 * std::numbers::pi;
      }
      if (it < 0) continue;
      auto& c = chosen[static_cast<std::size_t>(it)];
      if (!c || std::abs(m.turn_angle_rad - nominal) < std::abs(c->turn_angle_rad - nominal)) c = m;
    }
    std::optional<geom::Pose2> entry;
    for (int it : {1, 0, 2}) {
      if (chosen[static_cast<std::size_t>(it)]) {
        const MovementGeometry g = movement_geometry(map, *ix, *chosen[static_cast<std::size_t>(it)], params);
        entry = geom::Pose2{g.A, g.start_heading_rad};
        break;
      }
    }
    for (int it = 0; it < 3; ++it) {
      const auto& m = chosen[static_cast<std::size_t>(it)];
      if (!m) continue;
      const MapRoute r = make_route(map, *ix, *m, params, beyond_m, entry);
      if (!r.path) {
        out.notes.push_back("route " + r.name + " not built: " + r.error);
        continue;
      }
      site->routes[static_cast<std::size_t>(arm)][static_cast<std::size_t>(it)] = *r.path;
    }
  }

  // The drawing: lanelets and lines within reach of the turn.
  const geom::Vec2 centre = turn->zone->C;
  const double radius_m = 3.0 * turn->zone->L_m + beyond_m;
  for (const Lanelet& l : map.lanelets) {
    if (near_points(l.polygon, centre, radius_m).empty() || l.left.size() < 2 || l.right.size() < 2) continue;
    const std::size_t n = std::max(l.left.size(), l.right.size());
    const auto lb = resample_polyline(l.left, n);
    const auto rb = resample_polyline(l.right, n);
    for (std::size_t i = 0; i + 1 < n; ++i) site->surfaces.push_back({lb[i], lb[i + 1], rb[i + 1], rb[i]});
  }
  for (const MapWay& w : map.ways) {
    if (w.points.size() < 2 || w.type.empty() || w.type == "traffic_sign" || w.type == "virtual") continue;
    if (near_points(w.points, centre, radius_m).empty()) continue;
    ix::Marking::Kind kind = ix::Marking::Kind::lane_line;
    if (w.type == "stop_line") kind = ix::Marking::Kind::stop_line;
    if (w.type == "curbstone" || w.type == "road_border" || w.type == "guard_rail") kind = ix::Marking::Kind::edge;
    if (w.type == "line_thin" && w.subtype == "solid") kind = ix::Marking::Kind::edge;
    for (std::size_t i = 0; i + 1 < w.points.size(); ++i) site->markings.push_back({kind, w.points[i], w.points[i + 1]});
  }
  site->notes = out.notes;
  out.site = std::move(site);
  return out;
}

MovementFrame movement_frame(const MapTurn& turn) {
  MovementFrame f;
  f.A = turn.spec.start.position;
  f.heading_rad = turn.spec.start.heading_rad;
  f.L_m = turn.zone ? turn.zone->L_m : 0.0;
  return f;
}

CtpAnalysis analyze_ctp(const LaneletMap& map, const std::vector<Track>& tracks, const AnalysisParams& params) {
  params.validate();
  const auto t0 = std::chrono::steady_clock::now();
  CtpAnalysis a;
  a.tracks = tracks.size();
  a.intersections = find_intersections(map, params.intersection);
  a.map_turns = left_turns_of_map(map, a.intersections, params.intersection);
  a.coverage = lanelet_coverage(map, tracks);
  a.movement_counts = count_movements(a.intersections, tracks, params.intersection);
  a.turns = find_left_turns(a.intersections, tracks, params);
  std::map<std::string, std::vector<std::size_t>> by_movement;
  for (std::size_t i = 0; i < a.turns.size(); ++i) by_movement[a.turns[i].movement.name].push_back(i);
  for (const MapTurn& mt : a.map_turns) {
    const auto it = by_movement.find(mt.movement.name);
    if (it == by_movement.end()) continue;
    const MovementFrame frame = movement_frame(mt);
    std::vector<TurnPoint> pts;
    for (std::size_t i : it->second) {
      const LeftTurn& lt = a.turns[i];
      if (lt.onset) pts.push_back(measure_turn_point(tracks[lt.track], lt, frame));
    }
    MovementResult r;
    if (!mt.zone) {
      r.name = mt.movement.name;
      r.intersection = mt.intersection;
      r.frame = frame;
      r.left_turns = static_cast<int>(it->second.size());
      r.onsets = static_cast<int>(pts.size());
      r.summary = mt.movement.name + ": no critical zone (" + mt.zone_error + "); ratios not computed.";
    } else {
      r = analyze_movement(mt.movement.name, mt.intersection, frame, static_cast<int>(it->second.size()), pts, params);
    }
    a.points.insert(a.points.end(), pts.begin(), pts.end());
    a.movements.push_back(std::move(r));
  }
  a.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return a;
}

namespace {
std::ofstream open_out(const std::string& path) {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw Error(path + ": cannot write");
  return out;
}
}  // namespace

void write_turn_points_csv(const std::string& path, const std::vector<TurnPoint>& points) {
  std::ofstream out = open_out(path);
  out << "file,track_id,movement,onset_x_m,onset_y_m,distance_m,ratio,time_s,peak_yaw_rate_radps,cluster\n";
  for (const TurnPoint& p : points) {
    out << fmt::format("{},{},{},{:.3f},{:.3f},{:.3f},{:.4f},{:.2f},{:.4f},{}\n", p.file, p.track_id, p.movement,
                       p.onset.x, p.onset.y, p.distance_m, p.ratio, p.time_s, p.peak_yaw_rate_radps, p.cluster);
  }
  if (!out) throw Error(path + ": write failed");
}

void write_clusters_json(const std::string& path, const CtpAnalysis& a, const AnalysisParams& params,
                         const std::string& map_file, const std::vector<std::string>& track_inputs) {
  using nlohmann::json;
  auto v2 = [](geom::Vec2 p) { return json::array({p.x, p.y}); };
  json j;
  j["map"] = map_file;
  j["tracks_inputs"] = track_inputs;
  j["tracks"] = a.tracks;
  j["analysis_seconds"] = a.seconds;
  j["positions"] = a.coverage.positions;
  j["positions_in_lanelet"] = a.coverage.inside;
  j["fraction_in_lanelet"] = a.coverage.fraction();
  json p;
  p["feature"] = params.feature == ClusterFeature::kPosition ? "position" : "ratio";
  p["k"] = params.k;
  p["k_max"] = params.k_max;
  p["seed"] = params.seed;
  p["restarts"] = params.restarts;
  p["bootstrap_samples"] = params.bootstrap_samples;
  p["confidence"] = params.confidence;
  p["evenness_tolerance"] = params.evenness_tolerance;
  p["min_onsets"] = params.min_onsets;
  p["onset"] = {{"signal", params.onset.signal == OnsetSignal::kYawRate ? "yaw_rate" : "curvature"},
                {"smoothing_window_s", params.onset.smoothing_window_s},
                {"yaw_rate_threshold_radps", params.onset.yaw_rate_threshold_radps},
                {"curvature_threshold_1pm", params.onset.curvature_threshold_1pm},
                {"min_speed_mps", params.onset.min_speed_mps},
                {"search_before_entry_m", params.onset.search_before_entry_m}};
  const auto& ip = params.intersection;
  p["intersection"] = {{"join_tolerance_m", ip.join_tolerance_m},
                       {"min_crossing_angle_rad", ip.min_crossing_angle_rad},
                       {"approach_heading_tolerance_rad", ip.approach_heading_tolerance_rad},
                       {"approach_gap_m", ip.approach_gap_m},
                       {"gate_margin_m", ip.gate_margin_m},
                       {"heading_window_m", ip.heading_window_m},
                       {"stop_line_search_m", ip.stop_line_search_m},
                       {"left_turn_min_rad", ip.left_turn_min_rad},
                       {"left_turn_max_rad", ip.left_turn_max_rad}};
  j["parameters"] = p;
  json ixs = json::array();
  for (const Intersection& ix : a.intersections) {
    json approaches = json::array();
    for (const auto& e : ix.approaches) approaches.push_back({{"name", e.name}, {"heading_rad", e.heading_rad}, {"lanes", e.gates.size()}});
    json exits = json::array();
    for (const auto& e : ix.exits) exits.push_back({{"name", e.name}, {"heading_rad", e.heading_rad}, {"lanes", e.gates.size()}});
    ixs.push_back({{"index", ix.index}, {"control", ix.control}, {"area_lanelets", ix.area.size()},
                   {"approaches", approaches}, {"exits", exits}});
  }
  j["intersections"] = ixs;
  json counts = json::array();
  for (const auto& c : a.movement_counts) counts.push_back({{"movement", c.name}, {"kind", to_string(c.kind)}, {"tracks", c.tracks}});
  j["movement_counts"] = counts;
  json ms = json::array();
  for (const MovementResult& m : a.movements) {
    json jm;
    jm["movement"] = m.name;
    jm["intersection"] = m.intersection;
    jm["L_m"] = m.frame.L_m;
    jm["A"] = v2(m.frame.A);
    jm["start_heading_rad"] = m.frame.heading_rad;
    for (const MapTurn& mt : a.map_turns) {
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
    json cl = json::array();
    for (const ClusterStat& c : m.clusters) {
      cl.push_back({{"ratio", c.centre_ratio},
                    {"distance_m", c.centre_distance_m},
                    {"position", v2(c.centre_position)},
                    {"size", c.size},
                    {"spread_ratio", c.spread_ratio},
                    {"spread_m", c.spread_m},
                    {"ci_low", c.ci_low},
                    {"ci_high", c.ci_high}});
    }
    jm["clusters"] = cl;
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
                       {"verdict", m.spacing->verdict}};
    }
    jm["summary"] = m.summary;
    ms.push_back(jm);
  }
  j["movements"] = ms;
  std::ofstream out = open_out(path);
  out << j.dump(2) << "\n";
  if (!out) throw Error(path + ": write failed");
}

bool write_ratio_params(const std::string& path, const MovementResult& m, std::string* why) {
  ix::PathParams pp;
  pp.ratios.clear();
  for (const ClusterStat& c : m.clusters) pp.ratios.push_back(c.centre_ratio);
  try {
    if (pp.ratios.empty()) throw InvalidInputError("no clusters");
    pp.validate("paths");
  } catch (const InvalidInputError& e) {
    if (why) *why = e.what();
    return false;
  }
  std::ofstream out = open_out(path);
  out << fmt::format("# Critical ratios learnt from recorded left turns ({}: {} onsets, L = {:.2f} m).\n", m.name,
                     m.onsets, m.frame.L_m);
  out << "# Written by ctp analyze-ctp; the section has the format of the intersection files' paths section.\n";
  out << "paths:\n  ratios: [";
  for (std::size_t i = 0; i < pp.ratios.size(); ++i) out << (i ? ", " : "") << fmt::format("{:.3f}", pp.ratios[i]);
  out << "]\n";
  out << fmt::format("  min_turn_radius_m: {}\n  goal_beyond_exit_m: {}\n  conflict_distance_m: {}\n", pp.min_turn_radius_m,
                     pp.goal_beyond_exit_m, pp.conflict_distance_m);
  return static_cast<bool>(out);
}

}  // namespace ctp::interaction
