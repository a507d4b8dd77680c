#include "ctp/maps/map_site.h"

#include <fmt/format.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <optional>

#include "ctp/common/error.h"
#include "ctp/maps/map_turns.h"

namespace ctp::maps {
namespace {

// Arms counter-clockwise from east, and the compass angle each one's traffic comes from.
constexpr std::array<intersection::Arm, 4> kCcwArms{intersection::Arm::east, intersection::Arm::north, intersection::Arm::west, intersection::Arm::south};

int quarter_turns(double angle_rad) {
  const double q = std::round(geometry::wrap_angle(angle_rad) / (0.5 * std::numbers::pi));
  return ((static_cast<int>(q) % 4) + 4) % 4;
}

bool any_near(const std::vector<geometry::Vec2>& pts, geometry::Vec2 centre, double radius_m) {
  for (const geometry::Vec2& p : pts) {
    if ((p - centre).norm() <= radius_m) return true;
  }
  return false;
}

/// The movement asked for (the first one listed if none), with its critical zone.
const MapTurn& choose_turn(const MapTurns& all, const std::string& movement, const std::string& where) {
  const MapTurn* turn = &all.turns.front();
  if (!movement.empty()) {
    try {
      turn = &find_map_turn(all.turns, movement);
    } catch (const InvalidInputError& e) {
      throw InvalidInputError(where + ": " + e.what());
    }
  }
  if (!turn->zone) {
    throw InvalidInputError(fmt::format("{}: movement {}: {}", where, turn->movement.name, turn->zone_error));
  }
  return *turn;
}

/// The ego's arm from its compass direction and every other approach's arm from its angle to the
/// ego's approach (the approach index per arm, -1 for none); notes say which were left out.
std::array<int, 4> assign_arms(const Junction& junction, const RoadEnd& own, MapSite& out, intersection::SiteGeometry& site) {
  const int ego_q = quarter_turns(own.heading_rad + std::numbers::pi);
  out.ego_arm = kCcwArms[static_cast<std::size_t>(ego_q)];
  site.arm_names[static_cast<int>(out.ego_arm)] = own.name;
  std::array<int, 4> arm_approach{-1, -1, -1, -1};
  std::array<double, 4> arm_error{1e9, 1e9, 1e9, 1e9};
  for (const RoadEnd& a : junction.approaches) {
    if (a.index == own.index) continue;
    const double rel = geometry::wrap_angle(a.heading_rad - own.heading_rad);
    const int q = quarter_turns(rel);
    const double err = std::abs(geometry::wrap_angle(rel - q * 0.5 * std::numbers::pi));
    if (q == 0) {
      out.notes.push_back("approach " + a.name + " runs beside the ego's (" + own.name + "): not an arm of the site");
      continue;
    }
    const intersection::Arm arm = kCcwArms[static_cast<std::size_t>((ego_q + q) % 4)];
    const auto k = static_cast<std::size_t>(arm);
    if (arm_approach[k] >= 0) {
      const bool better = err < arm_error[k];
      const std::string& other = junction.approaches[static_cast<std::size_t>(arm_approach[k])].name;
      out.notes.push_back(fmt::format("approaches {} and {} both lie on the {} arm; {} is used", a.name, other,
                                      intersection::to_string(arm), better ? a.name : other));
      if (!better) continue;
    }
    arm_approach[k] = a.index;
    arm_error[k] = err;
  }
  return arm_approach;
}

/// Per intention (indexed by intersection::Intention), the movement from `approach` whose turn is nearest
/// the intention's nominal turn.
std::array<std::optional<Movement>, 3> movements_per_intention(const Junction& junction, int approach,
                                                                const JunctionParams& params) {
  std::array<std::optional<Movement>, 3> chosen;
  for (const RoadEnd& e : junction.exits) {
    const Movement m = make_movement(junction, approach, e.index, params);
    int it = -1;
    double nominal = 0.0;
    if (m.kind == TurnKind::kLeft) {
      it = static_cast<int>(intersection::Intention::left);
      nominal = 0.5 * std::numbers::pi;
    } else if (m.kind == TurnKind::kStraight) {
      it = static_cast<int>(intersection::Intention::straight);
    } else if (m.kind == TurnKind::kRight) {
      it = static_cast<int>(intersection::Intention::right);
      nominal = -0.5 * std::numbers::pi;
    }
    if (it < 0) continue;
    auto& c = chosen[static_cast<std::size_t>(it)];
    if (!c || std::abs(m.turn_angle_rad - nominal) < std::abs(c->turn_angle_rad - nominal)) c = m;
  }
  return chosen;
}

/// The routes of one arm (approach `approach`), all from one entry pose: the straight movement's,
/// else the first one's in the order left, right.
void add_arm_routes(const LaneletMap& map, const Junction& junction, intersection::Arm arm, int approach,
                    const JunctionParams& params, double beyond_m, MapSite& out, intersection::SiteGeometry& site) {
  site.arm_names[static_cast<int>(arm)] = junction.approaches[static_cast<std::size_t>(approach)].name;
  const std::array<std::optional<Movement>, 3> chosen = movements_per_intention(junction, approach, params);
  std::optional<geometry::Pose2> entry;
  for (int it : {1, 0, 2}) {
    if (chosen[static_cast<std::size_t>(it)]) {
      const MovementGeometry g = movement_geometry(map, junction, *chosen[static_cast<std::size_t>(it)], params);
      entry = geometry::Pose2{g.A, g.start_heading_rad};
      break;
    }
  }
  for (int it = 0; it < 3; ++it) {
    const auto& m = chosen[static_cast<std::size_t>(it)];
    if (!m) continue;
    const MapRoute r = make_route(map, junction, *m, params, beyond_m, entry);
    if (!r.path) {
      out.notes.push_back("route " + r.name + " not built: " + r.error);
      continue;
    }
    site.routes[static_cast<std::size_t>(arm)][static_cast<std::size_t>(it)] = *r.path;
  }
}

/// The drawing: lanelets and lines within `radius_m` of `centre`.
void add_drawing(const LaneletMap& map, geometry::Vec2 centre, double radius_m, intersection::SiteGeometry& site) {
  for (const Lanelet& l : map.lanelets) {
    if (!any_near(l.polygon, centre, radius_m) || l.left.size() < 2 || l.right.size() < 2) continue;
    const std::size_t n = std::max(l.left.size(), l.right.size());
    const auto lb = resample_polyline(l.left, n);
    const auto rb = resample_polyline(l.right, n);
    for (std::size_t i = 0; i + 1 < n; ++i) site.surfaces.push_back({lb[i], lb[i + 1], rb[i + 1], rb[i]});
  }
  for (const MapWay& w : map.ways) {
    if (w.points.size() < 2 || w.type.empty() || w.type == "traffic_sign" || w.type == "virtual") continue;
    if (!any_near(w.points, centre, radius_m)) continue;
    intersection::Marking::Kind kind = intersection::Marking::Kind::lane_line;
    if (w.type == "stop_line") kind = intersection::Marking::Kind::stop_line;
    if (w.type == "curbstone" || w.type == "road_border" || w.type == "guard_rail") kind = intersection::Marking::Kind::edge;
    if (w.type == "line_thin" && w.subtype == "solid") kind = intersection::Marking::Kind::edge;
    for (std::size_t i = 0; i + 1 < w.points.size(); ++i) site.markings.push_back({kind, w.points[i], w.points[i + 1]});
  }
}

}  // namespace

MapSite build_map_site(const LaneletMap& map, const std::string& movement, const JunctionParams& params,
                       double beyond_m) {
  params.validate();
  const std::string where = "map " + map.file;
  const MapTurns all = find_map_turns(map, params, where);
  const MapTurn& turn = choose_turn(all, movement, where);
  const Junction& junction = junction_of(all.junctions, turn);
  MapSite out;
  out.movement = turn.movement.name;
  out.junction = turn.junction;
  out.L_m = turn.zone->L_m;
  auto site = std::make_shared<intersection::SiteGeometry>();
  site->source = std::filesystem::path(map.file).filename().string() + " movement " + turn.movement.name;
  site->file = map.file;
  site->movement = turn.movement.name;
  site->ego_turn = turn.spec;
  const RoadEnd& own = junction.approaches.at(static_cast<std::size_t>(turn.movement.approach));
  const std::array<int, 4> arm_approach = assign_arms(junction, own, out, *site);
  for (intersection::Arm arm : intersection::kArms) {
    const int approach = arm_approach[static_cast<std::size_t>(arm)];
    if (approach >= 0) add_arm_routes(map, junction, arm, approach, params, beyond_m, out, *site);
  }
  add_drawing(map, turn.zone->C, 3.0 * turn.zone->L_m + beyond_m, *site);
  site->notes = out.notes;
  out.site = std::move(site);
  return out;
}

}  // namespace ctp::maps
