#include "ctp/maps/lanelet_map.h"

#include <GeographicLib/Constants.hpp>
#include <GeographicLib/UTMUPS.hpp>
#include <pugixml.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <unordered_map>
#include <unordered_set>

#include "ctp/common/error.h"
#include "ctp/common/text_file.h"

namespace ctp::maps {
namespace {

struct Context {
  const std::string& name;
  const std::string& xml;
  std::string at(const pugi::xml_node& n) const {
    const std::ptrdiff_t off = n.offset_debug();
    std::string s = name;
    if (off >= 0 && static_cast<std::size_t>(off) <= xml.size()) {
      const auto line = 1 + std::count(xml.begin(), xml.begin() + off, '\n');
      s += ':';
      s += std::to_string(line);
    }
    return s + ": <" + std::string(n.name()) + " id=\"" + n.attribute("id").value() + "\">";
  }
};

std::int64_t parse_id(const Context& ctx, const pugi::xml_node& n, const char* attr) {
  const std::string v = n.attribute(attr).value();
  std::int64_t id = 0;
  const auto [ptr, ec] = std::from_chars(v.data(), v.data() + v.size(), id);
  if (v.empty() || ec != std::errc{} || ptr != v.data() + v.size()) {
    throw InvalidInputError(ctx.at(n) + ": attribute '" + attr + "': expected an integer id, got '" + v + "'");
  }
  return id;
}

double parse_deg(const Context& ctx, const pugi::xml_node& n, const char* attr, double limit) {
  const std::string v = n.attribute(attr).value();
  double d = 0.0;
  const auto [ptr, ec] = std::from_chars(v.data(), v.data() + v.size(), d);
  if (v.empty() || ec != std::errc{} || ptr != v.data() + v.size() || !std::isfinite(d) || std::abs(d) > limit) {
    throw InvalidInputError(ctx.at(n) + ": attribute '" + attr + "': expected degrees within [-" +
                            std::to_string(static_cast<int>(limit)) + ", " + std::to_string(static_cast<int>(limit)) +
                            "], got '" + v + "'");
  }
  return d;
}

std::string tag(const pugi::xml_node& n, const char* key) {
  for (const auto& t : n.children("tag")) {
    if (std::string(t.attribute("k").value()) == key) return t.attribute("v").value();
  }
  return {};
}

}  // namespace

UtmProjector::UtmProjector(double origin_lat_deg, double origin_lon_deg) {
  if (!std::isfinite(origin_lat_deg) || origin_lat_deg < -80.0 || origin_lat_deg > 84.0 ||
      !std::isfinite(origin_lon_deg) || std::abs(origin_lon_deg) > 180.0) {
    throw InvalidInputError("projection origin: expected latitude in [-80, 84] and longitude in [-180, 180]");
  }
  zone_ = GeographicLib::UTMUPS::StandardZone(origin_lat_deg, origin_lon_deg);
  north_ = origin_lat_deg >= 0.0;
  double x = 0.0;
  double y = 0.0;
  int zone = 0;
  bool northp = false;
  GeographicLib::UTMUPS::Forward(origin_lat_deg, origin_lon_deg, zone, northp, x, y, zone_);
  origin_ = {x, y};
}

geometry::Vec2 UtmProjector::forward(double lat_deg, double lon_deg) const {
  double x = 0.0;
  double y = 0.0;
  int zone = 0;
  bool northp = false;
  GeographicLib::UTMUPS::Forward(lat_deg, lon_deg, zone, northp, x, y, zone_, /*mgrslimits=*/false);
  // Forward() puts southern points at northings offset by 10 000 km; keep one continuous frame.
  if (northp != north_) y += northp ? GeographicLib::UTMUPS::UTMShift() : -GeographicLib::UTMUPS::UTMShift();
  return {x - origin_.x, y - origin_.y};
}

std::pair<double, double> UtmProjector::reverse(geometry::Vec2 p) const {
  double lat = 0.0;
  double lon = 0.0;
  GeographicLib::UTMUPS::Reverse(zone_, north_, p.x + origin_.x, p.y + origin_.y, lat, lon, /*mgrslimits=*/false);
  return {lat, lon};
}

double polyline_length(const std::vector<geometry::Vec2>& line) {
  double len = 0.0;
  for (std::size_t i = 1; i < line.size(); ++i) len += geometry::distance(line[i - 1], line[i]);
  return len;
}

std::vector<geometry::Vec2> resample_polyline(const std::vector<geometry::Vec2>& line, std::size_t n) {
  std::vector<geometry::Vec2> out;
  if (line.empty() || n < 2) return line;
  const double total = polyline_length(line);
  out.reserve(n);
  std::size_t seg = 0;
  double seg_start = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    const double s = total * static_cast<double>(k) / static_cast<double>(n - 1);
    while (seg + 2 < line.size() && seg_start + geometry::distance(line[seg], line[seg + 1]) < s) {
      seg_start += geometry::distance(line[seg], line[seg + 1]);
      ++seg;
    }
    const double seg_len = line.size() > 1 ? geometry::distance(line[seg], line[seg + 1]) : 0.0;
    const double t = seg_len > 0.0 ? std::clamp((s - seg_start) / seg_len, 0.0, 1.0) : 0.0;
    out.push_back(line.size() > 1 ? line[seg] + (line[seg + 1] - line[seg]) * t : line[0]);
  }
  return out;
}

