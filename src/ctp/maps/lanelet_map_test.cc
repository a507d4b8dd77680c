#include "ctp/maps/lanelet_map.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <numbers>
#include <string>

#include "ctp/common/error.h"
#include "ctp/common/testing/error_message.h"
#include "ctp/maps/test_fixtures.h"

namespace ctp::maps {
namespace {

TEST(UtmProjector, DatasetOriginAndIndependentScale) {
  const UtmProjector proj(0.0, 0.0);
  EXPECT_EQ(proj.zone(), 31);
  EXPECT_TRUE(proj.north());
  EXPECT_NEAR(proj.origin_utm().x, 166021.443, 1e-3);  // SOURCES.md: E0
  EXPECT_NEAR(proj.origin_utm().y, 0.0, 1e-6);
  EXPECT_NEAR(proj.forward(0.0, 0.0).x, 0.0, 1e-9);
  // Independent check from the transverse-Mercator series: 3 deg west of the central meridian the
  // scale is k0 (1 + dl^2 / 2) = 1.000970; a 0.01 deg step is 1105.74 m of meridian (plus the
  // N tan(phi) dl^2/2 term, 1.53 m) north and N cos(phi) 0.01 deg = 1113.19 m east.
  EXPECT_NEAR(proj.forward(0.01, 0.0).y, 1106.83, 0.1);
  EXPECT_NEAR(proj.forward(0.0, 0.01).x, 1114.27, 0.1);
  // Not a flat scaling: the y of a point near the dataset's maps differs from lat * 111 km.
  const geometry::Vec2 p = proj.forward(0.0094, 0.0085);
  EXPECT_GT(std::abs(p.y - 0.0094 * 110574.3), 1.0);
  const auto [lat, lon] = proj.reverse(p);
  EXPECT_NEAR(lat, 0.0094, 1e-10);
  EXPECT_NEAR(lon, 0.0085, 1e-10);
  EXPECT_THROW(UtmProjector(85.0, 0.0), InvalidInputError);
  // Another origin uses its own zone.
  const UtmProjector munich(48.137, 11.575);
  EXPECT_EQ(munich.zone(), 32);
  EXPECT_NEAR(munich.forward(48.137, 11.575).x, 0.0, 1e-6);
}

std::string m_error(const std::string& xml) {
  return ctp::testing::error_message([&] { return parse_lanelet_map(xml, "m.osm"); });
}

std::string one_lanelet(const std::string& far_node) {
  return "<osm>\n<node id=\"1\" lat=\"0\" lon=\"0\"/>\n<node id=\"2\" " + far_node +
         "/>\n<node id=\"3\" lat=\"0.00003\" lon=\"0\"/>\n<node id=\"4\" lat=\"0.00003\" lon=\"0.0001\"/>\n"
         "<way id=\"10\"><nd ref=\"1\"/><nd ref=\"2\"/></way>\n<way id=\"11\"><nd ref=\"3\"/><nd ref=\"4\"/></way>\n"
         "<relation id=\"20\"><member type=\"way\" ref=\"10\" role=\"left\"/><member type=\"way\" ref=\"11\" role=\"right\"/>"
         "<tag k=\"type\" v=\"lanelet\"/></relation>\n</osm>\n";
}

// Points the projection cannot take name the file, line and node (GeographicLib's own message
// names neither); a bound kilometres long (coordinates gone wrong) is refused before its
// centreline (a point every 0.5 m) is allocated.
TEST(LaneletMap, CoordinatesOutOfRangeAndRunawayLengthsNameTheElement) {
  EXPECT_EQ(one_lanelet("lat=\"0\" lon=\"0.0001\"").empty(), false);
  EXPECT_EQ(m_error(one_lanelet("lat=\"0\" lon=\"0.0001\"")), "(no error)");
  const std::string e = m_error(one_lanelet("lat=\"0\" lon=\"150\""));
  EXPECT_EQ(e.rfind("m.osm:3: <node id=\"2\">: lat 0, lon 150: outside the range of UTM zone 31", 0), 0U) << e;
  const std::string far = m_error(one_lanelet("lat=\"0\" lon=\"1\""));
  EXPECT_EQ(far.rfind("m.osm:8: <relation id=\"20\">: a bound ", 0), 0U) << far;
  EXPECT_NE(far.find("m long; expected at most 5000 m"), std::string::npos) << far;
}

TEST(LaneletMap, LoadsTheSyntheticFourWay) {
  testing::FourWaySpec spec;
  spec.rotation_rad = 0.4;
  const LaneletMap map = parse_lanelet_map(testing::four_way_osm(spec), "fourway.osm");
  EXPECT_EQ(map.lanelets.size(), 20U);
  EXPECT_EQ(map.ways_of_type("stop_line").size(), 4U);
  ASSERT_EQ(map.regulatory_elements.size(), 1U);
  EXPECT_EQ(map.regulatory_elements[0].subtype, "all_way_stop");
  EXPECT_EQ(map.regulatory_elements[0].ref_lines.size(), 4U);
  EXPECT_EQ(map.regulatory_elements[0].yield_lanelets.size(), 4U);
  // The south inbound lane: its centreline starts 58 m south of the centre, on the lane's middle.
  const Lanelet& in = map.lanelets[0];
  EXPECT_EQ(in.regulatory_elements.size(), 1U);
  const geometry::Vec2 expected = testing::to_map(spec, {1.75, -58.0});
  EXPECT_NEAR(geometry::distance(in.centreline.front(), expected), 0.0, 2e-3);  // projection round trip
  EXPECT_TRUE(in.contains(testing::to_map(spec, {1.75, -20.0})));
  EXPECT_TRUE(in.contains(testing::to_map(spec, {0.1, -20.0})));
  EXPECT_FALSE(in.contains(testing::to_map(spec, {-0.1, -20.0})));
  EXPECT_FALSE(in.contains(testing::to_map(spec, {1.75, -7.0})));
  EXPECT_EQ(map.find_lanelet(testing::to_map(spec, {1.75, -20.0})), 0);
  EXPECT_EQ(map.find_lanelet(testing::to_map(spec, {30.0, 30.0})), -1);
}

const std::string kNodes =
    "<node id=\"1\" lat=\"0.0090\" lon=\"0.0090\"/><node id=\"2\" lat=\"0.0091\" lon=\"0.0090\"/>"
    "<node id=\"3\" lat=\"0.0090\" lon=\"0.00903\"/><node id=\"4\" lat=\"0.0091\" lon=\"0.00903\"/>";
const std::string kWays =
    "<way id=\"10\"><nd ref=\"1\"/><nd ref=\"2\"/><tag k=\"type\" v=\"line_thin\"/><tag k=\"subtype\" v=\"solid\"/></way>"
    "<way id=\"11\"><nd ref=\"4\"/><nd ref=\"3\"/><tag k=\"type\" v=\"curbstone\"/></way>";

std::string osm(const std::string& body) { return "<?xml version=\"1.0\"?>\n<osm version=\"0.6\">\n" + body + "\n</osm>\n"; }

TEST(LaneletMap, ReversedRightBoundIsTurnedAround) {
  const std::string text = osm(kNodes + kWays +
                               "<relation id=\"30\"><member type=\"way\" ref=\"10\" role=\"left\"/>"
                               "<member type=\"way\" ref=\"11\" role=\"right\"/><tag k=\"type\" v=\"lanelet\"/></relation>");
  const LaneletMap map = parse_lanelet_map(text, "m.osm");
  ASSERT_EQ(map.lanelets.size(), 1U);
  const Lanelet& l = map.lanelets[0];
  EXPECT_EQ(l.right_nodes.front(), 3);
  EXPECT_EQ(map.way(11)->type, "curbstone");
  EXPECT_EQ(map.way(10)->subtype, "solid");
  // Heading north (lat increases), the right bound is east of the left bound.
  EXPECT_GT(l.right.front().x, l.left.front().x);
  EXPECT_GT(l.centreline.back().y, l.centreline.front().y);
  EXPECT_TRUE(l.contains((l.left[0] + l.right[1]) * 0.5));
}

std::string map_error(const std::string& text) {
  return ctp::testing::error_message([&] { return parse_lanelet_map(text, "bad.osm"); });
}

TEST(LaneletMap, MalformedMapsGiveClearErrors) {
  const std::string lanelet =
      "<relation id=\"30\"><member type=\"way\" ref=\"10\" role=\"left\"/>"
      "<member type=\"way\" ref=\"11\" role=\"right\"/><tag k=\"type\" v=\"lanelet\"/></relation>";
  EXPECT_NE(map_error("<osm><node id=\"1\"").find("bad.osm:1: not well-formed XML"), std::string::npos);
  EXPECT_NE(map_error("<?xml version=\"1.0\"?><map/>").find("no <osm> root"), std::string::npos);
  EXPECT_NE(map_error(osm("<node id=\"1\" lat=\"x\" lon=\"0\"/>")).find("bad.osm:3: <node id=\"1\">: attribute 'lat'"),
            std::string::npos);
  EXPECT_NE(map_error(osm("<node id=\"1\" lon=\"0\"/>")).find("attribute 'lat': expected degrees"), std::string::npos);
  EXPECT_NE(map_error(osm("<node id=\"1\" lat=\"100\" lon=\"0\"/>")).find("attribute 'lat'"), std::string::npos);
  EXPECT_NE(map_error(osm("<node id=\"q\" lat=\"0\" lon=\"0\"/>")).find("attribute 'id': expected an integer id"),
            std::string::npos);
  EXPECT_NE(map_error(osm(kNodes + "<node id=\"1\" lat=\"0\" lon=\"0\"/>")).find("duplicate node id"), std::string::npos);
  EXPECT_NE(map_error(osm(kNodes + "<way id=\"10\"><nd ref=\"99\"/></way>")).find("<way id=\"10\">: <nd ref=\"99\"> refers to no node"),
            std::string::npos);
  EXPECT_NE(map_error(osm(kNodes + kWays +
                          "<relation id=\"30\"><member type=\"way\" ref=\"10\" role=\"left\"/><tag k=\"type\" v=\"lanelet\"/></relation>"))
                .find("<relation id=\"30\">: lanelet has 1 left and 0 right bound(s)"),
            std::string::npos);
  EXPECT_NE(map_error(osm(kNodes + kWays +
                          "<relation id=\"30\"><member type=\"way\" ref=\"10\" role=\"left\"/>"
                          "<member type=\"way\" ref=\"12\" role=\"right\"/><tag k=\"type\" v=\"lanelet\"/></relation>"))
                .find("refers to way 12, which is not a way of the map"),
            std::string::npos);
  EXPECT_NE(map_error(osm(kNodes + kWays + "<way id=\"12\"><nd ref=\"1\"/></way>" +
                          "<relation id=\"30\"><member type=\"way\" ref=\"10\" role=\"left\"/>"
                          "<member type=\"way\" ref=\"12\" role=\"right\"/><tag k=\"type\" v=\"lanelet\"/></relation>"))
                .find("right bound way 12 has 1 point(s); expected at least 2"),
            std::string::npos);
  EXPECT_NE(map_error(osm(kNodes + kWays + lanelet +
                          "<relation id=\"50\"><member type=\"relation\" ref=\"31\" role=\"yield\"/>"
                          "<tag k=\"type\" v=\"regulatory_element\"/><tag k=\"subtype\" v=\"all_way_stop\"/></relation>"))
                .find("<relation id=\"50\">: member role 'yield' refers to relation 31, which is not in the map"),
            std::string::npos);
  EXPECT_NE(map_error(osm(kNodes + kWays + lanelet +
                          "<relation id=\"50\"><member type=\"way\" ref=\"77\" role=\"ref_line\"/>"
                          "<tag k=\"type\" v=\"regulatory_element\"/></relation>"))
                .find("refers to way 77, which is not in the map"),
            std::string::npos);
  EXPECT_NE(map_error(osm(kNodes + kWays)).find("no lanelet relation"), std::string::npos);
  EXPECT_THROW(load_lanelet_map("/nonexistent/map.osm"), InvalidInputError);
}

// The memory estimate counts what the loader's peak grows with: the text, every element start,
// every <node> besides, every '=' and every line; closing tags, comments and declarations add only
// their bytes.
TEST(LaneletMap, TheParseMemoryEstimateCountsElementsAttributesAndLines) {
  const std::string empty = "<osm></osm>";
  EXPECT_EQ(parse_memory_bytes(empty), empty.size() + kParseBytesPerElement);
  const std::string text = "<?xml version=\"1.0\"?>\n<osm>\n<node id=\"1\" lat=\"0\" lon=\"0\"/>\n<!-- c -->\n<way id=\"2\"><nd ref=\"1\"/></way>\n</osm>\n";
  // elements: osm, node, way, nd; one of them a node; '=': version, id, lat, lon, id, ref; 6 lines
  EXPECT_EQ(parse_memory_bytes(text), text.size() + 4 * kParseBytesPerElement + kParseBytesPerNode + 6 * kParseBytesPerAttribute +
                                          6 * kParseBytesPerLine);
  // Each further element only adds to the estimate (a property over a growing file of nodes).
  std::string grown = text;
  std::size_t before = parse_memory_bytes(grown);
  for (int i = 0; i < 50; ++i) {
    grown.insert(grown.size() - 7, "<node id=\"" + std::to_string(i + 10) + "\" lat=\"0\" lon=\"0\"/>\n");
    const std::size_t now = parse_memory_bytes(grown);
    EXPECT_GE(now, before + kParseBytesPerElement + kParseBytesPerNode + 3 * kParseBytesPerAttribute);
    before = now;
  }
}

// A map whose loading would take more memory than the limit is refused before it is parsed, with
// the estimate, the limit and how to raise it; CTP_MAP_MEMORY_MB raises (or lowers) the limit and
// a value that is not a positive whole number is refused naming it.
TEST(LaneletMap, AMapAboveTheMemoryLimitIsRefusedUnlessTheUserAllowsIt) {
  std::string tiny = "<osm>";
  for (int i = 0; i < 20000; ++i) tiny += "<a/>";  // 80 kB of bare elements: about 2.3 MB to load
  tiny += "</osm>";
  ASSERT_EQ(::setenv("CTP_MAP_MEMORY_MB", "1", 1), 0);
  const std::string e = map_error(tiny);
  EXPECT_NE(e.find("bad.osm: 80011 bytes of XML whose elements would take about 2"), std::string::npos) << e;
  EXPECT_NE(e.find("above the limit of 1 MB"), std::string::npos) << e;
  EXPECT_NE(e.find("CTP_MAP_MEMORY_MB"), std::string::npos) << e;
  ASSERT_EQ(::setenv("CTP_MAP_MEMORY_MB", "3", 1), 0);
  EXPECT_NE(map_error(tiny).find("no lanelet relation"), std::string::npos);  // parsed: the limit is not what fails
  for (const char* bad : {"0", "-5", "2.5", "lots", ""}) {
    ASSERT_EQ(::setenv("CTP_MAP_MEMORY_MB", bad, 1), 0);
    EXPECT_NE(map_error(tiny).find(std::string("CTP_MAP_MEMORY_MB: got '") + bad + "'"), std::string::npos) << bad;
  }
  ASSERT_EQ(::unsetenv("CTP_MAP_MEMORY_MB"), 0);
  EXPECT_EQ(map_memory_limit_bytes(), kMaxMapParseBytes);
}

// Every error about an element names its file, its line and the node, way or relation by id;
// an error about a reference (<nd>, <member>) is at the reference's own line, with its owner's id.
// Each element is on a line of its own here, so that the line is the element's.
TEST(LaneletMap, ElementErrorsNameTheLineAndTheId) {
  const auto lines = [](const std::vector<std::string>& elements) {
    std::string body;
    for (const std::string& e : elements) body += e + "\n";
    return "<?xml version=\"1.0\"?>\n<osm version=\"0.6\">\n" + body + "</osm>\n";  // element k on line 3 + k
  };
  const std::vector<std::string> nodes = {"<node id=\"1\" lat=\"0.0090\" lon=\"0.0090\"/>", "<node id=\"2\" lat=\"0.0091\" lon=\"0.0090\"/>",
                                          "<node id=\"3\" lat=\"0.0090\" lon=\"0.00903\"/>", "<node id=\"4\" lat=\"0.0091\" lon=\"0.00903\"/>"};
  struct Bad {
    std::vector<std::string> tail;  ///< after the four nodes (lines 3 to 6)
    std::string expected;
  };
  const std::string left = "<member type=\"way\" ref=\"10\" role=\"left\"/>", right = "<member type=\"way\" ref=\"11\" role=\"right\"/>";
  const std::vector<std::string> ways = {"<way id=\"10\">", "<nd ref=\"1\"/>", "<nd ref=\"2\"/>", "</way>", "<way id=\"11\">", "<nd ref=\"4\"/>",
                                         "<nd ref=\"3\"/>", "</way>"};  // lines 7 to 14
  auto with = [&](std::vector<std::string> tail) {
    std::vector<std::string> all = ways;
    all.insert(all.end(), tail.begin(), tail.end());
    return all;
  };
  const std::vector<Bad> cases = {
      {{"<node id=\"5\" lat=\"95\" lon=\"0\"/>"}, "bad.osm:7: <node id=\"5\">: attribute 'lat'"},
      {{"<node id=\"5\" lat=\"0\" lon=\"east\"/>"}, "bad.osm:7: <node id=\"5\">: attribute 'lon'"},
      {{"<node id=\"2\" lat=\"0\" lon=\"0\"/>"}, "bad.osm:7: <node id=\"2\">: duplicate node id"},
      {{"<way id=\"12\">", "<nd ref=\"1\"/>", "<nd ref=\"x\"/>", "</way>"}, "bad.osm:9: <way id=\"12\">: <nd>: attribute 'ref'"},
      {{"<way id=\"12\">", "<nd ref=\"1\"/>", "<nd ref=\"99\"/>", "</way>"}, "bad.osm:9: <way id=\"12\">: <nd ref=\"99\"> refers to no node"},
      {with({"<relation id=\"30\">", left, "<member type=\"way\" ref=\"y\" role=\"right\"/>", "<tag k=\"type\" v=\"lanelet\"/>", "</relation>"}),
       "bad.osm:17: <relation id=\"30\">: <member>: attribute 'ref'"},
      {with({"<relation id=\"30\">", left, "<member type=\"way\" ref=\"12\" role=\"right\"/>", "<tag k=\"type\" v=\"lanelet\"/>", "</relation>"}),
       "bad.osm:17: <relation id=\"30\">: member role 'right' refers to way 12"},
      {with({"<relation id=\"30\">", left, right, "<tag k=\"type\" v=\"lanelet\"/>", "</relation>", "<relation id=\"50\">",
             "<member type=\"relation\" ref=\"31\" role=\"yield\"/>", "</relation>"}),
       "bad.osm:21: <relation id=\"50\">: member role 'yield' refers to relation 31"},
      {with({"<relation id=\"30\">", left, "<tag k=\"type\" v=\"lanelet\"/>", "</relation>"}), "bad.osm:15: <relation id=\"30\">: lanelet has 1 left"},
  };
  for (const Bad& b : cases) {
    std::vector<std::string> all = nodes;
    all.insert(all.end(), b.tail.begin(), b.tail.end());
    const std::string m = map_error(lines(all));
    EXPECT_NE(m.find(b.expected), std::string::npos) << b.expected << "\n" << m;
  }
}

}  // namespace
}  // namespace ctp::maps
