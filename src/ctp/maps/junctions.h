#pragma once
/// The junctions of a Lanelet2 map (where lanes cross), found from the map's topology and geometry
/// alone (no ids, coordinates or stop-line positions of particular scenarios). Not to be confused
/// with intersection::Intersection, the planner's intersection, which build_map_site (map_site.h) makes of
/// one left-turn movement of a junction.
///
/// Method (docs/interaction.md):
///  1. Lanelet B succeeds A when A's bounds end where B's bounds start (shared nodes, or end points
///     within `join_tolerance_m`).
///  2. Two lanelets conflict when their centrelines cross at an angle of at least
///     `min_crossing_angle_rad` and they are not successor/predecessor, do not start together
///     (a split) and do not end together (a merge). Conflicting lanelets are the junction area;
///     conflicts and successor links between such lanelets join them into one junction (a map
///     may hold several), and a lanelet between two of them (predecessor and successor both in
///     the area) is added too.
///  3. Entry gates are the start edges of area lanelets without a predecessor in the area; exit
///     gates the end edges of area lanelets without a successor in it. Gates with similar heading
///     (`approach_heading_tolerance_rad`) and nearby centres (`approach_gap_m`) form one approach
///     (entries) or one exit road (exits).
///  4. A movement is (approach, exit road); its turn is the exit heading minus the approach heading.

#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "ctp/common/enum_names.h"
#include "ctp/geometry/vec2.h"
#include "ctp/maps/lanelet_map.h"

namespace ctp::maps {

/// Thresholds of the junction finder. Defaults and reasons: docs/interaction.md, where (as in
/// clusters.json and the messages of validate()) they are named `intersection.<field>`.
struct JunctionParams {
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
  geometry::Vec2 left, right;      ///< bound points
  geometry::Vec2 centre;           ///< centreline point
  double heading_rad = 0.0;    ///< direction of travel through the gate
};

/// The lanes that enter (approach) or leave (exit road) the junction in one direction.
struct RoadEnd {
  int index = 0;
  std::string name;            ///< compass name of the direction of travel (an approach whose traffic
                               ///< heads south, coming from the north, is "S"; an exit leading east
                               ///< is "E"), numbered when two share one ("N2")
  double heading_rad = 0.0;    ///< mean direction of travel
  std::vector<Gate> gates;
};

/// One junction of a map.
struct Junction {
  int index = 0;
  std::vector<int> area;       ///< lanelet indices of the junction area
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

/// All junctions of the map, largest area first. May be empty (a map without conflicts).
std::vector<Junction> find_junctions(const LaneletMap& map, const JunctionParams& params = {});
/// The pairs (a < b, ascending) of lanelets whose centrelines cross at an angle within the
/// junction's bounds (params.min_crossing_angle_rad): the candidates of conflicting lanelets.
std::vector<std::pair<int, int>> crossing_lanelets(const LaneletMap& map, const JunctionParams& params);

/// Kind of a movement, from its turn angle.
enum class TurnKind { kLeft, kRight, kStraight, kUTurn };
inline constexpr NamedValue<TurnKind> kTurnKindNames[] = {{TurnKind::kLeft, "left"},
                                                          {TurnKind::kRight, "right"},
                                                          {TurnKind::kStraight, "straight"},
                                                          {TurnKind::kUTurn, "u-turn"}};
constexpr std::span<const NamedValue<TurnKind>> enum_names(TurnKind) { return kTurnKindNames; }
inline std::string_view to_string(TurnKind k) { return name_of(k); }
TurnKind classify_turn(double turn_angle_rad, const JunctionParams& params);

/// A movement: from an approach to an exit road.
struct Movement {
  int approach = -1;
  int exit = -1;
  double turn_angle_rad = 0.0;  ///< exit heading minus approach heading, wrapped
  TurnKind kind = TurnKind::kStraight;
  std::string name;             ///< e.g. "S>W" (approach name > exit name), "ix1:S>W" at junction 1
};
Movement make_movement(const Junction& junction, int approach, int exit, const JunctionParams& params);

/// Where one movement's turn starts and ends, from the map: the data of intersection::TurnSpec.
struct MovementGeometry {
  geometry::Vec2 A;               ///< entry lane centreline on its stop line (or its gate if no stop line)
  double start_heading_rad = 0.0;
  geometry::Vec2 B;               ///< the entry road's divider (left bound of its leftmost entry lane) on that line
  geometry::Vec2 E;               ///< exit lane centreline where it leaves the junction
  double exit_heading_rad = 0.0;
  geometry::Vec2 D;               ///< the exit road's divider at E
  int entry_lanelet = -1;
  int exit_lanelet = -1;
  bool on_stop_line = false;  ///< A was placed on a stop line of the map
  /// lane_geometries only: the area's lanelets from the entry lanelet to the exit lanelet, in
  /// order of travel (empty from movement_geometry).
  std::vector<int> area_lanelets;
};
/// The stop lines of a map indexed by place (a Boost.Geometry R-tree): movement_geometry looks
/// up the few near each movement instead of every stop line of the map.
class StopLineIndex {
 public:
  explicit StopLineIndex(const LaneletMap& map);
  ~StopLineIndex();
  StopLineIndex(const StopLineIndex&) = delete;
  StopLineIndex& operator=(const StopLineIndex&) = delete;
  /// The stop-line segments whose bounding boxes meet segment a-b's, in the map's order (way,
  /// then segment along it).
  std::vector<std::pair<geometry::Vec2, geometry::Vec2>> near(geometry::Vec2 a, geometry::Vec2 b) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Chooses the entry and exit lanelets of the movement (connected through the area if the map
/// connects them; the leftmost such pair) and measures A, B, D, E and the headings.
MovementGeometry movement_geometry(const LaneletMap& map, const Junction& junction, const Movement& m,
                                   const JunctionParams& params);
/// The same with the map's stop lines indexed once (for many movements of one map).
MovementGeometry movement_geometry(const LaneletMap& map, const Junction& junction, const Movement& m,
                                   const JunctionParams& params, const StopLineIndex& stop_lines);

/// Every lane of movement `m`: one geometry per (entry gate, exit gate) pair that the area
/// connects, in the order of the approach's gates, then the exit's (movement_geometry picks the
/// leftmost of them); movement_geometry's alone when the map connects none.
std::vector<MovementGeometry> lane_geometries(const LaneletMap& map, const Junction& junction, const Movement& m,
                                              const JunctionParams& params, const StopLineIndex& stop_lines);

/// Where segments p0-p1 and q0-q1 cross: the fraction along p, or nullopt.
std::optional<double> segment_crossing(geometry::Vec2 p0, geometry::Vec2 p1, geometry::Vec2 q0, geometry::Vec2 q1);

}  // namespace ctp::maps
