#pragma once
/// The map's rules for an approach, from its Lanelet2 regulatory elements (Lanelet2's AllWayStop
/// and RightOfWay, lanelet2_core/doc/RegulatoryElementTagging.md):
///  - `all_way_stop`: every `yield` lanelet stops; its stop line is the `ref_line` at the same
///    position in the relation (one per yield lanelet, or none: then the lanelet's end);
///  - `right_of_way`: the `yield` lanelets give way to the `right_of_way` lanelets (the priority
///    road), stopping first where the relation `refers` to a stop sign; its one `ref_line` (if
///    any) is the stop line of every yield lanelet.
/// A rule sits on the last lanelet of an approach before the junction (Lanelet2: "only one
/// lanelet of a chain ... the last lanelet before the intersection begins"), so the rule of a
/// movement is looked up on its entry lanelet and the lanelets leading into it. Malformed
/// relations are refused when the map is read (load_lanelet_map names the relation and its line).

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "ctp/common/enum_names.h"
#include "ctp/maps/junctions.h"
#include "ctp/maps/lanelet_map.h"

namespace ctp::maps {

/// What a lanelet's driver must do at the junction ahead.
enum class ApproachRule : std::uint8_t {
  none,          ///< no rule of the map (the planner yields to every vehicle it perceives, as everywhere)
  priority,      ///< a right_of_way lanelet: the others give way to it
  yield,         ///< a right_of_way yield lanelet: give way to the priority road
  stop,          ///< a right_of_way yield lanelet with a stop sign: a full stop at the line, then give way
  all_way_stop,  ///< a yield lanelet of an all_way_stop: a full stop at the line, then the junction's order
};
inline constexpr NamedValue<ApproachRule> kApproachRuleNames[] = {{ApproachRule::none, "none"},
                                                                  {ApproachRule::priority, "priority"},
                                                                  {ApproachRule::yield, "yield"},
                                                                  {ApproachRule::stop, "stop"},
                                                                  {ApproachRule::all_way_stop, "all_way_stop"}};
constexpr std::span<const NamedValue<ApproachRule>> enum_names(ApproachRule) { return kApproachRuleNames; }
inline std::string_view to_string(ApproachRule r) { return name_of(r); }
/// A full stop at the stop line is required (stop, all_way_stop).
constexpr bool requires_stop(ApproachRule r) { return r == ApproachRule::stop || r == ApproachRule::all_way_stop; }

/// One rule of one lanelet, from one regulatory element.
struct LaneletRule {
  int lanelet = -1;                        ///< index into LaneletMap::lanelets
  std::int64_t regulatory_element = 0;     ///< the relation's id
  ApproachRule rule = ApproachRule::none;
  std::optional<std::int64_t> stop_line;   ///< the ref_line way that is this lanelet's stop line
  std::vector<std::int64_t> priority_lanelets;  ///< yield / stop: the right_of_way lanelets' ids
};

/// The rules of a map (lanelet_rules) and, per lanelet, which of them it carries: indexed once per
/// map, asked by movement_rule for every movement.
class LaneletRules {
 public:
  LaneletRules(std::vector<LaneletRule> rules, std::size_t lanelets);
  /// Every rule, in the map's relation order.
  const std::vector<LaneletRule>& all() const { return rules_; }
  std::size_t size() const { return rules_.size(); }
  bool empty() const { return rules_.empty(); }
  std::vector<LaneletRule>::const_iterator begin() const { return rules_.begin(); }
  std::vector<LaneletRule>::const_iterator end() const { return rules_.end(); }
  /// The positions in all() of lanelet `lanelet`'s rules (an index into LaneletMap::lanelets), in
  /// the map's relation order; none for an index outside the map.
  std::span<const std::size_t> of(int lanelet) const;

 private:
  std::vector<LaneletRule> rules_;
  std::vector<std::vector<std::size_t>> of_lanelet_;
};

/// Every rule of the map's all_way_stop and right_of_way relations, per lanelet, in the map's
/// relation order (other subtypes: speed limits, traffic lights and signs, are not rules here).
LaneletRules lanelet_rules(const LaneletMap& map);

/// The rule of a movement's approach, where its ego must obey it.
struct MovementRule {
  ApproachRule rule = ApproachRule::none;
  std::int64_t regulatory_element = 0;   ///< 0: none
  std::int64_t lanelet = 0;              ///< the lanelet (id) that carries it: the entry lanelet or one leading into it
  std::optional<std::int64_t> stop_line; ///< the ref_line way (nullopt: the movement's own stop line, at A)
  /// Where the stop line crosses the approach, along it from A (s = (p - A) . h; 0 without a
  /// ref_line, or when the ref_line is the line A lies on).
  double stop_line_s_m = 0.0;
  std::vector<std::int64_t> priority_lanelets;
  std::string describe() const;          ///< e.g. "all_way_stop (regulatory element 50001, stop line way 10036 at s = -0.04 m)"
};

/// The rule of `turn`'s approach: the first rule other than `priority` found on its entry lanelet
/// or, breadth first, on the lanelets leading into it (at most `depth` predecessors back); a
/// `priority` one if that is all there is; none otherwise.
MovementRule movement_rule(const LaneletMap& map, const LaneletGraph& graph, const LaneletRules& rules,
                           const MovementGeometry& geometry, int depth = 3);

}  // namespace ctp::maps