bool Lanelet::contains(geometry::Vec2 p) const {
  if (p.x < bbox_min.x || p.y < bbox_min.y || p.x > bbox_max.x || p.y > bbox_max.y) return false;
  bool inside = false;
  const std::size_t n = polygon.size();
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
    const geometry::Vec2 a = polygon[i];
    const geometry::Vec2 b = polygon[j];
    if ((a.y > p.y) != (b.y > p.y)) {
      const double x_cross = a.x + (p.y - a.y) / (b.y - a.y) * (b.x - a.x);
      if (p.x < x_cross) inside = !inside;
    }
  }
  return inside;
}

const MapWay* LaneletMap::way(std::int64_t id) const {
  for (const auto& w : ways) {
    if (w.id == id) return &w;
  }
  return nullptr;
}

const Lanelet* LaneletMap::lanelet(std::int64_t id) const {
  for (const auto& l : lanelets) {
    if (l.id == id) return &l;
  }
  return nullptr;
}

std::vector<const MapWay*> LaneletMap::ways_of_type(const std::string& type) const {
  std::vector<const MapWay*> out;
  for (const auto& w : ways) {
    if (w.type == type) out.push_back(&w);
  }
  return out;
}

int LaneletMap::find_lanelet(geometry::Vec2 p) const {
  for (std::size_t i = 0; i < lanelets.size(); ++i) {
    if (lanelets[i].contains(p)) return static_cast<int>(i);
  }
  return -1;
}

namespace {

using WayIndex = std::unordered_map<std::int64_t, std::size_t>;

/// The <osm> root of the document; throws for XML that does not parse or has another root.
pugi::xml_node osm_root(pugi::xml_document& doc, const std::string& xml, const std::string& name) {
  const pugi::xml_parse_result res = doc.load_buffer(xml.data(), xml.size());
  if (!res) {
    const auto end = std::min<std::ptrdiff_t>(res.offset, static_cast<std::ptrdiff_t>(xml.size()));
    const auto line = 1 + std::count(xml.begin(), xml.begin() + end, '\n');
    throw InvalidInputError(name + ":" + std::to_string(line) + ": not well-formed XML (" + res.description() +
                            "); expected an OSM XML Lanelet2 map");
  }
  const pugi::xml_node osm = doc.child("osm");
  if (!osm) throw InvalidInputError(name + ": no <osm> root element; expected an OSM XML Lanelet2 map");
  return osm;
}

void read_nodes(const Context& ctx, const pugi::xml_node& osm, const UtmProjector& projector, LaneletMap& map) {
  for (const auto& n : osm.children("node")) {
    const std::int64_t id = parse_id(ctx, n, "id");
    const double lat = parse_deg(ctx, n, "lat", 90.0);
    const double lon = parse_deg(ctx, n, "lon", 180.0);
    geometry::Vec2 p;
    try {
      p = projector.forward(lat, lon);
    } catch (const GeographicLib::GeographicErr& e) {
      // GeographicLib refuses points too far from the projection's zone (its own message names
      // neither the file nor the node).
      throw InvalidInputError(ctx.at(n) + ": lat " + n.attribute("lat").value() + ", lon " + n.attribute("lon").value() +
                              ": outside the range of UTM zone " + std::to_string(projector.zone()) +
                              " (the projection origin's; --origin-lat/--origin-lon): " + e.what());
    }
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) {
      throw InvalidInputError(ctx.at(n) + ": lat " + n.attribute("lat").value() + ", lon " + n.attribute("lon").value() +
                              ": does not project to a finite point in UTM zone " + std::to_string(projector.zone()));
    }
    if (!map.nodes.emplace(id, p).second) {
      throw InvalidInputError(ctx.at(n) + ": duplicate node id; expected unique ids");
    }
  }
}

