#include "ctp/maps/traffic_rules.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "ctp/common/error.h"
#include "ctp/common/testing/error_message.h"
#include "ctp/maps/map_turns.h"
#include "ctp/maps/test_fixtures.h"

namespace ctp::maps {
namespace {

using testing::FourWaySpec;

/// The rule of every left-turn movement of the map, by movement name.
std::vector<std::pair<std::string, MovementRule>> rules_of_turns(const LaneletMap& map) {
  const auto junctions = find_junctions(map);
  const auto turns = left_turns_of_map(map, junctions, {});
  const LaneletGraph g = build_lanelet_graph(map, JunctionParams{}.join_tolerance_m);
  const LaneletRules rules = lanelet_rules(map);
  std::vector<std::pair<std::string, MovementRule>> out;
  for (const MapTurn& t : turns) out.emplace_back(t.movement.name, movement_rule(map, g, rules, t.geometry));
  return out;
}

std::string load_error(const std::string& xml) {
  return ctp::testing::error_message([&] { return parse_lanelet_map(xml, "m.osm"); });
}

// An all-way stop of two lanes per road: the i-th ref_line is the i-th yield lanelet's stop line,
// and every left turn stops on the line its A lies on (s = 0).
TEST(TrafficRules, AllWayStopPairsEachYieldLaneletWithItsStopLine) {
  for (double rotation : {0.0, 0.9}) {
    FourWaySpec spec;
    spec.lanes = 2;
    spec.rotation_rad = rotation;
    const LaneletMap map = parse_lanelet_map(testing::four_way_osm(spec), "fourway.osm");
    const LaneletRules rules = lanelet_rules(map);
    ASSERT_EQ(rules.size(), 8U);
    for (const LaneletRule& r : rules) {
      EXPECT_EQ(r.rule, ApproachRule::all_way_stop);
      ASSERT_TRUE(r.stop_line.has_value());
      const MapWay* line = map.way(*r.stop_line);
      ASSERT_NE(line, nullptr);
      EXPECT_EQ(line->type, "stop_line");
      // The stop line lies across the lanelet's end.
      const Lanelet& ll = map.lanelets[static_cast<std::size_t>(r.lanelet)];
      const geometry::Vec2 mid = (line->points.front() + line->points.back()) * 0.5;
      EXPECT_LT(geometry::distance(mid, ll.centreline.back()), 0.5 * spec.lanes * spec.lane_width_m + spec.stop_line_back_m + 0.01);
    }
    const auto turns = rules_of_turns(map);
    ASSERT_EQ(turns.size(), 4U);
    for (const auto& [name, rule] : turns) {
      EXPECT_EQ(rule.rule, ApproachRule::all_way_stop) << name;
      EXPECT_EQ(rule.regulatory_element, 50000) << name;
      EXPECT_TRUE(rule.stop_line.has_value()) << name;
      EXPECT_NEAR(rule.stop_line_s_m, 0.0, 1e-6) << name;
      EXPECT_TRUE(requires_stop(rule.rule));
    }
  }
}

// A priority road: the minor roads' turns stop (a stop sign) or yield (none), the major roads'
// have priority; the yielding ones know the priority lanelets.
TEST(TrafficRules, PriorityRoadGivesStopYieldAndPriority) {
  for (bool sign : {true, false}) {
    FourWaySpec spec;
    spec.priority_east_west = true;
    spec.minor_stop_sign = sign;
    const LaneletMap map = parse_lanelet_map(testing::four_way_osm(spec), "fourway.osm");
    int minor = 0, major = 0;
    for (const auto& [name, rule] : rules_of_turns(map)) {
      // Names are of the direction of travel: N and S are the minor roads' approaches.
      const bool from_minor = name.front() == 'N' || name.front() == 'S';
      if (from_minor) {
        ++minor;
        EXPECT_EQ(rule.rule, sign ? ApproachRule::stop : ApproachRule::yield) << name;
        EXPECT_EQ(rule.priority_lanelets.size(), 2U) << name;
        EXPECT_TRUE(rule.stop_line.has_value()) << name;
        EXPECT_NEAR(rule.stop_line_s_m, 0.0, 1e-6) << name;
      } else {
        ++major;
        EXPECT_EQ(rule.rule, ApproachRule::priority) << name;
        EXPECT_FALSE(requires_stop(rule.rule));
      }
    }
    EXPECT_EQ(minor, 2);
    EXPECT_EQ(major, 2);
  }
}

// The index by lanelet lists exactly each lanelet's rules, in the map's relation order.
TEST(TrafficRules, EachLaneletListsItsOwnRulesInOrder) {
  FourWaySpec spec;
  spec.lanes = 2;
  spec.all_way_stop = false;
  spec.priority_east_west = true;
  const LaneletMap map = parse_lanelet_map(testing::four_way_osm(spec), "fourway.osm");
  const LaneletRules rules = lanelet_rules(map);
  ASSERT_FALSE(rules.empty());
  std::size_t listed = 0;
  for (std::size_t li = 0; li < map.lanelets.size(); ++li) {
    std::vector<std::size_t> expected;
    for (std::size_t k = 0; k < rules.size(); ++k) {
      if (rules.all()[k].lanelet == static_cast<int>(li)) expected.push_back(k);
    }
    const auto of = rules.of(static_cast<int>(li));
    EXPECT_EQ(std::vector<std::size_t>(of.begin(), of.end()), expected) << li;
    listed += of.size();
  }
  EXPECT_EQ(listed, rules.size());
  EXPECT_TRUE(rules.of(-1).empty());
  EXPECT_TRUE(rules.of(static_cast<int>(map.lanelets.size())).empty());
}

TEST(TrafficRules, NoRelationNoRule) {
  FourWaySpec spec;
  spec.all_way_stop = false;
  const LaneletMap map = parse_lanelet_map(testing::four_way_osm(spec), "fourway.osm");
  EXPECT_TRUE(lanelet_rules(map).empty());
  for (const auto& [name, rule] : rules_of_turns(map)) {
    EXPECT_EQ(rule.rule, ApproachRule::none) << name;
    EXPECT_EQ(rule.describe(), "none");
  }
}

// A ref_line elsewhere than A: its crossing with the approach, along the approach, wherever the
// line lies and whatever the heading.
TEST(TrafficRules, TheStopLineIsWhereTheRefLineCrossesTheApproach) {
  for (double heading : {0.0, 1.0, -2.5}) {
    for (double ahead : {-6.0, -1.5, 0.0, 2.0}) {
      LaneletMap map;
      Lanelet ll;
      ll.id = 7;
      map.lanelets.push_back(ll);
      const geometry::Vec2 a{100.0, 50.0};
      const geometry::Vec2 h = geometry::unit(heading);
      MapWay line;
      line.id = 9;
      line.type = "stop_line";
      // Across the lane, slanted, offset to one side.
      line.points = {a + h * (ahead - 0.3) + h.left() * 2.5, a + h * (ahead + 0.2) - h.left() * 1.0};
      map.ways.push_back(line);
      RegulatoryElement re;
      re.id = 42;
      re.subtype = "all_way_stop";
      re.ref_lines = {9};
      re.yield_lanelets = {7};
      map.regulatory_elements.push_back(re);
      MovementGeometry g;
      g.A = a;
      g.start_heading_rad = heading;
      g.entry_lanelet = 0;
      LaneletGraph graph;
      graph.successors.resize(1);
      graph.predecessors.resize(1);
      const MovementRule r = movement_rule(map, graph, lanelet_rules(map), g);
      EXPECT_EQ(r.rule, ApproachRule::all_way_stop);
      EXPECT_EQ(r.lanelet, 7);
      // The line crosses the approach 1/3.5 of the way from its left end.
      EXPECT_NEAR(r.stop_line_s_m, ahead - 0.3 + 0.5 * (2.5 / 3.5), 1e-9) << heading << " " << ahead;
    }
  }
}

// Malformed relations are refused when the map is read, naming the relation and its line.
TEST(TrafficRules, MalformedRelationsAreRefusedNamingTheRelation) {
  FourWaySpec spec;
  spec.lanes = 2;
  std::string xml = testing::four_way_osm(spec);
  // One ref_line fewer than yield lanelets.
  const std::string first_line = xml.substr(xml.find("<member type=\"way\" ref=\"", xml.find("<relation id=\"50000\"")));
  std::string fewer = xml;
  fewer.erase(fewer.find(first_line), first_line.find('\n') + 1);
  const std::string e1 = load_error(fewer);
  EXPECT_NE(e1.find("<relation id=\"50000\">: all_way_stop with 7 ref_line way(s) and 8 yield lanelet(s); expected one ref_line per yield lanelet"),
            std::string::npos) << e1;
  EXPECT_EQ(e1.rfind("m.osm:", 0), 0U) << e1;
  // A right_of_way member in an all-way stop.
  std::string row = xml;
  row.replace(row.find("role=\"yield\""), 12, "role=\"right_of_way\"");
  EXPECT_NE(load_error(row).find("all_way_stop with 1 right_of_way member(s); expected none"), std::string::npos) << load_error(row);
  // A yield member that is not a lanelet.
  std::string not_lanelet = xml;
  const std::size_t y = not_lanelet.find("type=\"relation\" ref=\"", not_lanelet.find("<relation id=\"50000\""));
  const std::size_t q = not_lanelet.find('"', y + 21);
  not_lanelet.replace(y, q - y, "type=\"way\" ref=\"10000");
  EXPECT_NE(load_error(not_lanelet).find("member role 'yield' refers to way 10000, which is not a lanelet of the map"), std::string::npos)
      << load_error(not_lanelet);
  // A right_of_way without priority lanelets.
  FourWaySpec pri;
  pri.priority_east_west = true;
  std::string no_priority = testing::four_way_osm(pri);
  std::size_t at = 0;
  const std::size_t rel = no_priority.find("<relation id=\"50001\"");
  while ((at = no_priority.find("role=\"right_of_way\"", rel)) != std::string::npos && at < no_priority.find("</relation>", rel)) {
    const std::size_t b = no_priority.rfind('\n', at);
    no_priority.erase(b, no_priority.find('\n', at) - b);
  }
  EXPECT_NE(load_error(no_priority).find("<relation id=\"50001\">: right_of_way with 0 right_of_way and 1 yield member(s); expected at least one of each"),
            std::string::npos) << load_error(no_priority);
}

}  // namespace
}  // namespace ctp::maps
