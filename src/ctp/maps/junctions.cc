#include "ctp/maps/junctions.h"

#include <boost/geometry.hpp>
#include <boost/geometry/index/rtree.hpp>
#include <boost/iterator/function_output_iterator.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <numeric>
#include <set>
#include <unordered_map>
#include <utility>

#include "ctp/common/error.h"

namespace ctp::maps {
namespace {

using geometry::Vec2;

constexpr double kPi = std::numbers::pi;

bool same_point(std::int64_t id_a, Vec2 a, std::int64_t id_b, Vec2 b, double tol) {
  return id_a == id_b || geometry::distance(a, b) <= tol;
}

/// Direction of a polyline over its first (from_start) or last `window_m` metres.
double polyline_heading(const std::vector<Vec2>& line, bool from_start, double window_m) {
  if (line.size() < 2) return 0.0;
  if (from_start) {
    const Vec2 a = line.front();
    Vec2 b = line[1];
    for (std::size_t i = 1; i < line.size(); ++i) {
      b = line[i];
      if (geometry::distance(a, b) >= window_m) break;
    }
    return std::atan2(b.y - a.y, b.x - a.x);
  }
  const Vec2 b = line.back();
  Vec2 a = line[line.size() - 2];
  for (std::size_t i = line.size() - 1; i-- > 0;) {
    a = line[i];
    if (geometry::distance(a, b) >= window_m) break;
  }
  return std::atan2(b.y - a.y, b.x - a.x);
}

std::string compass(double heading_rad) {
  const double h = geometry::wrap_angle(heading_rad);
  if (std::abs(h) <= kPi / 4) return "E";
  if (h > kPi / 4 && h < 3 * kPi / 4) return "N";
  if (h < -kPi / 4 && h > -3 * kPi / 4) return "S";
  return "W";
}

double circular_mean(const std::vector<double>& angles) {
  double sx = 0.0;
  double sy = 0.0;
  for (double a : angles) {
    sx += std::cos(a);
    sy += std::sin(a);
  }
  return std::atan2(sy, sx);
}

namespace bg = boost::geometry;
namespace bgi = boost::geometry::index;
using BoxPoint = bg::model::point<double, 2, bg::cs::cartesian>;
using Box = bg::model::box<BoxPoint>;
using BoxEntry = std::pair<Box, int>;

/// Boxes (a point is a box of size zero) with their indices: a spatial index (Boost.Geometry's
/// R-tree, bulk-loaded) that finds the boxes meeting a query box in O(log n + hits), so that
/// pairing lanelets or gates by distance costs n log n instead of n^2.
class BoxIndex {
 public:
  explicit BoxIndex(std::vector<BoxEntry> boxes) : tree_(boxes.begin(), boxes.end()) {}
  /// The indices above `after` whose boxes meet `query`, ascending (the order of the pairwise
  /// loops this replaces, so that unions and lists come out in the same order), into `hits`.
  void meeting(const Box& query, int after, std::vector<int>& hits) const {
    hits.clear();
    tree_.query(bgi::intersects(query), boost::make_function_output_iterator([&](const BoxEntry& e) {
                  if (e.second > after) hits.push_back(e.second);
                }));
    std::sort(hits.begin(), hits.end());
  }
  /// The same into the index's own list, reused from call to call.
  const std::vector<int>& meeting(const Box& query, int after) {
    meeting(query, after, hits_);
    return hits_;
  }