/// The ways, in file order; returns the index of each way id in map.ways.
WayIndex read_ways(const Context& ctx, const pugi::xml_node& osm, LaneletMap& map) {
  WayIndex way_index;
  for (const auto& w : osm.children("way")) {
    MapWay way;
    way.id = parse_id(ctx, w, "id");
    way.type = tag(w, "type");
    way.subtype = tag(w, "subtype");
    for (const auto& nd : w.children("nd")) {
      const std::int64_t ref = parse_id(ctx, nd, "ref");
      const auto it = map.nodes.find(ref);
      if (it == map.nodes.end()) {
        throw InvalidInputError(ctx.at(w) + ": <nd ref=\"" + std::to_string(ref) + "\"> refers to no node of the map");
      }
      way.node_ids.push_back(ref);
      way.points.push_back(it->second);
    }
    if (!way_index.emplace(way.id, map.ways.size()).second) {
      throw InvalidInputError(ctx.at(w) + ": duplicate way id; expected unique ids");
    }
    map.ways.push_back(std::move(way));
  }
  return way_index;
}

/// The left and right bound ways and the regulatory elements of lanelet relation `r`.
void read_lanelet_members(const Context& ctx, const pugi::xml_node& r, const LaneletMap& map,
                          const WayIndex& way_index, Lanelet& ll) {
  int n_left = 0;
  int n_right = 0;
  for (const auto& m : r.children("member")) {
    const std::string role = m.attribute("role").value();
    const std::string mtype = m.attribute("type").value();
    const std::int64_t ref = parse_id(ctx, m, "ref");
    if (role == "regulatory_element") {
      ll.regulatory_elements.push_back(ref);
      continue;
    }
    if (role != "left" && role != "right") continue;
    const auto it = way_index.find(ref);
    if (mtype != "way" || it == way_index.end()) {
      throw InvalidInputError(ctx.at(r) + ": member role '" + role + "' refers to " + mtype + " " +
                              std::to_string(ref) + ", which is not a way of the map; expected a bound way");
    }
    const MapWay& bw = map.ways[it->second];
    if (bw.points.size() < 2) {
      throw InvalidInputError(ctx.at(r) + ": " + role + " bound way " + std::to_string(ref) + " has " +
                              std::to_string(bw.points.size()) + " point(s); expected at least 2");
    }
    if (role == "left") {
      ++n_left;
      ll.left_way = ref;
      ll.left = bw.points;
      ll.left_nodes = bw.node_ids;
    } else {
      ++n_right;
      ll.right_way = ref;
      ll.right = bw.points;
      ll.right_nodes = bw.node_ids;
    }
  }
  if (n_left != 1 || n_right != 1) {
    throw InvalidInputError(ctx.at(r) + ": lanelet has " + std::to_string(n_left) + " left and " +
                            std::to_string(n_right) + " right bound(s); expected exactly one of each");
  }
}

/// Lanelet2 lets a bound way point against the direction of travel: the right bound is turned to
/// run the same way as the left one, then both are turned around if the left bound does not lie
/// on the left (the bounds' roles fix the direction of travel).
void orient_bounds(Lanelet& ll) {
  const double same = geometry::distance(ll.left.front(), ll.right.front()) + geometry::distance(ll.left.back(), ll.right.back());
  const double flipped = geometry::distance(ll.left.front(), ll.right.back()) + geometry::distance(ll.left.back(), ll.right.front());
  if (flipped < same) {
    std::reverse(ll.right.begin(), ll.right.end());
    std::reverse(ll.right_nodes.begin(), ll.right_nodes.end());
  }
  const auto l2 = resample_polyline(ll.left, 16);
  const auto r2 = resample_polyline(ll.right, 16);
  double side = 0.0;
  for (std::size_t i = 0; i + 1 < l2.size(); ++i) {
    const geometry::Vec2 dir = (l2[i + 1] + r2[i + 1] - l2[i] - r2[i]) * 0.5;
    side += dir.cross(l2[i] - r2[i]);
  }
  if (side < 0.0) {
    std::reverse(ll.left.begin(), ll.left.end());
    std::reverse(ll.left_nodes.begin(), ll.left_nodes.end());
    std::reverse(ll.right.begin(), ll.right.end());
    std::reverse(ll.right_nodes.begin(), ll.right_nodes.end());
  }
}

