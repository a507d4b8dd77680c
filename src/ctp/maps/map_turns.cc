#include "ctp/maps/map_turns.h"

#include <cmath>
#include <numbers>

#include "ctp/common/error.h"

namespace ctp::maps {

intersection::TurnSpec turn_spec(const MovementGeometry& g) {
  intersection::TurnSpec s;
  s.start = {g.A, g.start_heading_rad};
  s.start_divider = g.B;
  s.exit = {g.E, g.exit_heading_rad};
  s.exit_divider = g.D;
  return s;
}

std::vector<MapTurn> left_turns_of_map(const LaneletMap& map, const std::vector<Junction>& junctions,
                                       const JunctionParams& params) {
  params.validate();
  std::vector<MapTurn> out;
  const StopLineIndex stop_lines(map);
  for (const Junction& junction : junctions) {
    for (const RoadEnd& a : junction.approaches) {
      for (const RoadEnd& e : junction.exits) {
        const Movement m = make_movement(junction, a.index, e.index, params);
        if (m.kind != TurnKind::kLeft) continue;
        MapTurn t;
        t.junction = junction.index;
        t.movement = m;
        t.geometry = movement_geometry(map, junction, m, params, stop_lines);
        t.spec = turn_spec(t.geometry);
        try {
          t.zone = intersection::critical_zone(t.spec);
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

MapTurns find_map_turns(const LaneletMap& map, const JunctionParams& params, const std::string& where) {
  MapTurns out;
  out.junctions = find_junctions(map, params);
  if (out.junctions.empty()) {
    throw InvalidInputError(where + ": no intersection found (no two lanelets whose centrelines cross)");
  }
  out.turns = left_turns_of_map(map, out.junctions, params);
  if (out.turns.empty()) {
    throw InvalidInputError(where + ": no left-turn movement at its " + std::to_string(out.junctions.size()) +
                            " intersection(s)");
  }
  return out;
}

const Junction& junction_of(const std::vector<Junction>& junctions, const MapTurn& turn) {
  for (const Junction& j : junctions) {
    if (j.index == turn.junction) return j;
  }
  throw Error("movement " + turn.movement.name + ": intersection " + std::to_string(turn.junction) + " not found");
}

MapRoute make_route(const LaneletMap& map, const Junction& junction, const Movement& m, const JunctionParams& params,
                    double beyond_m, const std::optional<geometry::Pose2>& entry) {
  return make_route(m, movement_geometry(map, junction, m, params), beyond_m, entry);
}

MapRoute make_route(const Movement& m, const MovementGeometry& g, double beyond_m, const std::optional<geometry::Pose2>& entry) {
  MapRoute r;
  r.name = "oncoming_" + m.name + "_" + std::string(to_string(m.kind));
  r.movement = m;
  r.entry = entry ? *entry : geometry::Pose2{g.A, g.start_heading_rad};
  r.exit = {g.E, g.exit_heading_rad};
  if (m.kind == TurnKind::kStraight) {
    r.exit.heading_rad = r.entry.heading_rad;
  }
  try {
    r.path = intersection::route_path(r.entry, r.exit, beyond_m);
  } catch (const GeometryError& err) {
    r.error = err.what();
  }
  return r;
}

MapRoute make_lane_route(const LaneletMap& map, const Movement& m, const MovementGeometry& g, double beyond_m) {
  if (g.area_lanelets.empty()) return make_route(m, g, beyond_m);
  MapRoute r;
  r.name = "lane_" + m.name + "_" + std::string(to_string(m.kind));
  r.movement = m;
  r.entry = {g.A, g.start_heading_rad};
  r.exit = {g.E, g.exit_heading_rad};
  // The points: A, kLead_m on along the start heading (every route of a lane leaves A, and
  // continues behind it, along the lane's heading), the area lanelets' centrelines from twice
  // that past A, then beyond_m straight on along the exit heading.
  constexpr double kLead_m = 2.0;
  constexpr double kMinStep_m = 1.5;  // centreline points closer than this to the last kept one are skipped
  const geometry::Vec2 u = geometry::unit(g.start_heading_rad);
  std::vector<geometry::Vec2> pts{g.A, g.A + u * kLead_m};
  for (int li : g.area_lanelets) {
    for (const geometry::Vec2& p : map.lanelets.at(static_cast<std::size_t>(li)).centreline) {
      const bool ahead = pts.size() > 2 || (p - g.A).dot(u) >= 2.0 * kLead_m;
      if (ahead && geometry::distance(p, pts.back()) >= kMinStep_m) pts.push_back(p);
    }
  }
  pts.push_back(pts.back() + geometry::unit(g.exit_heading_rad) * beyond_m);
  // The polyline with every corner rounded by the arc tangent to both legs, within half of each
  // leg (continuous in position and heading, as Path requires).
  std::vector<geometry::Segment> segments;
  auto heading = [&](std::size_t i) { return std::atan2(pts[i + 1].y - pts[i].y, pts[i + 1].x - pts[i].x); };
  geometry::Pose2 at{g.A, heading(0)};
  for (std::size_t i = 1; i + 1 < pts.size(); ++i) {
    const double turn = geometry::wrap_angle(heading(i) - heading(i - 1));
    const double t_m = 0.5 * std::min(geometry::distance(pts[i - 1], pts[i]), geometry::distance(pts[i], pts[i + 1]));
    const double line_m = (pts[i] - at.position).dot(geometry::unit(at.heading_rad)) - (std::abs(turn) < 1e-6 ? 0.0 : t_m);
    if (line_m > 1e-9) segments.push_back(geometry::Segment::line(at, line_m));
    if (!segments.empty()) at = segments.back().end();
    if (std::abs(turn) < 1e-6) continue;
    segments.push_back(geometry::Segment::arc(at, t_m / std::tan(0.5 * std::abs(turn)), turn));
    at = segments.back().end();
  }
  segments.push_back(geometry::Segment::line(at, std::max(1e-3, (pts.back() - at.position).dot(geometry::unit(at.heading_rad)))));
  try {
    r.path = geometry::Path(std::move(segments));
  } catch (const GeometryError& err) {
    r.error = err.what();
  }
  return r;
}

namespace {

int opposite_approach(const Junction& junction, int approach, const JunctionParams& params) {
  const double own = junction.approaches.at(static_cast<std::size_t>(approach)).heading_rad;
  int opposite = -1;
  double best = params.approach_heading_tolerance_rad;
  for (const RoadEnd& a : junction.approaches) {
    const double off = std::abs(geometry::wrap_angle(a.heading_rad - own - std::numbers::pi));
    if (off <= best) {
      best = off;
      opposite = a.index;
    }
  }
  return opposite;
}

}  // namespace

std::vector<MapRoute> oncoming_routes(const LaneletMap& map, const Junction& junction, const MapTurn& turn,
                                      const JunctionParams& params, double beyond_m) {
  params.validate();
  const int opposite = opposite_approach(junction, turn.movement.approach, params);
  std::vector<MapRoute> out;
  if (opposite < 0) return out;
  for (const RoadEnd& e : junction.exits) {
    const Movement m = make_movement(junction, opposite, e.index, params);
    if (m.kind == TurnKind::kUTurn) continue;
    out.push_back(make_route(map, junction, m, params, beyond_m, std::nullopt));
  }
  return out;
}

}  // namespace ctp::maps
