#include "ctp/maps/lanelet_map.h"

#include <GeographicLib/Constants.hpp>
#include <GeographicLib/UTMUPS.hpp>
#include <pugixml.hpp>

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <cstring>
#include <charconv>
#include <cmath>
#include <limits>
#include <unordered_map>
#include <unordered_set>

#include "ctp/common/error.h"
#include "ctp/common/text_file.h"

namespace ctp::maps {
namespace {

/// What an error message needs of the file: its name, and where its lines start (kept apart from
/// the text, which the parser takes over in place and which is released before the geometry).
struct Context {
  const std::string& name;
  std::vector<std::uint32_t> line_ends;  ///< the offset of every '\n' of the text

  Context(const std::string& n, const std::string& xml) : name(n) {
    if (xml.size() > std::numeric_limits<std::uint32_t>::max()) {
      throw InvalidInputError(n + ": " + std::to_string(xml.size()) + " bytes; expected a map of at most 4 GiB");
    }
    line_ends.reserve(static_cast<std::size_t>(std::count(xml.begin(), xml.end(), '\n')));
    for (std::size_t i = xml.find('\n'); i != std::string::npos; i = xml.find('\n', i + 1)) line_ends.push_back(static_cast<std::uint32_t>(i));
  }
  std::size_t line_of(std::size_t offset) const {
    return 1 + static_cast<std::size_t>(std::lower_bound(line_ends.begin(), line_ends.end(), offset) - line_ends.begin());
  }
  /// "FILE:LINE: <ELEMENT id="ID">" for an element at `offset` (negative: not known).
  std::string at(std::ptrdiff_t offset, const std::string& element, const std::string& id) const {
    std::string s = name;
    if (offset >= 0) {
      s += ':';
      s += std::to_string(line_of(static_cast<std::size_t>(offset)));
    }
    return s + ": <" + element + " id=\"" + id + "\">";
  }
  std::string at(const pugi::xml_node& n) const { return at(n.offset_debug(), n.name(), n.attribute("id").value()); }
  /// A reference inside an element (<nd> of a way, <member> of a relation): the owning element,
  /// by id, at the reference's own line.
  std::string at_reference(const pugi::xml_node& ref) const {
    const pugi::xml_node owner = ref.parent();
    return at(ref.offset_debug(), owner.name(), owner.attribute("id").value());
  }
};

/// The integer attribute `attr` of `n`; a reference (<nd>, <member>) is named with its owner (the
/// way or relation, by id) at the reference's own line.
std::int64_t parse_id(const Context& ctx, const pugi::xml_node& n, const char* attr) {
  const std::string v = n.attribute(attr).value();
  std::int64_t id = 0;
  const auto [ptr, ec] = std::from_chars(v.data(), v.data() + v.size(), id);
  if (v.empty() || ec != std::errc{} || ptr != v.data() + v.size()) {
    const pugi::xml_node owner = n.parent();
    const bool reference = std::string_view(attr) == "ref" && owner && owner.attribute("id");
    const std::string at = reference ? ctx.at_reference(n) + ": <" + n.name() + ">"
                                     : ctx.at(n);
    throw InvalidInputError(at + ": attribute '" + attr + "': expected an integer id, got '" + v + "'");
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

/// The <osm> root of the document, parsed in place in `xml` (no copy of the text); throws for XML
/// that does not parse or has another root.
pugi::xml_node osm_root(pugi::xml_document& doc, std::string& xml, const Context& ctx) {
  const pugi::xml_parse_result res = doc.load_buffer_inplace(xml.data(), xml.size());
  if (!res) {
    const auto end = std::min<std::ptrdiff_t>(res.offset, static_cast<std::ptrdiff_t>(xml.size()));
    throw InvalidInputError(ctx.name + ":" + std::to_string(ctx.line_of(static_cast<std::size_t>(std::max<std::ptrdiff_t>(end, 0)))) +
                            ": not well-formed XML (" + res.description() + "); expected an OSM XML Lanelet2 map");
  }
  const pugi::xml_node osm = doc.child("osm");
  if (!osm) throw InvalidInputError(ctx.name + ": no <osm> root element; expected an OSM XML Lanelet2 map");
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
    const auto nds = static_cast<std::size_t>(std::distance(w.children("nd").begin(), w.children("nd").end()));
    way.node_ids.reserve(nds);
    way.points.reserve(nds);
    for (const auto& nd : w.children("nd")) {
      const std::int64_t ref = parse_id(ctx, nd, "ref");
      const auto it = map.nodes.find(ref);
      if (it == map.nodes.end()) {
        throw InvalidInputError(ctx.at_reference(nd) + ": <nd ref=\"" + std::to_string(ref) +
                                "\"> refers to no node of the map");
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

/// A lanelet read while the document lives: where it stands in the file and its bound ways (their
/// points are copied into it once the document is released).
struct PendingLanelet {
  std::ptrdiff_t offset = -1;
  std::size_t left = 0, right = 0;  ///< indices in map.ways
};

/// The left and right bound ways and the regulatory elements of lanelet relation `r`.
void read_lanelet_members(const Context& ctx, const pugi::xml_node& r, const LaneletMap& map,
                          const WayIndex& way_index, Lanelet& ll, PendingLanelet& pending) {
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
      throw InvalidInputError(ctx.at_reference(m) + ": member role '" + role + "' refers to " + mtype + " " +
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
      pending.left = it->second;
    } else {
      ++n_right;
      ll.right_way = ref;
      pending.right = it->second;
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
/// counts the centreline points of the map so far; `offset` is where the lanelet's relation
/// stands in the file (for the errors).
void derive_geometry(const Context& ctx, std::ptrdiff_t offset, Lanelet& ll, std::size_t& samples) {
  const std::string at = ctx.at(offset, "relation", std::to_string(ll.id));
  const double length_m = std::max(polyline_length(ll.left), polyline_length(ll.right));
  if (!(length_m <= kMaxLaneletLength_m)) {
    throw InvalidInputError(at + ": a bound " + std::to_string(length_m) + " m long; expected at most " +
                            std::to_string(static_cast<int>(kMaxLaneletLength_m)) + " m (are the nodes' coordinates right?)");
  }
  const std::size_t n = std::max<std::size_t>({ll.left.size(), ll.right.size(), static_cast<std::size_t>(std::ceil(length_m / 0.5)) + 1});
  samples += n;
  if (samples > kMaxCentrelineSamples) {
    throw InvalidInputError(at + ": the lanelets so far need more than " + std::to_string(kMaxCentrelineSamples) +
                            " centreline samples (one every 0.5 m); expected a smaller map (docs/interaction.md, \"Limits\")");
  }
  const auto l = resample_polyline(ll.left, n);
  const auto rr = resample_polyline(ll.right, n);
  ll.centreline.reserve(n);
  for (std::size_t i = 0; i < n; ++i) ll.centreline.push_back((l[i] + rr[i]) * 0.5);
  ll.polygon.reserve(ll.left.size() + ll.right.size());
  ll.polygon.assign(ll.left.begin(), ll.left.end());
  ll.polygon.insert(ll.polygon.end(), ll.right.rbegin(), ll.right.rend());
  ll.bbox_min = {std::numeric_limits<double>::max(), std::numeric_limits<double>::max()};
  ll.bbox_max = {-std::numeric_limits<double>::max(), -std::numeric_limits<double>::max()};
  for (const auto& p : ll.polygon) {
    ll.bbox_min = {std::min(ll.bbox_min.x, p.x), std::min(ll.bbox_min.y, p.y)};
    ll.bbox_max = {std::max(ll.bbox_max.x, p.x), std::max(ll.bbox_max.y, p.y)};
  }
}

/// A lanelet's members (its bounds and geometry come once the document is released: complete_lanelet).
Lanelet read_lanelet(const Context& ctx, const pugi::xml_node& r, std::int64_t id, const LaneletMap& map, const WayIndex& way_index,
                     PendingLanelet& pending) {
  Lanelet ll;
  ll.id = id;
  ll.subtype = tag(r, "subtype");
  pending.offset = r.offset_debug();
  read_lanelet_members(ctx, r, map, way_index, ll, pending);
  return ll;
}

/// The bounds (oriented), centreline, polygon and bounding box of a lanelet read by read_lanelet.
void complete_lanelet(const Context& ctx, const PendingLanelet& pending, const LaneletMap& map, Lanelet& ll, std::size_t& samples) {
  const MapWay& l = map.ways[pending.left];
  const MapWay& r = map.ways[pending.right];
  ll.left = l.points;
  ll.left_nodes = l.node_ids;
  ll.right = r.points;
  ll.right_nodes = r.node_ids;
  orient_bounds(ll);
  derive_geometry(ctx, pending.offset, ll, samples);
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
      throw InvalidInputError(ctx.at_reference(m) + ": member role '" + role + "' refers to way " + std::to_string(ref) +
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
        throw InvalidInputError(ctx.at_reference(m) + ": member role '" + std::string(m.attribute("role").value()) +
                                "' refers to relation " + std::to_string(ref) + ", which is not in the map");
      }
    }
  }
}

}  // namespace

namespace {

/// The relations: every id (for check_relation_members), the lanelets (members only; one pending
/// entry each), and the regulatory elements.
std::vector<PendingLanelet> read_relations(const Context& ctx, const pugi::xml_node& osm, const WayIndex& way_index, LaneletMap& map) {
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
  std::vector<PendingLanelet> pending(lanelets);
  for (const auto& r : osm.children("relation")) {
    const std::string type = tag(r, "type");
    const std::int64_t id = parse_id(ctx, r, "id");
    if (type == "lanelet") {
      map.lanelets.push_back(read_lanelet(ctx, r, id, map, way_index, pending[map.lanelets.size()]));
    } else if (type == "regulatory_element") {
      map.regulatory_elements.push_back(read_regulatory_element(ctx, r, id, way_index));
    }
  }
  check_relation_members(ctx, osm, relation_ids);
  return pending;
}

}  // namespace

std::size_t parse_memory_bytes(const std::string& xml) {
  std::size_t elements = 0, node_elements = 0, attributes = 0, lines = 0;
  for (std::size_t i = 0; i < xml.size(); ++i) {
    const char c = xml[i];
    if (c == '=') {
      ++attributes;
    } else if (c == '\n') {
      ++lines;
    } else if (c == '<' && i + 1 < xml.size()) {
      const char n = xml[i + 1];
      elements += static_cast<std::size_t>(std::isalpha(static_cast<unsigned char>(n)) != 0 || n == '_' || n == ':');
      node_elements += static_cast<std::size_t>(xml.compare(i + 1, 4, "node") == 0);
    }
  }
  return xml.size() + elements * kParseBytesPerElement + node_elements * kParseBytesPerNode +
         attributes * kParseBytesPerAttribute + lines * kParseBytesPerLine;
}

std::size_t map_memory_limit_bytes() {
  const char* env = std::getenv("CTP_MAP_MEMORY_MB");
  if (env == nullptr) return kMaxMapParseBytes;
  std::size_t mb = 0;
  const char* end = env + std::strlen(env);
  const auto [p, ec] = std::from_chars(env, end, mb);
  if (ec != std::errc() || p != end || mb == 0 || mb > (std::numeric_limits<std::size_t>::max() / 1000000)) {
    throw InvalidInputError(std::string("CTP_MAP_MEMORY_MB: got '") + env + "'; expected a positive whole number of MB");
  }
  return mb * 1000000;
}

namespace {

/// Refuses, before anything is parsed, a map whose loading would take more than the limit.
void check_parse_memory(const std::string& xml, const std::string& name) {
  const std::size_t need = parse_memory_bytes(xml);
  const std::size_t limit = map_memory_limit_bytes();
  if (need <= limit) return;
  throw InvalidInputError(name + ": " + std::to_string(xml.size()) + " bytes of XML whose elements would take about " +
                          std::to_string(need / 1000000) + " MB to load, above the limit of " + std::to_string(limit / 1000000) +
                          " MB; expected a smaller Lanelet2 map, or CTP_MAP_MEMORY_MB set to allow more");
}

}  // namespace

LaneletMap parse_lanelet_map(std::string&& xml, const std::string& name, const UtmProjector& projector) {
  check_parse_memory(xml, name);
  Context ctx(name, xml);
  LaneletMap map;
  map.file = name;
  std::vector<PendingLanelet> pending;
  {
    // The document (parsed in place: its strings point into `xml`) lives while the elements are
    // read; it and the text are released before the lanelets' geometry is derived, which is most
    // of the map's own memory.
    pugi::xml_document doc;
    const pugi::xml_node osm = osm_root(doc, xml, ctx);
    read_nodes(ctx, osm, projector, map);
    const WayIndex way_index = read_ways(ctx, osm, map);
    pending = read_relations(ctx, osm, way_index, map);
    check_rule_lanelets(ctx, osm, map);
  }
  std::string().swap(xml);
  if (map.lanelets.empty()) throw InvalidInputError(name + ": the map has no lanelet relation; expected a Lanelet2 map");
  std::size_t samples = 0;
  for (std::size_t i = 0; i < map.lanelets.size(); ++i) complete_lanelet(ctx, pending[i], map, map.lanelets[i], samples);
  return map;
}

LaneletMap parse_lanelet_map(const std::string& xml, const std::string& name, const UtmProjector& projector) {
  return parse_lanelet_map(std::string(xml), name, projector);
}

LaneletMap load_lanelet_map(const std::filesystem::path& file, const UtmProjector& projector) {
  return parse_lanelet_map(read_text_file(file, "the map file (a Lanelet2 .osm)", kMaxMapBytes), file.string(), projector);
}

}  // namespace ctp::maps