/// Centreline (about every 0.5 m), polygon and bounding box from the oriented bounds; `samples`
/// counts the centreline points of the map so far.
void derive_geometry(const Context& ctx, const pugi::xml_node& r, Lanelet& ll, std::size_t& samples) {
  const double length_m = std::max(polyline_length(ll.left), polyline_length(ll.right));
  if (!(length_m <= kMaxLaneletLength_m)) {
    throw InvalidInputError(ctx.at(r) + ": a bound " + std::to_string(length_m) + " m long; expected at most " +
                            std::to_string(static_cast<int>(kMaxLaneletLength_m)) + " m (are the nodes' coordinates right?)");
  }
  const std::size_t n = std::max<std::size_t>({ll.left.size(), ll.right.size(), static_cast<std::size_t>(std::ceil(length_m / 0.5)) + 1});
  samples += n;
  if (samples > kMaxCentrelineSamples) {
    throw InvalidInputError(ctx.at(r) + ": the lanelets so far need more than " + std::to_string(kMaxCentrelineSamples) +
                            " centreline samples (one every 0.5 m); expected a smaller map (docs/interaction.md, \"Limits\")");
  }
  const auto l = resample_polyline(ll.left, n);
  const auto rr = resample_polyline(ll.right, n);
  for (std::size_t i = 0; i < n; ++i) ll.centreline.push_back((l[i] + rr[i]) * 0.5);
  ll.polygon = ll.left;
  ll.polygon.insert(ll.polygon.end(), ll.right.rbegin(), ll.right.rend());
  ll.bbox_min = {std::numeric_limits<double>::max(), std::numeric_limits<double>::max()};
  ll.bbox_max = {-std::numeric_limits<double>::max(), -std::numeric_limits<double>::max()};
  for (const auto& p : ll.polygon) {
    ll.bbox_min = {std::min(ll.bbox_min.x, p.x), std::min(ll.bbox_min.y, p.y)};
    ll.bbox_max = {std::max(ll.bbox_max.x, p.x), std::max(ll.bbox_max.y, p.y)};
  }
}

Lanelet read_lanelet(const Context& ctx, const pugi::xml_node& r, std::int64_t id, const LaneletMap& map,
                     const WayIndex& way_index, std::size_t& samples) {
  Lanelet ll;
  ll.id = id;
  ll.subtype = tag(r, "subtype");
  read_lanelet_members(ctx, r, map, way_index, ll);
  orient_bounds(ll);
  derive_geometry(ctx, r, ll, samples);
  return ll;
}

/// The members Lanelet2 requires of the two rules the planner obeys (its AllWayStop and RightOfWay):
/// an all_way_stop has no right_of_way lanelet and either no ref_line or one per yield lanelet (the
/// i-th line is the i-th lanelet's stop line); a right_of_way has at least one lanelet of each role
/// and at most one ref_line.
void check_rule_members(const Context& ctx, const pugi::xml_node& r, const RegulatoryElement& re) {
  const auto count = [](std::size_t n, const char* what) { return std::to_string(n) + " " + what; };
  if (re.subtype == "all_way_stop") {
    if (!re.right_of_way_lanelets.empty()) {
      throw InvalidInputError(ctx.at(r) + ": all_way_stop with " + count(re.right_of_way_lanelets.size(), "right_of_way member(s)") +
                              "; expected none (every lanelet of an all-way stop yields)");
    }
    if (re.yield_lanelets.empty()) {
      throw InvalidInputError(ctx.at(r) + ": all_way_stop without a yield member; expected the lanelets that stop");
    }
    if (!re.ref_lines.empty() && re.ref_lines.size() != re.yield_lanelets.size()) {
      throw InvalidInputError(ctx.at(r) + ": all_way_stop with " + count(re.ref_lines.size(), "ref_line way(s)") + " and " +
                              count(re.yield_lanelets.size(), "yield lanelet(s)") +
                              "; expected one ref_line per yield lanelet, in the same order, or none");
    }
  } else if (re.subtype == "right_of_way") {
    if (re.yield_lanelets.empty() || re.right_of_way_lanelets.empty()) {
      throw InvalidInputError(ctx.at(r) + ": right_of_way with " + count(re.right_of_way_lanelets.size(), "right_of_way") +
                              " and " + count(re.yield_lanelets.size(), "yield member(s)") + "; expected at least one of each");
    }
    if (re.ref_lines.size() > 1) {
      throw InvalidInputError(ctx.at(r) + ": right_of_way with " + count(re.ref_lines.size(), "ref_line ways") +
                              "; expected at most one (the stop line of its yield lanelets)");
    }
  }
}

