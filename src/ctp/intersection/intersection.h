#pragma once
/// A parametric four-arm intersection (north, east, south, west), its lanes and stop lines, the
/// ego's turn across traffic and the routes of the other vehicles. World frame: origin at the
/// crossing of the two road centrelines, x east, y north, metres.
///
/// Right-hand traffic is the reference; left-hand traffic is its mirror image: every lateral
/// offset flips sign through one factor (`side()`), and the turn across traffic becomes a right turn.

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "ctp/common/enum_names.h"
#include "ctp/common/params.h"
#include "ctp/geometry/path.h"
#include "ctp/intersection/turn.h"

namespace ctp::intersection {

enum class Arm { north = 0, east = 1, south = 2, west = 3 };
enum class Intention { left = 0, straight = 1, right = 2 };
enum class TrafficSide { right, left };

inline constexpr std::array<Arm, 4> kArms{Arm::north, Arm::east, Arm::south, Arm::west};
inline constexpr std::array<Intention, 3> kIntentions{Intention::left, Intention::straight, Intention::right};

inline constexpr NamedValue<Arm> kArmNames[] = {{Arm::north, "north"}, {Arm::east, "east"}, {Arm::south, "south"}, {Arm::west, "west"}};
constexpr std::span<const NamedValue<Arm>> enum_names(Arm) { return kArmNames; }
inline constexpr NamedValue<Intention> kIntentionNames[] = {
    {Intention::left, "left"}, {Intention::straight, "straight"}, {Intention::right, "right"}};
constexpr std::span<const NamedValue<Intention>> enum_names(Intention) { return kIntentionNames; }
inline constexpr NamedValue<TrafficSide> kTrafficSideNames[] = {{TrafficSide::right, "right"}, {TrafficSide::left, "left"}};
constexpr std::span<const NamedValue<TrafficSide>> enum_names(TrafficSide) { return kTrafficSideNames; }

inline std::string_view to_string(Arm arm) { return name_of(arm); }
inline std::string_view to_string(Intention intention) { return name_of(intention); }
inline std::string_view to_string(TrafficSide side) { return name_of(side); }
/// Throw InvalidInputError naming `field` and the accepted values.
inline Arm parse_arm(std::string_view text, const std::string& field) { return parse_named<Arm>(text, field); }
inline Intention parse_intention(std::string_view text, const std::string& field) { return parse_named<Intention>(text, field); }
inline TrafficSide parse_traffic_side(std::string_view text, const std::string& field) {
  return parse_named<TrafficSide>(text, field);
}

/// One arm of the intersection. Lanes are counted from the road centreline outwards (0 innermost).
struct ArmSpec {
  int lanes_in = 2;            ///< lanes towards the intersection
  int lanes_out = 2;           ///< lanes away from it
  double lane_width_m = 3.5;
  /// Distance of the stop line from the intersection centre; unset: the crossing road's edge
  /// plus IntersectionSpec::stop_line_setback_m.
  std::optional<double> stop_line_m;

  template <typename V>
  void describe(V& v) {
    v.field(lanes_in, {.name = "lanes_in", .doc = "lanes towards the intersection", .range = params::between(0, 8)});
    v.field(lanes_out, {.name = "lanes_out", .doc = "lanes away from it", .range = params::between(0, 8)});
    v.field(lane_width_m, {.name = "lane_width_m", .unit = "m", .doc = "lane width", .range = params::between(2.0, 6.0)});
    // Upper bound: an intersection is tens of metres across (kilometres sampled every few
    // centimetres ran out of memory or time).
    v.field(stop_line_m, {.name = "stop_line_m", .unit = "m", .doc = "distance of the stop line from the intersection centre",
                          .range = params::above_to(0.0, 200.0), .unset = "the crossing road's edge plus stop_line_setback_m"});
  }
  /// At least one lane.
  void check_relations(const std::string& where) const;
};

/// A straight line of the road drawing.
struct Marking {
  enum class Kind { centre_line, lane_line, stop_line, edge };
  Kind kind = Kind::lane_line;
  geometry::Vec2 a, b;
};

/// An intersection given by measured geometry instead of parameters: a left-turn movement of a
/// Lanelet2 map (built by ctp::maps::build_map_site). The arms are labels relative to the
/// ego's approach (the approach opposite the ego's is the opposite arm, and so on), each holding at
/// most one route per intention; a site has one lane per arm (lane 0). Immutable once built.
struct SiteGeometry {
  std::string source;                  ///< what it was built from, e.g. "MA.osm movement S>E"
  std::string file;                    ///< the map file, as given
  std::string movement;                ///< the ego's movement in the map's names, e.g. "S>E"
  std::vector<std::string> notes;      ///< what the builder left out, and why
  TurnSpec ego_turn;                   ///< A, B, E, D of the ego's movement
  /// routes[arm][intention]: the path of a vehicle arriving on that arm (s = 0 on its stop line or
  /// entry gate); nullopt where the map has no such movement.
  std::array<std::array<std::optional<geometry::Path>, 3>, 4> routes;
  std::array<std::string, 4> arm_names;   ///< the map's approach and movement names per arm ("" = none)
  std::vector<std::array<geometry::Vec2, 4>> surfaces;  ///< road surface (lanelet strips) for drawing
  std::vector<Marking> markings;          ///< lane bounds and stop lines for drawing
};

/// The description read from an intersection file (docs/intersection.md).
struct IntersectionSpec {
  std::string name = "default";
  std::array<ArmSpec, 4> arms{};            ///< indexed by Arm
  TrafficSide traffic = TrafficSide::right;
  double stop_line_setback_m = 4.0;         ///< default stop line: crossing road edge + this (crosswalk and margin)
  double arm_length_m = 40.0;               ///< drawn length of each arm past its stop line; routes run this far out
  Arm ego_approach = Arm::south;            ///< the arm the ego arrives on
  int ego_lane = 0;                         ///< the ego's inbound lane (0: next to the centreline)
  int ego_target_lane = 0;                  ///< the outbound lane it turns into
  PathParams paths{};                       ///< CTP ratios and path parameters
  /// Set: the intersection is this measured site (a map's movement); `arms`, `traffic`, the lanes
  /// and stop lines above are then unused (right-hand traffic, one lane per arm).
  std::shared_ptr<const SiteGeometry> site;

