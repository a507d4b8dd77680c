#pragma once
/// The intersections of a Lanelet2 map, found from the map's topology and geometry alone (no ids,
/// coordinates or stop-line positions of particular scenarios).
///
/// Method (docs/interaction.md):
///  1. Lanelet B succeeds A when A's bounds end where B's bounds start (shared nodes, or end points
///     within `join_tolerance_m`).
///  2. Two lanelets conflict when their centrelines cross at an angle of at least
///     `min_crossing_angle_rad` and they are not successor/predecessor, do not start together
///     (a split) and do not end together (a merge). Conflicting lanelets are the intersection area;
///     conflicts and successor links between such lanelets join them into one intersection (a map
///     may hold several), and a lanelet between two of them (predecessor and successor both in
///     the area) is added too.
///  3. Entry gates are the start edges of area lanelets without a predecessor in the area; exit
///     gates the end edges of area lanelets without a successor in it. Gates with similar heading
///     (`approach_heading_tolerance_rad`) and nearby centres (`approach_gap_m`) form one approach
///     (entries) or one exit road (exits).
///  4. A movement is (approach, exit road); its turn is the exit heading minus the approach heading.

#include <optional>
#include <string>
#include <vector>

#include "ctp/geometry/vec2.h"
#include "ctp/interaction/lanelet_map.h"
#include "ctp/interaction/tracks.h"

namespace ctp::interaction {

/// Thresholds of the intersection finder. Defaults and reasons: docs/interaction.md.
struct IntersectionParams {
  double join_tolerance_m = 0.3;                     ///< bound ends closer than this join lanelets
  double min_crossing_angle_rad = 0.35;              ///< 20 deg: shallower crossings are lane changes, not conflicts
  double approach_heading_tolerance_rad = 0.61;      ///< 35 deg: gates of one approach point the same way
  double approach_gap_m = 12.0;                      ///< gates of one approach lie within this distance of each other
  double gate_margin_m = 0.5;                        ///< gates are widened by this on each side when tracks cross them
  double heading_window_m = 5.0;                     ///< approach/exit headings are measured over this length of lane
  double stop_line_search_m = 4.0;                   ///< a stop line this close to an entry gate is the start of the turn
  double left_turn_min_rad = 0.785;                  ///< 45 deg: a movement turning left by 45..135 deg is a left turn
  double left_turn_max_rad = 2.356;                  ///< 135 deg
  /// Throws InvalidInputError naming the field.
  void validate() const;
};

/// A directed edge across a lane (from its left bound to its right bound) at the start or the end
/// of an area lanelet.
struct Gate {
  int lanelet = -1;            ///< index into LaneletMap::lanelets
  geom::Vec2 left, right;      ///< bound points
  geom::Vec2 centre;           ///< centreline point
  double heading_rad = 0.0;    ///< direction of travel through the gate
};

/// The lanes that enter (approach) or leave (exit road) the intersection in one direction.
struct RoadEnd {
  int index = 0;
  std::string name;            ///< compass name of the direction of travel (an approach whose traffic
                               ///< heads south, coming from the north, is "S"; an exit leading east
                               ///< is "E"), numbered when two share one ("N2")
  double heading_rad = 0.0;    ///< mean direction of travel
  std::vector<Gate> gates;
};

/// One intersection of a map.
struct Intersection {
  int index = 0;
  std::vector<int> area;       ///< lanelet indices of the intersection area
  std::vector<RoadEnd> approaches;
  std::vector<RoadEnd> exits;
  std::string control;         ///< regulatory elements of its lanelets: all_way_stop, right_of_way, ... ("" if none)
};

/// Lanelet successor graph of a map (indices into LaneletMap::lanelets).
struct LaneletGraph {
  std::vector<std::vector<int>> successors;
  std::vector<std::vector<int>> predecessors;
};
LaneletGraph build_lanelet_graph(const LaneletMap& map, double join_tolerance_m);

/// All intersections of the map, largest area first. May be empty (a map without conflicts).
std::vector<Intersection> find_intersections(const LaneletMap& map, const IntersectionParams& params = {});

/// Kind of a movement, from its turn angle.
enum class TurnKind { kLeft, kRight, kStraight, kUTurn };
const char* to_string(TurnKind k);
TurnKind classify_turn(double turn_angle_rad, const IntersectionParams& params);

/// A movement: from an approach to an exit road.
struct Movement {
  int approach = -1;
  int exit = -1;
  double turn_angle_rad = 0.0;  ///< exit heading minus approach heading, wrapped
  TurnKind kind = TurnKind::kStraight;
  std::string name;             ///< e.g. "S>W" (approach name > exit name)
};
Movement make_movement(const Intersection& ix, int approach, int exit, const IntersectionParams& params);

/// Where a track passes through an intersection.
struct TrackPassage {
  int approach = -1;
  int exit = -1;
  int entry_gate_lanelet = -1;
  int exit_gate_lanelet = -1;
  std::size_t entry_sample = 0;  ///< sample before the entry crossing
  std::size_t exit_sample = 0;   ///< sample after the exit crossing
};
/// The first entry-gate crossing (moving along the gate) and the first exit-gate crossing after it;
/// nullopt if the track does not both enter and leave the intersection.
std::optional<TrackPassage> find_passage(const Track& track, const Intersection& ix, const IntersectionParams& params);

/// Where one movement's turn starts and ends, from the map: the data of ix::TurnSpec.
struct MovementGeometry {
  geom::Vec2 A;               ///< entry lane centreline on its stop line (or its gate if no stop line)
  double start_heading_rad = 0.0;
  geom::Vec2 B;               ///< the entry road's divider (left bound of its leftmost entry lane) on that line
  geom::Vec2 E;               ///< exit lane centreline where it leaves the intersection
  double exit_heading_rad = 0.0;
  geom::Vec2 D;               ///< the exit road's divider at E
  int entry_lanelet = -1;
  int exit_lanelet = -1;
  bool on_stop_line = false;  ///< A was placed on a stop line of the map
};
/// Chooses the entry and exit lanelets of the movement (connected through the area if the map
/// connects them; the leftmost such pair) and measures A, B, D, E and the headings.
MovementGeometry movement_geometry(const LaneletMap& map, const Intersection& ix, const Movement& m,
                                   const IntersectionParams& params);

/// Intersection of segments p0-p1 and q0-q1: the fraction along p, or nullopt.
std::optional<double> segment_crossing(geom::Vec2 p0, geom::Vec2 p1, geom::Vec2 q0, geom::Vec2 q1);

}  // namespace ctp::interaction
