#pragma once
/// From a Lanelet2 map to the planner's geometry: every left-turn movement of every intersection
/// of the map as an ix::TurnSpec, with its critical zone (the same code as the parametric
/// intersections). `ctp paths --map` and the CTP analysis both start here.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "ctp/interaction/analysis.h"
#include "ctp/interaction/intersection_map.h"
#include "ctp/interaction/lanelet_map.h"
#include "ctp/intersection/intersection.h"
#include "ctp/intersection/turn.h"

namespace ctp::interaction {

/// The TurnSpec of a movement measured on the map.
ix::TurnSpec turn_spec(const MovementGeometry& g);

/// One left-turn movement of a map.
struct MapTurn {
  int intersection = 0;
  Movement movement;
  MovementGeometry geometry;
  ix::TurnSpec spec;
  std::optional<ix::CriticalZone> zone;  ///< nullopt when critical_zone() rejects the geometry
  std::string zone_error;                ///< its message then
};

/// Every (approach, exit) pair of every intersection that turns left, in intersection, approach,
/// exit order.
std::vector<MapTurn> left_turns_of_map(const LaneletMap& map, const std::vector<Intersection>& intersections,
                                       const IntersectionParams& params);

/// The movement named `name` (e.g. "S>E", or "ix1:W>S"); throws InvalidInputError listing the
/// names that exist.
const MapTurn& find_map_turn(const std::vector<MapTurn>& turns, const std::string& name);

/// A route of a vehicle coming the other way (from the approach opposite the turn's), for the
/// conflict regions of the candidate paths.
struct MapRoute {
  std::string name;                ///< oncoming_<movement>_<kind>, e.g. oncoming_S>S_straight
  Movement movement;
  geom::Pose2 entry;               ///< on its stop line (or gate), heading into the intersection
  geom::Pose2 exit;                ///< where it leaves the intersection
  std::optional<geom::Path> path;  ///< ix::route_path(entry, exit, beyond_m); nullopt if it cannot be built
  std::string error;               ///< why not, then
};
/// The opposite approach is the one heading most nearly against the turn's approach (within
/// approach_heading_tolerance_rad of the reverse); every exit it can reach but a U-turn gives one
/// route. Empty when no approach comes the other way. A straight movement (turn below
/// left_turn_min_rad) is built straight through, with ix::route_path's S-bend absorbing the
/// lateral offset: the headings of a map's lanes are never exactly parallel, and a slightly bent
/// road would otherwise give lines that do not meet ahead of the entry.
std::vector<MapRoute> oncoming_routes(const LaneletMap& map, const Intersection& ix, const MapTurn& turn,
                                      const IntersectionParams& params, double beyond_m = 30.0);

/// A left-turn movement of a map as an intersection the planner and the simulator can use
/// (ix::IntersectionSpec::site): the ego's turn, and for each other approach one route per
/// intention. Arms are assigned relative to the ego's approach: the ego's arm is the compass
/// direction it comes from (nearest of N/E/S/W), and every other approach takes the arm at its
/// angle from the ego's, rounded to a quarter turn (the approach opposite the ego's is the opposite
/// arm). All routes of an arm start from one entry pose (the straight movement's, else the first
/// one's), as the parametric intersection's routes all start in one lane, so that an approaching
/// vehicle's position says nothing of its intention before it turns. For each intention the exit
/// closest to the nominal turn (left +90, straight 0, right -90 deg) is taken.
struct MapSite {
  std::shared_ptr<const ix::SiteGeometry> site;
  ix::Arm ego_arm = ix::Arm::south;
  std::string movement;            ///< the ego's movement, e.g. "S>E"
  int intersection = 0;
  double L_m = 0.0;
  std::vector<std::string> notes;  ///< approaches, movements and routes left out, and why
};
/// Throws InvalidInputError (naming the map and the movement) when the map has no intersection or
/// no such left-turn movement, or its critical zone cannot be built. `movement` empty: the first
/// left-turn movement listed by left_turns_of_map.
MapSite build_map_site(const LaneletMap& map, const std::string& movement, const IntersectionParams& params = {},
                       double beyond_m = 30.0);

/// The frame for ratios: A and the approach heading of the spec, L of the zone.
MovementFrame movement_frame(const MapTurn& turn);

/// The whole analysis of recorded tracks on a map.
struct CtpAnalysis {
  std::vector<Intersection> intersections;
  std::vector<MapTurn> map_turns;
  LaneletCoverage coverage;
  std::vector<MovementCount> movement_counts;  ///< every movement, every kind
  std::vector<LeftTurn> turns;                 ///< every left turn found
  std::vector<TurnPoint> points;               ///< the onsets, measured in their movement's frame
  std::vector<MovementResult> movements;       ///< per left-turn movement with at least one left turn
  std::size_t tracks = 0;
  double seconds = 0.0;                        ///< wall time of the analysis (not the loading)
};
CtpAnalysis analyze_ctp(const LaneletMap& map, const std::vector<Track>& tracks, const AnalysisParams& params);

/// DIR/turn_points.csv: file,track_id,movement,onset_x_m,onset_y_m,distance_m,ratio,time_s,peak_yaw_rate_radps,cluster
void write_turn_points_csv(const std::string& path, const std::vector<TurnPoint>& points);
/// DIR/clusters.json: inputs, parameters, coverage, movement counts and per movement L, the
/// centres, sizes, spread, intervals, the fit per k, the spacing and the summary.
void write_clusters_json(const std::string& path, const CtpAnalysis& a, const AnalysisParams& params,
                         const std::string& map_file, const std::vector<std::string>& track_inputs);
/// A planner parameter file (YAML `paths:` section, as in the intersection and scenario files)
/// with the movement's learnt ratios. Returns false (and writes nothing) if they are not valid
/// planner ratios (strictly increasing in [0, 1)); `why` says why.
bool write_ratio_params(const std::string& path, const MovementResult& m, std::string* why);

}  // namespace ctp::interaction