 private:
  bgi::rtree<BoxEntry, bgi::quadratic<16>> tree_;
  std::vector<int> hits_;
};

Box point_box(Vec2 p) { return {BoxPoint(p.x, p.y), BoxPoint(p.x, p.y)}; }

/// The square around `p` holding every point within `r` of it, widened by a few rounding errors
/// (the exact distance test follows).
Box box_around(Vec2 p, double r) {
  const double pad = r + 1e-9 + 1e-12 * (std::abs(p.x) + std::abs(p.y) + r);
  return {BoxPoint(p.x - pad, p.y - pad), BoxPoint(p.x + pad, p.y + pad)};
}

struct UnionFind {
  std::vector<int> parent;
  explicit UnionFind(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  int find(int i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  }
  void unite(int a, int b) { parent[find(a)] = find(b); }
};

/// Groups gates into road ends by heading and distance (single linkage), ordered by heading.
std::vector<RoadEnd> group_gates(const std::vector<Gate>& gates, const JunctionParams& p) {
  UnionFind uf(gates.size());
  std::vector<BoxEntry> centres;
  for (std::size_t i = 0; i < gates.size(); ++i) centres.emplace_back(point_box(gates[i].centre), static_cast<int>(i));
  BoxIndex index(std::move(centres));
  for (std::size_t i = 0; i < gates.size(); ++i) {
    for (const int jj : index.meeting(box_around(gates[i].centre, p.approach_gap_m), static_cast<int>(i))) {
      const auto j = static_cast<std::size_t>(jj);
      if (std::abs(geometry::wrap_angle(gates[i].heading_rad - gates[j].heading_rad)) <= p.approach_heading_tolerance_rad &&
          geometry::distance(gates[i].centre, gates[j].centre) <= p.approach_gap_m) {
        uf.unite(static_cast<int>(i), static_cast<int>(j));
      }
    }
  }
  std::map<int, RoadEnd> groups;
  for (std::size_t i = 0; i < gates.size(); ++i) groups[uf.find(static_cast<int>(i))].gates.push_back(gates[i]);
  std::vector<RoadEnd> out;
  for (auto& [root, g] : groups) {
    std::vector<double> hs;
    for (const auto& gate : g.gates) hs.push_back(gate.heading_rad);
    g.heading_rad = circular_mean(hs);
    out.push_back(std::move(g));
  }
  // Deterministic order: by heading from east, counter-clockwise.
  std::sort(out.begin(), out.end(), [](const RoadEnd& a, const RoadEnd& b) {
    auto key = [](double h) { return h < -1e-9 ? h + 2 * kPi : h; };
    return key(a.heading_rad) < key(b.heading_rad);
  });
  std::map<std::string, int> used;
  for (std::size_t i = 0; i < out.size(); ++i) {
    out[i].index = static_cast<int>(i);
    const std::string c = compass(out[i].heading_rad);
    const int n = ++used[c];
    out[i].name = n == 1 ? c : c + std::to_string(n);
  }
  return out;
}

/// Lateral position of p to the left of the line through `origin` with heading h.
double left_offset(Vec2 p, Vec2 origin, double h) { return (p - origin).dot(geometry::unit(h).left()); }

}  // namespace

void JunctionParams::validate() const {
  auto positive = [](double v, const char* name) {
    if (!(v > 0.0) || !std::isfinite(v)) {
      throw InvalidInputError(std::string("intersection.") + name + ": expected a positive finite value, got " +
                              std::to_string(v));
    }
  };
  positive(join_tolerance_m, "join_tolerance_m");
  positive(min_crossing_angle_rad, "min_crossing_angle_rad");
  positive(approach_heading_tolerance_rad, "approach_heading_tolerance_rad");
  positive(approach_gap_m, "approach_gap_m");
  positive(heading_window_m, "heading_window_m");
  positive(stop_line_search_m, "stop_line_search_m");
  positive(left_turn_min_rad, "left_turn_min_rad");
  if (gate_margin_m < 0.0 || !std::isfinite(gate_margin_m)) {
    throw InvalidInputError("intersection.gate_margin_m: expected a finite value >= 0, got " + std::to_string(gate_margin_m));
  }
  if (!(left_turn_max_rad > left_turn_min_rad) || left_turn_max_rad >= kPi) {
    throw InvalidInputError("intersection.left_turn_max_rad: expected a value above left_turn_min_rad and below pi, got " +
                            std::to_string(left_turn_max_rad));
  }
}

std::optional<double> segment_crossing(Vec2 p0, Vec2 p1, Vec2 q0, Vec2 q1) {
  const Vec2 r = p1 - p0;
  const Vec2 s = q1 - q0;
  const double denom = r.cross(s);
  if (std::abs(denom) < 1e-12) return std::nullopt;
  const double t = (q0 - p0).cross(s) / denom;
  const double u = (q0 - p0).cross(r) / denom;
  if (t < 0.0 || t > 1.0 || u < 0.0 || u > 1.0) return std::nullopt;
  return t;
}

namespace {

/// Calls link(a, b) for every pair of lanelets of `subset` (indices into map.lanelets, ascending)
/// where b continues a (both bounds' ends meet b's starts: the same node, or within the
/// tolerance), in the order of a, then of b.
template <typename Link>
void for_each_link(const LaneletMap& map, const std::vector<int>& subset, double join_tolerance_m, Link&& link) {
  std::vector<BoxEntry> starts;
  starts.reserve(subset.size());
  for (std::size_t k = 0; k < subset.size(); ++k) starts.emplace_back(point_box(map.lanelets[subset[k]].left.front()), static_cast<int>(k));
  BoxIndex index(std::move(starts));
  for (const int a : subset) {
    const Lanelet& la = map.lanelets[a];
    for (const int kb : index.meeting(box_around(la.left.back(), join_tolerance_m), -1)) {
      const int b = subset[static_cast<std::size_t>(kb)];
      if (a == b) continue;
      const Lanelet& lb = map.lanelets[b];
      if (same_point(la.left_nodes.back(), la.left.back(), lb.left_nodes.front(), lb.left.front(), join_tolerance_m) &&
          same_point(la.right_nodes.back(), la.right.back(), lb.right_nodes.front(), lb.right.front(), join_tolerance_m)) {
        link(a, b);
      }
    }
  }
}

}  // namespace

LaneletGraph build_lanelet_graph(const LaneletMap& map, double join_tolerance_m) {
  const std::size_t n = map.lanelets.size();
  LaneletGraph g;
  g.successors.resize(n);
  g.predecessors.resize(n);
  std::vector<int> all(n);
  std::iota(all.begin(), all.end(), 0);
  for_each_link(map, all, join_tolerance_m, [&](int a, int b) {
    g.successors[static_cast<std::size_t>(a)].push_back(b);
    g.predecessors[static_cast<std::size_t>(b)].push_back(a);
  });
  return g;
}

namespace {

/// Whether segment p0-p1 crosses q0-q1 at an angle within the junction's bounds.
bool steep_crossing(Vec2 p0, Vec2 p1, Vec2 q0, Vec2 q1, const JunctionParams& params) {
  if (!segment_crossing(p0, p1, q0, q1)) return false;
  const Vec2 r = (p1 - p0).normalized();
  const Vec2 s = (q1 - q0).normalized();
  const double angle = std::abs(std::atan2(r.cross(s), r.dot(s)));
  return angle >= params.min_crossing_angle_rad && angle <= kPi - params.min_crossing_angle_rad;
}

Box segment_box(Vec2 a, Vec2 b) {
  return {BoxPoint(std::min(a.x, b.x), std::min(a.y, b.y)), BoxPoint(std::max(a.x, b.x), std::max(a.y, b.y))};
}

/// A run of at most kPieceSegments consecutive centreline segments of one lanelet (segment i
/// joins points i - 1 and i).
struct Piece {
  int lanelet;
  std::size_t first, last;  ///< segments first..last
};
constexpr std::size_t kPieceSegments = 16;

/// The pieces of every lanelet's centreline, and in `boxes` the box of each (indexed as the pieces).
std::vector<Piece> centreline_pieces(const LaneletMap& map, std::vector<BoxEntry>& boxes) {
  std::vector<Piece> pieces;
  for (std::size_t l = 0; l < map.lanelets.size(); ++l) {
    const std::vector<Vec2>& line = map.lanelets[l].centreline;
    for (std::size_t first = 1; first < line.size(); first += kPieceSegments) {
      const std::size_t last = std::min(first + kPieceSegments - 1, line.size() - 1);
      Box box = segment_box(line[first - 1], line[first]);
      for (std::size_t i = first + 1; i <= last; ++i) bg::expand(box, segment_box(line[i - 1], line[i]));
      boxes.emplace_back(box, static_cast<int>(pieces.size()));
      pieces.push_back({static_cast<int>(l), first, last});
    }
  }
  return pieces;
}

/// Whether a segment of piece `p` crosses one of piece `q` steeply enough.
bool pieces_cross(const LaneletMap& map, const Piece& p, const Piece& q, const JunctionParams& params) {
  const std::vector<Vec2>& a = map.lanelets[static_cast<std::size_t>(p.lanelet)].centreline;
  const std::vector<Vec2>& b = map.lanelets[static_cast<std::size_t>(q.lanelet)].centreline;
  for (std::size_t i = p.first; i <= p.last; ++i) {
    const Box ai = segment_box(a[i - 1], a[i]);
    for (std::size_t j = q.first; j <= q.last; ++j) {
      if (bg::intersects(ai, segment_box(b[j - 1], b[j])) && steep_crossing(a[i - 1], a[i], b[j - 1], b[j], params)) return true;
    }
  }
  return false;
}

/// Whether two lanelets whose centrelines cross still do not conflict: successor and predecessor,
/// a split (same start) or a merge (same end).
bool joined(const LaneletGraph& g, std::size_t a, std::size_t b, const LaneletMap& map, const JunctionParams& params) {
  const auto& succ = g.successors[a];
  const auto& pred = g.predecessors[a];
  if (std::find(succ.begin(), succ.end(), static_cast<int>(b)) != succ.end() ||
      std::find(pred.begin(), pred.end(), static_cast<int>(b)) != pred.end()) {
    return true;
  }
  const Lanelet& la = map.lanelets[a];
  const Lanelet& lb = map.lanelets[b];
  const double tol = params.join_tolerance_m;
  return geometry::distance(la.centreline.front(), lb.centreline.front()) <= tol + 1e-9 ||  // split
         geometry::distance(la.centreline.back(), lb.centreline.back()) <= tol + 1e-9;      // merge
}

/// The lanelets of some junction area, and which of them belong to one junction (one root of `sets`).
struct AreaLanelets {
  std::vector<bool> in_area;
  UnionFind sets;
  explicit AreaLanelets(std::size_t n) : in_area(n, false), sets(n) {}
};

AreaLanelets area_lanelets(const LaneletMap& map, const LaneletGraph& g, const JunctionParams& params) {
  const std::size_t n = map.lanelets.size();
  AreaLanelets area(n);
  for (const auto& [ia, ib] : crossing_lanelets(map, params)) {
    const auto a = static_cast<std::size_t>(ia), b = static_cast<std::size_t>(ib);
    if (joined(g, a, b, map, params)) continue;
    area.in_area[a] = area.in_area[b] = true;
    area.sets.unite(ia, ib);
  }
  // Lanelets between two area lanelets of one junction belong to it too (in lanelet order: one
  // added here can make the next one a lanelet between two).
  for (std::size_t a = 0; a < n; ++a) {
    if (area.in_area[a]) continue;
    for (int p : g.predecessors[a]) {
      for (int s : g.successors[a]) {
        if (area.in_area[p] && area.in_area[s] && area.sets.find(p) == area.sets.find(s)) {
          area.in_area[a] = true;
          area.sets.unite(static_cast<int>(a), p);
        }
      }
    }
  }
  for (std::size_t a = 0; a < n; ++a) {
    if (!area.in_area[a]) continue;
    for (int s : g.successors[a]) {
      if (area.in_area[s]) area.sets.unite(static_cast<int>(a), s);
    }
  }
  return area;
}

/// The entry gate of area lanelet `li`; its heading is the approach's (the predecessor's last
/// metres) if there is a predecessor.
Gate entry_gate(const LaneletMap& map, const LaneletGraph& g, int li, const JunctionParams& params) {
  const Lanelet& ll = map.lanelets[li];
  double h = polyline_heading(ll.centreline, true, params.heading_window_m);
  if (!g.predecessors[li].empty()) {
    h = polyline_heading(map.lanelets[g.predecessors[li].front()].centreline, false, params.heading_window_m);
  }
  return {li, ll.left.front(), ll.right.front(), ll.centreline.front(), h};
}

/// The exit gate of area lanelet `li`, heading along its successor's first metres if it has one.
Gate exit_gate(const LaneletMap& map, const LaneletGraph& g, int li, const JunctionParams& params) {
  const Lanelet& ll = map.lanelets[li];
  double h = polyline_heading(ll.centreline, false, params.heading_window_m);
  if (!g.successors[li].empty()) {
    h = polyline_heading(map.lanelets[g.successors[li].front()].centreline, true, params.heading_window_m);
  }
  return {li, ll.left.back(), ll.right.back(), ll.centreline.back(), h};
}

/// The regulatory elements of a map by id (a map may give two the same id).
using RegulatoryIndex = std::unordered_map<std::int64_t, std::vector<const RegulatoryElement*>>;

RegulatoryIndex regulatory_index(const LaneletMap& map) {
  RegulatoryIndex out;
  for (const auto& re : map.regulatory_elements) out[re.id].push_back(&re);
  return out;
}

/// The regulatory elements of the area lanelets and their predecessors (the approach lanes carry
/// the stop signs in Lanelet2 maps), speed limits aside, sorted and comma-separated.
std::string junction_control(const LaneletMap& map, const LaneletGraph& g, const RegulatoryIndex& regs,
                             const std::vector<int>& members) {
  std::set<std::string> control;
  for (int li : members) {
    std::vector<int> related = {li};
    related.insert(related.end(), g.predecessors[li].begin(), g.predecessors[li].end());
    for (int r : related) {
      for (std::int64_t reg_id : map.lanelets[r].regulatory_elements) {
        const auto it = regs.find(reg_id);
        if (it == regs.end()) continue;
        for (const RegulatoryElement* re : it->second) {
          if (re->subtype != "speed_limit" && !re->subtype.empty()) control.insert(re->subtype);
        }
      }
    }
  }
  std::string out;
  for (const auto& c : control) out += (out.empty() ? "" : ",") + c;
  return out;
}

Junction make_junction(const LaneletMap& map, const LaneletGraph& g, const RegulatoryIndex& regs,
                       const std::vector<int>& members, const JunctionParams& params) {
  Junction junction;
  junction.area = members;
  const std::set<int> area(members.begin(), members.end());
  const auto in_area = [&](int i) { return area.contains(i); };
  std::vector<Gate> entries;
  std::vector<Gate> exits;
  for (int li : members) {
    if (std::none_of(g.predecessors[li].begin(), g.predecessors[li].end(), in_area)) {
      entries.push_back(entry_gate(map, g, li, params));
    }
    if (std::none_of(g.successors[li].begin(), g.successors[li].end(), in_area)) {
      exits.push_back(exit_gate(map, g, li, params));
    }
  }
  junction.approaches = group_gates(entries, params);
  junction.exits = group_gates(exits, params);
  junction.control = junction_control(map, g, regs, members);
  return junction;
}

}  // namespace

// Only pieces whose boxes meet are paired, through one R-tree of every lanelet's pieces, so the
// cost grows with the pieces and the pieces that meet, not with the samples of two lanelets whose
// boxes overlap: parallel lanes kilometres long, tilted by the projection, have boxes that overlap
// all along and pieces that never meet.
std::vector<std::pair<int, int>> crossing_lanelets(const LaneletMap& map, const JunctionParams& params) {
  std::vector<BoxEntry> boxes;
  const std::vector<Piece> pieces = centreline_pieces(map, boxes);
  BoxIndex index(boxes);
  std::set<std::pair<int, int>> found;
  for (std::size_t i = 0; i < pieces.size(); ++i) {
    for (const int j : index.meeting(boxes[i].first, static_cast<int>(i))) {
      const Piece& p = pieces[i];
      const Piece& q = pieces[static_cast<std::size_t>(j)];
      if (p.lanelet == q.lanelet) continue;
      const std::pair<int, int> pair(std::min(p.lanelet, q.lanelet), std::max(p.lanelet, q.lanelet));
      if (!found.contains(pair) && pieces_cross(map, p, q, params)) found.insert(pair);
    }
  }
  return {found.begin(), found.end()};
}

std::vector<Junction> find_junctions(const LaneletMap& map, const JunctionParams& params) {
  params.validate();
  const LaneletGraph g = build_lanelet_graph(map, params.join_tolerance_m);
  AreaLanelets area = area_lanelets(map, g, params);
  // Junctions in the order of their first lanelet (whatever the union order made their roots).
  std::map<int, std::size_t> component_of_root;
  std::vector<std::vector<int>> components;
  for (std::size_t a = 0; a < map.lanelets.size(); ++a) {
    if (!area.in_area[a]) continue;
    const auto [it, fresh] = component_of_root.try_emplace(area.sets.find(static_cast<int>(a)), components.size());
    if (fresh) components.emplace_back();
    components[it->second].push_back(static_cast<int>(a));
  }
  const RegulatoryIndex regs = regulatory_index(map);
  std::vector<Junction> out;
  for (const std::vector<int>& members : components) out.push_back(make_junction(map, g, regs, members, params));
  std::stable_sort(out.begin(), out.end(),
                   [](const Junction& a, const Junction& b) { return a.area.size() > b.area.size(); });
  for (std::size_t i = 0; i < out.size(); ++i) out[i].index = static_cast<int>(i);
  return out;
}

TurnKind classify_turn(double turn_angle_rad, const JunctionParams& p) {
  const double a = geometry::wrap_angle(turn_angle_rad);
  if (a >= p.left_turn_min_rad && a <= p.left_turn_max_rad) return TurnKind::kLeft;
  if (-a >= p.left_turn_min_rad && -a <= p.left_turn_max_rad) return TurnKind::kRight;
  if (std::abs(a) < p.left_turn_min_rad) return TurnKind::kStraight;
  return TurnKind::kUTurn;
}

Movement make_movement(const Junction& junction, int approach, int exit, const JunctionParams& params) {
  Movement m;
  m.approach = approach;
  m.exit = exit;
  const RoadEnd& from = junction.approaches.at(approach);
  const RoadEnd& to = junction.exits.at(exit);
  m.turn_angle_rad = geometry::wrap_angle(to.heading_rad - from.heading_rad);
  m.kind = classify_turn(m.turn_angle_rad, params);
  m.name = (junction.index > 0 ? "ix" + std::to_string(junction.index) + ":" : "") + from.name + ">" + to.name;
  return m;
}

namespace {

/// The successors of each lanelet of a junction's area within the area (the map's graph cut to
/// the area: built from the area alone, so a movement costs the area's size, not the map's).
using AreaSuccessors = std::map<int, std::vector<int>>;

AreaSuccessors area_successors(const LaneletMap& map, const std::vector<int>& area, double join_tolerance_m) {
  std::vector<int> sorted = area;
  std::sort(sorted.begin(), sorted.end());
  AreaSuccessors out;
  for (int a : sorted) out[a];
  for_each_link(map, sorted, join_tolerance_m, [&](int a, int b) { out[a].push_back(b); });
  return out;
}

/// The fewest lanelets of the area leading from `from` to `to` (both included); empty if none.
std::vector<int> area_chain(const AreaSuccessors& g, int from, int to) {
  std::map<int, int> parent{{from, from}};
  std::vector<int> frontier{from};
  for (std::size_t head = 0; head < frontier.size(); ++head) {
    const int c = frontier[head];
    if (c == to) {
      std::vector<int> chain{to};
      while (chain.back() != from) chain.push_back(parent[chain.back()]);
      std::reverse(chain.begin(), chain.end());
      return chain;
    }
    const auto it = g.find(c);
    if (it == g.end()) continue;
    for (int s : it->second) {
      if (parent.emplace(s, c).second) frontier.push_back(s);
    }
  }
  return {};
}

const Gate* leftmost_gate(const RoadEnd& e) {
  const Gate* b = &e.gates.front();
  for (const Gate& gt : e.gates) {
    if (left_offset(gt.centre, b->centre, e.heading_rad) > 0.0) b = &gt;
  }
  return b;
}

/// The entry and exit gates of a movement: the leftmost pair that the area connects (largest left
/// offsets relative to their own headings), or the leftmost gates if the map does not connect them.
std::pair<const Gate*, const Gate*> turn_gates(const LaneletMap& map, const Junction& junction, const Movement& m,
                                               const JunctionParams& params) {
  const RoadEnd& ap = junction.approaches.at(m.approach);
  const RoadEnd& ex = junction.exits.at(m.exit);
  const AreaSuccessors g = area_successors(map, junction.area, params.join_tolerance_m);
  const Gate* best_in = nullptr;
  const Gate* best_out = nullptr;
  double best_score = -std::numeric_limits<double>::infinity();
  for (const Gate& gi : ap.gates) {
    for (const Gate& go : ex.gates) {
      if (area_chain(g, gi.lanelet, go.lanelet).empty()) continue;  // not reached through the area
      const double score = left_offset(gi.centre, ap.gates.front().centre, ap.heading_rad) +
                           left_offset(go.centre, ex.gates.front().centre, ex.heading_rad);
      if (score > best_score) {
        best_score = score;
        best_in = &gi;
        best_out = &go;
      }
    }
  }
  if (best_in == nullptr) return {leftmost_gate(ap), leftmost_gate(ex)};
  return {best_in, best_out};
}

/// Signed distance along `u` from `centre` to the nearest stop line crossing the lane's line
/// within `search_m` of it; nullopt if there is none.
std::optional<double> stop_line_offset(const StopLineIndex& stop_lines, Vec2 centre, Vec2 u, double search_m) {
  double best_t = std::numeric_limits<double>::infinity();
  const Vec2 a = centre - u * search_m;
  const Vec2 b = centre + u * search_m;
  for (const auto& [p0, p1] : stop_lines.near(a, b)) {
    const auto t = segment_crossing(a, b, p0, p1);
    if (!t) continue;
    const double signed_m = (*t * 2.0 - 1.0) * search_m;
    if (std::abs(signed_m) < std::abs(best_t)) best_t = signed_m;
  }
  if (!std::isfinite(best_t)) return std::nullopt;
  return best_t;
}

}  // namespace

namespace {

/// The map's stop-line segments, in its order (way, then segment along it).
std::vector<std::pair<Vec2, Vec2>> stop_line_segments(const LaneletMap& map) {
  std::vector<std::pair<Vec2, Vec2>> out;
  for (const MapWay* w : map.ways_of_type("stop_line")) {
    for (std::size_t i = 1; i < w->points.size(); ++i) out.emplace_back(w->points[i - 1], w->points[i]);
  }
  return out;
}

/// Each segment's bounding box, with its index.
std::vector<BoxEntry> segment_boxes(const std::vector<std::pair<Vec2, Vec2>>& segments) {
  std::vector<BoxEntry> out;
  for (const auto& [p, q] : segments) {
    out.emplace_back(Box(BoxPoint(std::min(p.x, q.x), std::min(p.y, q.y)), BoxPoint(std::max(p.x, q.x), std::max(p.y, q.y))),
                     static_cast<int>(out.size()));
  }
  return out;
}

}  // namespace

struct StopLineIndex::Impl {
  explicit Impl(std::vector<std::pair<Vec2, Vec2>> s) : segments(std::move(s)), index(segment_boxes(segments)) {}
  std::vector<std::pair<Vec2, Vec2>> segments;  // in the map's order
  BoxIndex index;
};

StopLineIndex::StopLineIndex(const LaneletMap& map) : impl_(std::make_unique<Impl>(stop_line_segments(map))) {}

StopLineIndex::~StopLineIndex() = default;

std::vector<std::pair<Vec2, Vec2>> StopLineIndex::near(Vec2 a, Vec2 b) const {
  // Widened by a few rounding errors: the exact crossing test follows.
  const Box query = box_around({0.5 * (a.x + b.x), 0.5 * (a.y + b.y)}, 0.5 * std::max(std::abs(a.x - b.x), std::abs(a.y - b.y)));
  std::vector<int> order;
  impl_->index.meeting(query, -1, order);
  std::vector<std::pair<Vec2, Vec2>> out;
  for (int k : order) out.push_back(impl_->segments[static_cast<std::size_t>(k)]);
  return out;
}

MovementGeometry movement_geometry(const LaneletMap& map, const Junction& junction, const Movement& m,
                                   const JunctionParams& params) {
  return movement_geometry(map, junction, m, params, StopLineIndex(map));
}

namespace {

/// The geometry of movement `m` from entry gate `in` to exit gate `out`.
MovementGeometry gates_geometry(const Junction& junction, const Movement& m, const JunctionParams& params,
                                const StopLineIndex& stop_lines, const Gate* in, const Gate* out) {
  MovementGeometry mg;
  mg.entry_lanelet = in->lanelet;
  mg.exit_lanelet = out->lanelet;
  mg.start_heading_rad = in->heading_rad;
  mg.exit_heading_rad = out->heading_rad;
  mg.A = in->centre;
  mg.E = out->centre;
  const Vec2 u = geometry::unit(mg.start_heading_rad);
  if (const auto t = stop_line_offset(stop_lines, in->centre, u, params.stop_line_search_m)) {
    mg.A = in->centre + u * *t;
    mg.on_stop_line = true;
  }
  const Gate* div_in = leftmost_gate(junction.approaches.at(m.approach));
  mg.B = mg.A + u.left() * left_offset(div_in->left, mg.A, mg.start_heading_rad);
  const Gate* div_out = leftmost_gate(junction.exits.at(m.exit));
  const Vec2 ue = geometry::unit(mg.exit_heading_rad);
  mg.D = mg.E + ue.left() * left_offset(div_out->left, mg.E, mg.exit_heading_rad);
  return mg;
}

}  // namespace

MovementGeometry movement_geometry(const LaneletMap& map, const Junction& junction, const Movement& m,
                                   const JunctionParams& params, const StopLineIndex& stop_lines) {
  const auto [in, out] = turn_gates(map, junction, m, params);
  return gates_geometry(junction, m, params, stop_lines, in, out);
}

std::vector<MovementGeometry> lane_geometries(const LaneletMap& map, const Junction& junction, const Movement& m,
                                              const JunctionParams& params, const StopLineIndex& stop_lines) {
  const AreaSuccessors g = area_successors(map, junction.area, params.join_tolerance_m);
  std::vector<MovementGeometry> out;
  for (const Gate& gi : junction.approaches.at(m.approach).gates) {
    for (const Gate& go : junction.exits.at(m.exit).gates) {
      std::vector<int> chain = area_chain(g, gi.lanelet, go.lanelet);
      if (chain.empty()) continue;
      out.push_back(gates_geometry(junction, m, params, stop_lines, &gi, &go));
      out.back().area_lanelets = std::move(chain);
    }
  }
  if (out.empty()) out.push_back(movement_geometry(map, junction, m, params, stop_lines));
  return out;
}

}  // namespace ctp::maps
