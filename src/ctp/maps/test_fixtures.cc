#include "ctp/maps/test_fixtures.h"

#include <fmt/format.h>

#include <array>
#include <cmath>
#include <fstream>
#include <map>
#include <numbers>
#include <unistd.h>

#include "ctp/maps/lanelet_map.h"

namespace ctp::maps::testing {
namespace {

using geometry::Vec2;
constexpr double kPi = std::numbers::pi;

struct OsmWriter {
  explicit OsmWriter(const FourWaySpec& s) : spec(s) {}
  const FourWaySpec& spec;
  UtmProjector proj{0.0, 0.0};
  std::int64_t next_node = 1000;
  std::int64_t next_way = 10000;
  std::int64_t next_rel = 30000;
  std::map<std::pair<long, long>, std::int64_t> node_ids;
  std::string nodes, ways, relations;

  std::int64_t node(Vec2 local) {
    const Vec2 p = to_map(spec, local);
    const auto key = std::make_pair(std::lround(local.x * 1000.0), std::lround(local.y * 1000.0));
    if (auto it = node_ids.find(key); it != node_ids.end()) return it->second;
    const auto [lat, lon] = proj.reverse(p);
    const std::int64_t id = next_node++;
    nodes += fmt::format("  <node id=\"{}\" visible=\"true\" version=\"1\" lat=\"{:.11f}\" lon=\"{:.11f}\" />\n", id, lat, lon);
    node_ids.emplace(key, id);
    return id;
  }
  std::int64_t way(const std::vector<Vec2>& pts, const std::string& type, const std::string& subtype) {
    const std::int64_t id = next_way++;
    ways += fmt::format("  <way id=\"{}\" visible=\"true\" version=\"1\">\n", id);
    for (const Vec2& p : pts) ways += fmt::format("    <nd ref=\"{}\" />\n", node(p));
    ways += fmt::format("    <tag k=\"type\" v=\"{}\" />\n", type);
    if (!subtype.empty()) ways += fmt::format("    <tag k=\"subtype\" v=\"{}\" />\n", subtype);
    ways += "  </way>\n";
    return id;
  }
  std::int64_t lanelet(const std::vector<Vec2>& left, const std::vector<Vec2>& right, std::vector<std::int64_t> regs = {}) {
    const std::int64_t l = way(left, "line_thin", "solid");
    const std::int64_t r = way(right, "line_thin", "solid");
    const std::int64_t id = next_rel++;
    relations += fmt::format("  <relation id=\"{}\" visible=\"true\" version=\"1\">\n", id);
    relations += fmt::format("    <member type=\"way\" ref=\"{}\" role=\"left\" />\n", l);
    relations += fmt::format("    <member type=\"way\" ref=\"{}\" role=\"right\" />\n", r);
    for (std::int64_t reg : regs) relations += fmt::format("    <member type=\"relation\" ref=\"{}\" role=\"regulatory_element\" />\n", reg);
    relations += "    <tag k=\"subtype\" v=\"road\" />\n    <tag k=\"type\" v=\"lanelet\" />\n  </relation>\n";
    return id;
  }
};

std::vector<Vec2> arc(Vec2 centre, double radius, double from_rad, double to_rad, int n = 12) {
  std::vector<Vec2> pts;
  for (int i = 0; i <= n; ++i) {
    const double a = from_rad + (to_rad - from_rad) * i / n;
    pts.push_back(centre + geometry::unit(a) * radius);
  }
  return pts;
}

Vec2 rot90(Vec2 p, int k) {
  for (int i = 0; i < k; ++i) p = p.left();
  return p;
}
std::vector<Vec2> rot90(std::vector<Vec2> pts, int k) {
  for (auto& p : pts) p = rot90(p, k);
  return pts;
}

}  // namespace

Vec2 to_map(const FourWaySpec& spec, Vec2 local) { return spec.centre + local.rotated(spec.rotation_rad); }

std::string four_way_osm(const FourWaySpec& spec) {
  OsmWriter w(spec);
  const double h = spec.box_half_m;
  const double lw = spec.lane_width_m;
  const double far = h + spec.road_length_m;
  const std::int64_t reg_id = 50000;
  const bool all_way = spec.all_way_stop && !spec.priority_east_west;
  std::vector<std::int64_t> stop_lines;  // one per yielding lane (a road's line repeated), as Lanelet2 pairs them
  std::vector<std::int64_t> yielding;
  std::array<std::vector<std::int64_t>, 4> inbound;  // per road
  std::array<std::int64_t, 4> road_stop_line{};
  // The priority road: one right_of_way relation per minor road (south: reg_id + 1, north: + 2).
  const auto regs_of = [&](int k) -> std::vector<std::int64_t> {
    if (all_way) return {reg_id};
    if (!spec.priority_east_west) return {};
    if (k == 0 || k == 2) return {reg_id + 1 + k / 2};
    return {reg_id + 1, reg_id + 2};
  };
  // Road k = 0 is the south road; k rotates it by 90 deg counter-clockwise (east, north, west).
  const int n = spec.lanes;
  for (int k = 0; k < 4; ++k) {
    if (!spec.roads[static_cast<std::size_t>(k)]) continue;
    const bool straight_ok = spec.roads[static_cast<std::size_t>((k + 2) % 4)];
    const bool left_ok = spec.roads[static_cast<std::size_t>((k + 3) % 4)];
    const bool right_ok = spec.roads[static_cast<std::size_t>((k + 1) % 4)];
    for (int i = 0; i < n; ++i) {
      const double x0 = i * lw;
      const double x1 = (i + 1) * lw;
      // Inbound lane i (heading +y in the road's frame): x in [x0, x1], from y = -far to y = -h.
      inbound[static_cast<std::size_t>(k)].push_back(w.lanelet(rot90({{x0, -far}, {x0, -h}}, k), rot90({{x1, -far}, {x1, -h}}, k), regs_of(k)));
      if (all_way) yielding.push_back(inbound[static_cast<std::size_t>(k)].back());
      // Outbound lane i (heading -y): x in [-x1, -x0], from y = -h to y = -far.
      w.lanelet(rot90({{-x0, -h}, {-x0, -far}}, k), rot90({{-x1, -h}, {-x1, -far}}, k));
      // Straight through the box.
      if (straight_ok) w.lanelet(rot90({{x0, -h}, {x0, h}}, k), rot90({{x1, -h}, {x1, h}}, k));
    }
    if (spec.stop_line_back_m > 0.0) {
      road_stop_line[static_cast<std::size_t>(k)] =
          w.way(rot90({{0, -h - spec.stop_line_back_m}, {n * lw, -h - spec.stop_line_back_m}}, k), "stop_line", "");
      for (int i = 0; i < n; ++i) stop_lines.push_back(road_stop_line[static_cast<std::size_t>(k)]);
    }
    // Left turn from lane 0 into the west road's outbound lane 0 (heads -x, y in [0, lw]): arcs
    // about (-h, -h).
    if (left_ok) w.lanelet(rot90(arc({-h, -h}, h, 0.0, kPi / 2), k), rot90(arc({-h, -h}, h + lw, 0.0, kPi / 2), k));
    // Right turn from the outermost lane into the east road's outermost outbound lane (heads +x,
    // y in [-n lw, -(n-1) lw]): arcs about (h, -h).
    if (right_ok) {
      const double r0 = h - (n - 1) * lw;
      w.lanelet(rot90(arc({h, -h}, r0, kPi, kPi / 2), k), rot90(arc({h, -h}, r0 - lw, kPi, kPi / 2), k));
    }
  }
  std::string reg;
  if (all_way) {
    reg += fmt::format("  <relation id=\"{}\" visible=\"true\" version=\"1\">\n", reg_id);
    for (auto s : stop_lines) reg += fmt::format("    <member type=\"way\" ref=\"{}\" role=\"ref_line\" />\n", s);
    for (auto y : yielding) reg += fmt::format("    <member type=\"relation\" ref=\"{}\" role=\"yield\" />\n", y);
    reg += "    <tag k=\"subtype\" v=\"all_way_stop\" />\n    <tag k=\"type\" v=\"regulatory_element\" />\n  </relation>\n";
  }
  for (int k = 0; spec.priority_east_west && k < 4; k += 2) {
    const auto ku = static_cast<std::size_t>(k);
    if (!spec.roads[ku]) continue;
    reg += fmt::format("  <relation id=\"{}\" visible=\"true\" version=\"1\">\n", reg_id + 1 + k / 2);
    if (road_stop_line[ku] != 0) reg += fmt::format("    <member type=\"way\" ref=\"{}\" role=\"ref_line\" />\n", road_stop_line[ku]);
    if (spec.minor_stop_sign) {
      const std::int64_t sign = w.way(rot90({{n * lw + 1.0, -h - 2.0}, {n * lw + 1.5, -h - 2.0}}, k), "traffic_sign", "usR1-1");
      reg += fmt::format("    <member type=\"way\" ref=\"{}\" role=\"refers\" />\n", sign);
    }
    for (auto y : inbound[ku]) reg += fmt::format("    <member type=\"relation\" ref=\"{}\" role=\"yield\" />\n", y);
    for (int e : {1, 3}) {
      for (auto p : inbound[static_cast<std::size_t>(e)]) reg += fmt::format("    <member type=\"relation\" ref=\"{}\" role=\"right_of_way\" />\n", p);
    }
    reg += "    <tag k=\"subtype\" v=\"right_of_way\" />\n    <tag k=\"type\" v=\"regulatory_element\" />\n  </relation>\n";
  }
  return "<?xml version=\"1.0\"?>\n<osm version=\"0.6\" generator=\"ctp-test\">\n" + w.nodes + w.ways + w.relations +
         reg + "</osm>\n";
}

std::filesystem::path temp_dir(const std::string& name) {
  const auto p = std::filesystem::temp_directory_path() /
                 ("ctp_maps_test_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(p);
  std::filesystem::create_directories(p);
  return p;
}

void write_file(const std::filesystem::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary);
  out << text;
}

}  // namespace ctp::maps::testing