/// The yield and right_of_way members of every regulatory element must be lanelets of the map.
void check_rule_lanelets(const Context& ctx, const pugi::xml_node& osm, const LaneletMap& map) {
  std::unordered_set<std::int64_t> lanelet_ids;
  for (const Lanelet& ll : map.lanelets) lanelet_ids.insert(ll.id);
  for (const auto& r : osm.children("relation")) {
    if (tag(r, "type") != "regulatory_element") continue;
    for (const auto& m : r.children("member")) {
      const std::string role = m.attribute("role").value();
      if (role != "yield" && role != "right_of_way") continue;
      const std::int64_t ref = parse_id(ctx, m, "ref");
      if (std::string(m.attribute("type").value()) != "relation" || !lanelet_ids.contains(ref)) {
        throw InvalidInputError(ctx.at(r) + ": member role '" + role + "' refers to " + m.attribute("type").value() + " " +
                                std::to_string(ref) + ", which is not a lanelet of the map; expected a lanelet relation");
      }
    }
  }
}

RegulatoryElement read_regulatory_element(const Context& ctx, const pugi::xml_node& r, std::int64_t id,
                                          const WayIndex& way_index) {
  RegulatoryElement re;
  re.id = id;
  re.subtype = tag(r, "subtype");
  for (const auto& m : r.children("member")) {
    const std::string role = m.attribute("role").value();
    const std::string mtype = m.attribute("type").value();
    const std::int64_t ref = parse_id(ctx, m, "ref");
    const bool is_way = mtype == "way";
    if (is_way && !way_index.contains(ref)) {
      throw InvalidInputError(ctx.at(r) + ": member role '" + role + "' refers to way " + std::to_string(ref) +
                              ", which is not in the map");
    }
    if (role == "ref_line" && is_way) {
      re.ref_lines.push_back(ref);  // in order, repeats kept: an all_way_stop's i-th line is its i-th lanelet's
    } else if (role == "refers" && is_way) {
      re.refers.push_back(ref);
    } else if (role == "yield") {
      re.yield_lanelets.push_back(ref);
    } else if (role == "right_of_way") {
      re.right_of_way_lanelets.push_back(ref);
    }
  }
  check_rule_members(ctx, r, re);
  return re;
}

/// Every relation member that names a relation must exist.
void check_relation_members(const Context& ctx, const pugi::xml_node& osm,
                            const std::unordered_set<std::int64_t>& relation_ids) {
  for (const auto& r : osm.children("relation")) {
    for (const auto& m : r.children("member")) {
      if (std::string(m.attribute("type").value()) != "relation") continue;
      const std::int64_t ref = parse_id(ctx, m, "ref");
      if (!relation_ids.contains(ref)) {
        throw InvalidInputError(ctx.at(r) + ": member role '" + std::string(m.attribute("role").value()) +
                                "' refers to relation " + std::to_string(ref) + ", which is not in the map");
      }
    }
  }
}

}  // namespace

LaneletMap parse_lanelet_map(const std::string& xml, const std::string& name, const UtmProjector& projector) {
  pugi::xml_document doc;
  const pugi::xml_node osm = osm_root(doc, xml, name);
  const Context ctx{name, xml};
  LaneletMap map;
  map.file = name;
  read_nodes(ctx, osm, projector, map);
  const WayIndex way_index = read_ways(ctx, osm, map);
  std::unordered_set<std::int64_t> relation_ids;
  std::size_t lanelets = 0;
  for (const auto& r : osm.children("relation")) {
    relation_ids.insert(parse_id(ctx, r, "id"));
    if (tag(r, "type") == "lanelet" && ++lanelets > kMaxLanelets) {
      throw InvalidInputError(ctx.at(r) + ": more than " + std::to_string(kMaxLanelets) +
                              " lanelets; expected at most that many (docs/interaction.md, \"Limits\")");
    }
  }
  map.lanelets.reserve(lanelets);
  std::size_t samples = 0;
  for (const auto& r : osm.children("relation")) {
    const std::string type = tag(r, "type");
    const std::int64_t id = parse_id(ctx, r, "id");
    if (type == "lanelet") {
      map.lanelets.push_back(read_lanelet(ctx, r, id, map, way_index, samples));
    } else if (type == "regulatory_element") {
      map.regulatory_elements.push_back(read_regulatory_element(ctx, r, id, way_index));
    }
  }
  check_relation_members(ctx, osm, relation_ids);
  check_rule_lanelets(ctx, osm, map);
  if (map.lanelets.empty()) throw InvalidInputError(name + ": the map has no lanelet relation; expected a Lanelet2 map");
  return map;
}

LaneletMap load_lanelet_map(const std::filesystem::path& file, const UtmProjector& projector) {
  return parse_lanelet_map(read_text_file(file, "the map file (a Lanelet2 .osm)", kMaxMapBytes), file.string(), projector);
}

}  // namespace ctp::maps