  const ArmSpec& arm(Arm a) const { return arms[static_cast<int>(a)]; }
  ArmSpec& arm(Arm a) { return arms[static_cast<int>(a)]; }

  /// The top-level fields of an intersection file; its sections `arms`, `ego` and `paths` are
  /// ArmSpec, EgoLaneSection and PathParams.
  template <typename V>
  void describe(V& v) {
    v.field(name, {.name = "name", .doc = "the intersection's name (a column of episodes.csv)"});
    v.field(traffic, {.name = "traffic", .doc = "right- or left-hand traffic"});
    v.field(stop_line_setback_m, {.name = "stop_line_setback_m", .unit = "m",
                                  .doc = "default stop line: the crossing road's edge plus this (crosswalk and margin)",
                                  .range = params::between(0.0, 100.0)});
    v.field(arm_length_m, {.name = "arm_length_m", .unit = "m", .doc = "drawn length of each arm past its stop line; routes run this far out",
                           .range = params::between(1.0, 1000.0)});
  }
  /// Throws FieldError naming the field (prefixed by `where`, the section's path in its file) and
  /// what was expected.
  void validate(const std::string& where = "") const;
};

/// The `ego` section of an intersection file (its fields are IntersectionSpec members).
struct EgoLaneSection {
  IntersectionSpec& x;
  template <typename V>
  void describe(V& v) {
    v.field(x.ego_approach, {.name = "approach", .doc = "the arm the ego arrives on"});
    v.field(x.ego_lane, {.name = "lane", .doc = "the ego's inbound lane (0: next to the centreline)", .range = params::between(0, 7)});
    v.field(x.ego_target_lane, {.name = "target_lane", .doc = "the outbound lane it turns into", .range = params::between(0, 7)});
  }
};

/// The route of another vehicle for one approach and intention.
struct Route {
  std::string name;  ///< oncoming_<approach>_<intention>
  Arm approach = Arm::north;
  Intention intention = Intention::straight;
  Arm exit_arm = Arm::south;
  int entry_lane = 0;
  int exit_lane = 0;
  geometry::Path path;   ///< s = 0 on the approach's stop line
};

class Intersection {
 public:
  /// Validates the description (InvalidInputError) and resolves the stop lines.
  explicit Intersection(IntersectionSpec spec);

  const IntersectionSpec& spec() const { return spec_; }
  /// +1 in right-hand traffic, -1 in left-hand traffic: the mirror factor of every lateral offset.
  double side() const { return spec_.traffic == TrafficSide::right ? 1.0 : -1.0; }
  /// The turn across oncoming traffic: left in right-hand traffic, right in left-hand traffic.
  Intention crossing_turn() const { return spec_.traffic == TrafficSide::right ? Intention::left : Intention::right; }

  /// Unit vector from the centre out along the arm.
  static geometry::Vec2 out_direction(Arm arm);
  /// Resolved stop-line distance from the centre.
  double stop_line_m(Arm arm) const { return stop_line_m_[static_cast<int>(arm)]; }
  /// Distance from the centre to the near edge of the crossing road, seen from this arm.
  double crossing_edge_m(Arm arm) const { return crossing_edge_m_[static_cast<int>(arm)]; }
  /// The arm a vehicle arriving on `from` leaves by with the given intention.
  static Arm exit_arm(Arm from, Intention intention);

  /// Centre of inbound lane `lane` on the arm's stop line, heading into the intersection.
  geometry::Pose2 entry_pose(Arm arm, int lane) const;
  /// Centre of outbound lane `lane` at the arm's stop-line distance, heading out.
  geometry::Pose2 exit_pose(Arm arm, int lane) const;
  /// Where the arm's road centreline meets its stop line.
  geometry::Vec2 divider_point(Arm arm) const;

  /// The ego's turn across traffic (A to E), from the spec's approach and lanes.
  TurnSpec ego_turn() const;
  /// Critical zone, CTPs, candidate paths and the baseline for the ego, with spec().paths.
  TurnPaths ego_paths() const;
  /// Routes of other vehicles for every approach but the ego's and every intention that has a
  /// lane to leave by: left from the innermost lane into the innermost lane, right from the
  /// outermost into the outermost, straight from the innermost into the innermost.
  std::vector<Route> routes() const;
  /// The route from inbound lane `lane` of `approach` for `intention`, keeping to the same lane
  /// number on the exit arm (clamped to its outbound lanes). Throws InvalidInputError if the arm has
  /// no such inbound lane or the exit arm has no outbound lane.
  Route route_from(Arm approach, int lane, Intention intention) const;
  /// Whether a vehicle arriving on `approach` can leave with `intention` (there is a lane to leave by).
  bool has_route(Arm approach, Intention intention) const;
  /// The measured site, or nullptr for a parametric intersection.
  const SiteGeometry* site() const { return spec_.site.get(); }

  /// Road surface rectangles (one per arm, from the centre out) and the lane markings.
  std::vector<std::array<geometry::Vec2, 4>> road_surfaces() const;
  std::vector<Marking> markings() const;

 private:
  IntersectionSpec spec_;
  std::array<double, 4> stop_line_m_{};
  std::array<double, 4> crossing_edge_m_{};
};

}  // namespace ctp::intersection
