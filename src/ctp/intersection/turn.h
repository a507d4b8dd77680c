#pragma once
/// The high level of the planner (paper, Section II.A) for one turn across traffic: the critical
/// zone and its size L, the critical turning points (CTPs) at c_i L along the approach, and the
/// candidate paths (straight to CTP i, an arc of tangent length (1 - c_i) L, straight to the goal).
/// Works in world coordinates for any turn angle and either turn direction, so that parametric
/// intersections, left-hand traffic (a right turn) and real maps share this code.

#include <array>
#include <string>
#include <vector>

#include "ctp/common/params.h"
#include "ctp/geometry/path.h"
#include "ctp/geometry/vec2.h"

namespace ctp::intersection {

/// One turn across traffic, in world coordinates (metres, radians).
struct TurnSpec {
  geometry::Pose2 start;         ///< A: entry lane centreline on its stop line, heading into the intersection
  geometry::Vec2 start_divider;  ///< B: the entry road's centreline (between in- and outbound lanes) on that stop line
  geometry::Pose2 exit;          ///< E: target lane centreline where it leaves the intersection, heading away from it
  geometry::Vec2 exit_divider;   ///< D: the target road's centreline at the same place
};

/// Parameters of the candidate paths. Defaults and their reasons: docs/intersection.md.
struct PathParams {
  /// Critical ratios c_i, strictly increasing in [0, 1). A ratio of 0 puts a CTP at the start of
  /// the turn: its path is the road-geometry quarter circle (the baseline path).
  std::vector<double> ratios{0.2, 0.4, 0.6};
  double min_turn_radius_m = 4.5;              ///< smallest radius the ego's path may have
  double goal_beyond_exit_m = 10.0;            ///< goal: this far past E along the target lane
  double conflict_distance_m = 3.2;            ///< two paths conflict where they come closer than this
  /// Each arc of the ego's paths is entered and left through a transition of this length (at most
  /// a third of the turn's tangent length) whose curvature changes linearly (a clothoid, in 8
  /// arcs): a driver turns the wheel gradually, and a curvature step would jolt the yaw (nuPlan's
  /// yaw acceleration and jerk bounds). 0 (profile paper): line, arc, line.
  double transition_m = 3.0;
  /// The road-geometry quarter circle (ratio 0, the baseline path) among the candidates: when the
  /// ratios do not start at 0, a CTP at the start of the turn is put before them (`ctp1`; the
  /// others are numbered after it). Off (profile paper): the ratios alone (docs/planner.md,
  /// "Candidate paths").
  bool road_geometry_path = true;

  /// The ratios the candidates are built from: `ratios`, with 0 first when road_geometry_path.
  std::vector<double> candidate_ratios() const;

  template <typename V>
  void describe(V& v) {
    v.field(ratios, {.name = "ratios", .doc = "critical ratios c_i, strictly increasing; 0 puts a CTP at the start of the turn (the baseline path)",
                     .range = params::from_below(0.0, 1.0), .min_items = 1, .max_items = 32});
    v.field(min_turn_radius_m, {.name = "min_turn_radius_m", .unit = "m", .doc = "smallest radius the ego's path may have",
                                .range = params::above_to(0.0, 1000.0)});
    v.field(goal_beyond_exit_m, {.name = "goal_beyond_exit_m", .unit = "m", .doc = "the goal: this far past E along the target lane",
                                 .range = params::between(0.0, 1000.0)});
    v.field(conflict_distance_m, {.name = "conflict_distance_m", .unit = "m", .doc = "two paths conflict where they come closer than this",
                                  .range = params::above_to(0.0, 100.0)});
    v.field(transition_m, {.name = "transition_m", .unit = "m",
                           .doc = "clothoid transitions of this length (at most a third of a turn's tangent length) into and out of each arc of the ego's paths (0: the paper's line, arc, line)",
                           .range = params::between(0.0, 20.0)});
    v.field(road_geometry_path, {.name = "road_geometry_path",
                                 .doc = "put the road-geometry quarter circle (ratio 0, the baseline path) first among the candidates when the ratios do not start at 0"});
  }
  /// Ratios strictly increasing.
  void check_relations(const std::string& where) const;
  /// Throws FieldError naming the field (prefixed by `where`) and what was expected.
  void validate(const std::string& where = "paths") const { params::validate(*this, where); }
};

/// The critical zone (paper, Fig. 1 (a)): the region every left-turn path covers.
/// C is where the entry line (A, start heading) meets the target lane line (E, exit heading);
/// L = |AC|, the distance along the approach from the start of the turn to the target lane, which
/// is the side of the square bounding box anchored at A. Every path of the family ends on the
/// target lane exactly because L is measured this way (see docs/intersection.md).
struct CriticalZone {
  geometry::Vec2 A, B, C, D, E;
  double L_m = 0.0;             ///< |AC| along the approach
  double exit_span_m = 0.0;     ///< |CE| along the target lane (equals L on a symmetric intersection)
  double turn_angle_rad = 0.0;  ///< signed, exit heading minus start heading: + left, - right
  std::array<geometry::Vec2, 4> square{};  ///< the L x L bounding square: A, C, C + L*h1, A + L*h1
  std::vector<geometry::Vec2> polygon;     ///< the zone's outline A, C, E, D, B
};

/// Throws GeometryError if the two lines do not meet ahead of A and behind E, or the turn is not
/// between 30 and 150 degrees.
CriticalZone critical_zone(const TurnSpec& turn);

/// The name of candidate path `index` (from 0): ctp1, ctp2, ... (CTP i + 1 of the paper).
std::string ctp_path_name(int index);

/// A critical turning point.
struct Ctp {
  int index = 0;            ///< 1-based, as in the paper (ctp1 is the earliest)
  double ratio = 0.0;       ///< c_i
  double distance_m = 0.0;  ///< l_i = c_i L, from A along the approach
  geometry::Vec2 position;
  /// The arc's radius: without transitions the paper's R_i = (1 - c_i) L / tan(|turn| / 2), (1 - c_i) L
  /// for a right-angle turn; with them smaller (the turn still starts at the CTP and ends on the
  /// target lane), never below paths.min_turn_radius_m.
  double radius_m = 0.0;
  double transition_m = 0.0;  ///< length of each clothoid transition into and out of the arc (0: line, arc, line)
};

/// Everything the high level produces for one turn.
struct TurnPaths {
  CriticalZone zone;
  std::vector<Ctp> ctps;
  std::vector<geometry::Path> candidates;  ///< one per CTP, s = 0 at A
  geometry::Path baseline;                 ///< the paper's baseline: one arc from A (c = 0), then straight
  geometry::Vec2 goal;                     ///< where every path ends
  double baseline_radius_m = 0.0;
};

/// Throws InvalidInputError for bad parameters and GeometryError when a radius is below
/// min_turn_radius_m or a path cannot reach the goal on the target lane.
TurnPaths build_turn_paths(const TurnSpec& turn, const PathParams& params);

/// A turning route for another vehicle from `entry` (on its stop line) to the line (`exit`), with the
/// widest arc that fits between the two (tangent length min(|entry C|, |C exit|)), continued
/// `beyond_m` past `exit`. s = 0 at `entry`. Straight-through movements use turn_angle 0 and an
/// S-bend of two arcs when the lanes are offset.
geometry::Path route_path(const geometry::Pose2& entry, const geometry::Pose2& exit, double beyond_m);

}  // namespace ctp::intersection
