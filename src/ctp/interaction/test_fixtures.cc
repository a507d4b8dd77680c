#include "ctp/interaction/test_fixtures.h"

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <map>
#include <numbers>
#include <unistd.h>

#include "ctp/interaction/lanelet_map.h"

namespace ctp::interaction::testing {
namespace {

using geom::Vec2;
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
  std::int64_t lanelet(const std::vector<Vec2>& left, const std::vector<Vec2>& right, std::int64_t reg = 0) {
    const std::int64_t l = way(left, "line_thin", "solid");
    const std::int64_t r = way(right, "line_thin", "solid");
    const std::int64_t id = next_rel++;
    relations += fmt::format("  <relation id=\"{}\" visible=\"true\" version=\"1\">\n", id);
    relations += fmt::format("    <member type=\"way\" ref=\"{}\" role=\"left\" />\n", l);
    relations += fmt::format("    <member type=\"way\" ref=\"{}\" role=\"right\" />\n", r);
    if (reg != 0) relations += fmt::format("    <member type=\"relation\" ref=\"{}\" role=\"regulatory_element\" />\n", reg);
    relations += "    <tag k=\"subtype\" v=\"road\" />\n    <tag k=\"type\" v=\"lanelet\" />\n  </relation>\n";
    return id;
  }
};

std::vector<Vec2> arc(Vec2 centre, double radius, double from_rad, double to_rad, int n = 12) {
  std::vector<Vec2> pts;
  for (int i = 0; i <= n; ++i) {
    const double a = from_rad + (to_rad - from_rad) * i / n;
    pts.push_back(centre + geom::unit(a) * radius);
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
  std::vector<std::int64_t> stop_lines;
  std::vector<std::int64_t> yielding;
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
      yielding.push_back(w.lanelet(rot90({{x0, -far}, {x0, -h}}, k), rot90({{x1, -far}, {x1, -h}}, k),
                                   spec.all_way_stop ? reg_id : 0));
      // Outbound lane i (heading -y): x in [-x1, -x0], from y = -h to y = -far.
      w.lanelet(rot90({{-x0, -h}, {-x0, -far}}, k), rot90({{-x1, -h}, {-x1, -far}}, k));
      // Straight through the box.
      if (straight_ok) w.lanelet(rot90({{x0, -h}, {x0, h}}, k), rot90({{x1, -h}, {x1, h}}, k));
    }
    if (spec.stop_line_back_m > 0.0) {
      stop_lines.push_back(w.way(rot90({{0, -h - spec.stop_line_back_m}, {n * lw, -h - spec.stop_line_back_m}}, k),
                                 "stop_line", ""));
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
  if (spec.all_way_stop) {
    reg += fmt::format("  <relation id=\"{}\" visible=\"true\" version=\"1\">\n", reg_id);
    for (auto s : stop_lines) reg += fmt::format("    <member type=\"way\" ref=\"{}\" role=\"ref_line\" />\n", s);
    for (auto y : yielding) reg += fmt::format("    <member type=\"relation\" ref=\"{}\" role=\"yield\" />\n", y);
    reg += "    <tag k=\"subtype\" v=\"all_way_stop\" />\n    <tag k=\"type\" v=\"regulatory_element\" />\n  </relation>\n";
  }
  return "<?xml version=\"1.0\"?>\n<osm version=\"0.6\" generator=\"ctp-test\">\n" + w.nodes + w.ways + w.relations +
         reg + "</osm>\n";
}

namespace {
Track make_track(const FourWaySpec& spec, std::int64_t id, const std::vector<std::pair<Vec2, double>>& local_states,
                 double speed_mps) {
  Track t;
  t.file = "synthetic";
  t.track_id = id;
  t.agent_type = "car";
  t.length_m = 4.5;
  t.width_m = 1.8;
  std::int64_t frame = 1;
  for (const auto& [p, h] : local_states) {
    TrackSample s;
    s.frame_id = frame;
    s.timestamp_ms = 100 * frame;
    ++frame;
    s.position = to_map(spec, p);
    const double psi = geom::wrap_angle(h + spec.rotation_rad);
    s.velocity = geom::unit(psi) * speed_mps;
    s.psi_rad = psi;
    t.samples.push_back(s);
  }
  return t;
}
}  // namespace

Track left_turn_track(const FourWaySpec& spec, const LeftTurnTrack& lt, std::int64_t track_id) {
  const double lane_c = spec.lane_width_m / 2.0;
  const double radius = lane_c - lt.onset_y_m;  // ends on y = lane_c heading west
  const double arc_len = radius * kPi / 2.0;
  const double len1 = lt.onset_y_m - lt.start_y_m;
  const double len3 = (lane_c - radius) - lt.end_x_m;
  std::vector<std::pair<Vec2, double>> states;
  const double ds = lt.speed_mps * kTrackDt_s;
  for (double s = 0.0; s <= len1 + arc_len + len3; s += ds) {
    if (s < len1) {
      states.push_back({{lane_c, lt.start_y_m + s}, kPi / 2});
    } else if (s < len1 + arc_len) {
      const double a = (s - len1) / radius;
      const Vec2 c{lane_c - radius, lt.onset_y_m};
      states.push_back({c + geom::unit(a) * radius, kPi / 2 + a});
    } else {
      states.push_back({{lane_c - radius - (s - len1 - arc_len), lane_c}, kPi});
    }
  }
  return make_track(spec, track_id, states, lt.speed_mps);
}

Track straight_track(const FourWaySpec& spec, double speed_mps, std::int64_t track_id, int lane) {
  const double lane_c = spec.lane_width_m * (lane + 0.5);
  std::vector<std::pair<Vec2, double>> states;
  for (double y = -40.0; y <= 40.0; y += speed_mps * kTrackDt_s) states.push_back({{lane_c, y}, kPi / 2});
  return make_track(spec, track_id, states, speed_mps);
}

std::string tracks_csv(const std::vector<Track>& tracks, const std::string& eol) {
  std::string out = "track_id,frame_id,timestamp_ms,agent_type,x,y,vx,vy,psi_rad,length,width" + eol;
  for (const Track& t : tracks) {
    for (const TrackSample& s : t.samples) {
      out += fmt::format("{},{},{},{},{:.3f},{:.3f},{:.3f},{:.3f},{:.3f},{:.2f},{:.2f}{}", t.track_id, s.frame_id,
                         s.timestamp_ms, t.agent_type, s.position.x, s.position.y, s.velocity.x, s.velocity.y, s.psi_rad,
                         t.length_m, t.width_m, eol);
    }
  }
  return out;
}

std::filesystem::path temp_dir(const std::string& name) {
  const auto p = std::filesystem::temp_directory_path() /
                 ("ctp_interaction_test_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(p);
  std::filesystem::create_directories(p);
  return p;
}

void write_file(const std::filesystem::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary);
  out << text;
}

}  // namespace ctp::interaction::testing
