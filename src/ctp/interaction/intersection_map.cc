#include "ctp/interaction/intersection_map.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <numbers>
#include <numeric>
#include <queue>
#include <set>

#include "ctp/common/error.h"

namespace ctp::interaction {
namespace {

using geom::Vec2;

constexpr double kPi = std::numbers::pi;

bool same_point(std::int64_t id_a, Vec2 a, std::int64_t id_b, Vec2 b, double tol) {
  return id_a == id_b || geom::distance(a, b) <= tol;
}

/// Direction of a polyline over its first (from_start) or last `window_m` metres.
double polyline_heading(const std::vector<Vec2>& line, bool from_start, double window_m) {
  if (line.size() < 2) return 0.0;
  if (from_start) {
    const Vec2 a = line.front();
    Vec2 b = line[1];
    for (std::size_t i = 1; i < line.size(); ++i) {
      b = line[i];
      if (geom::distance(a, b) >= window_m) break;
    }
    return std::atan2(b.y - a.y, b.x - a.x);
  }
  const Vec2 b = line.back();
  Vec2 a = line[line.size() - 2];
  for (std::size_t i = line.size() - 1; i-- > 0;) {
    a = line[i];
    if (geom::distance(a, b) >= window_m) break;
  }
  return std::atan2(b.y - a.y, b.x - a.x);
}

std::string compass(double heading_rad) {
  const double h = geom::wrap_angle(heading_rad);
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
std::vector<RoadEnd> group_gates(const std::vector<Gate>& gates, const IntersectionParams& p) {
  UnionFind uf(gates.size());
  for (std::size_t i = 0; i < gates.size(); ++i) {
    for (std::size_t j = i + 1; j < gates.size(); ++j) {
      if (std::abs(geom::wrap_angle(gates[i].heading_rad - gates[j].heading_rad)) <= p.approach_heading_tolerance_rad &&
          geom::distance(gates[i].centre, gates[j].centre) <= p.approach_gap_m) {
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
double left_offset(Vec2 p, Vec2 origin, double h) { return (p - origin).dot(geom::unit(h).left()); }

}  // namespace

void IntersectionParams::validate() const {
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

LaneletGraph build_lanelet_graph(const LaneletMap& map, double join_tolerance_m) {
  const std::size_t n = map.lanelets.size();
  LaneletGraph g;
  g.successors.resize(n);
  g.predecessors.resize(n);
  for (std::size_t a = 0; a < n; ++a) {
    const Lanelet& la = map.lanelets[a];
    for (std::size_t b = 0; b < n; ++b) {
      if (a == b) continue;
      const Lanelet& lb = map.lanelets[b];
      if (same_point(la.left_nodes.back(), la.left.back(), lb.left_nodes.front(), lb.left.front(), join_tolerance_m) &&
          same_point(la.right_nodes.back(), la.right.back(), lb.right_nodes.front(), lb.right.front(), join_tolerance_m)) {
        g.successors[a].push_back(static_cast<int>(b));
        g.predecessors[b].push_back(static_cast<int>(a));
      }
    }
  }
  return g;
}

std::vector<Intersection> find_intersections(const LaneletMap& map, const IntersectionParams& params) {
  params.validate();
  const std::size_t n = map.lanelets.size();
  const LaneletGraph g = build_lanelet_graph(map, params.join_tolerance_m);
  auto linked = [&](std::size_t a, std::size_t b) {
    const auto& s = g.successors[a];
    const auto& p = g.predecessors[a];
    return std::find(s.begin(), s.end(), static_cast<int>(b)) != s.end() ||
           std::find(p.begin(), p.end(), static_cast<int>(b)) != p.end();
  };
  UnionFind uf(n);
  std::vector<bool> in_area(n, false);
  for (std::size_t a = 0; a < n; ++a) {
    const Lanelet& la = map.lanelets[a];
    for (std::size_t b = a + 1; b < n; ++b) {
      const Lanelet& lb = map.lanelets[b];
      if (linked(a, b)) continue;
      if (la.bbox_max.x < lb.bbox_min.x || lb.bbox_max.x < la.bbox_min.x || la.bbox_max.y < lb.bbox_min.y ||
          lb.bbox_max.y < la.bbox_min.y) {
        continue;
      }
      const double tol = params.join_tolerance_m;
      if (geom::distance(la.centreline.front(), lb.centreline.front()) <= tol + 1e-9) continue;  // split
      if (geom::distance(la.centreline.back(), lb.centreline.back()) <= tol + 1e-9) continue;    // merge
      bool crossing = false;
      for (std::size_t i = 1; i < la.centreline.size() && !crossing; ++i) {
        const Vec2 p0 = la.centreline[i - 1];
        const Vec2 p1 = la.centreline[i];
        for (std::size_t j = 1; j < lb.centreline.size(); ++j) {
          const Vec2 q0 = lb.centreline[j - 1];
          const Vec2 q1 = lb.centreline[j];
          if (!segment_crossing(p0, p1, q0, q1)) continue;
          const Vec2 r = (p1 - p0).normalized();
          const Vec2 s = (q1 - q0).normalized();
          const double angle = std::abs(std::atan2(r.cross(s), r.dot(s)));
          if (angle >= params.min_crossing_angle_rad && angle <= kPi - params.min_crossing_angle_rad) {
            crossing = true;
            break;
          }
        }
      }
      if (crossing) {
        in_area[a] = in_area[b] = true;
        uf.unite(static_cast<int>(a), static_cast<int>(b));
      }
    }
  }
  // Lanelets between two area lanelets belong to the area too.
  for (std::size_t a = 0; a < n; ++a) {
    if (in_area[a]) continue;
    for (int p : g.predecessors[a]) {
      for (int s : g.successors[a]) {
        if (in_area[p] && in_area[s] && uf.find(p) == uf.find(s)) {
          in_area[a] = true;
          uf.unite(static_cast<int>(a), p);
        }
      }
    }
  }
  for (std::size_t a = 0; a < n; ++a) {
    if (!in_area[a]) continue;
    for (int s : g.successors[a]) {
      if (in_area[s]) uf.unite(static_cast<int>(a), s);
    }
  }
  std::map<int, std::vector<int>> components;
  for (std::size_t a = 0; a < n; ++a) {
    if (in_area[a]) components[uf.find(static_cast<int>(a))].push_back(static_cast<int>(a));
  }
  std::vector<Intersection> out;
  for (auto& [root, members] : components) {
    Intersection ix;
    ix.area = members;
    std::set<int> area(members.begin(), members.end());
    std::vector<Gate> entries;
    std::vector<Gate> exits;
    std::set<std::string> control;
    for (int li : members) {
      const Lanelet& ll = map.lanelets[li];
      const bool has_area_pred = std::any_of(g.predecessors[li].begin(), g.predecessors[li].end(),
                                             [&](int p) { return area.contains(p); });
      const bool has_area_succ = std::any_of(g.successors[li].begin(), g.successors[li].end(),
                                             [&](int s) { return area.contains(s); });
      if (!has_area_pred) {
        // Direction of the approach: the predecessor's last metres if there is one.
        double h = polyline_heading(ll.centreline, true, params.heading_window_m);
        if (!g.predecessors[li].empty()) {
          h = polyline_heading(map.lanelets[g.predecessors[li].front()].centreline, false, params.heading_window_m);
        }
        entries.push_back({li, ll.left.front(), ll.right.front(), ll.centreline.front(), h});
      }
      if (!has_area_succ) {
        double h = polyline_heading(ll.centreline, false, params.heading_window_m);
        if (!g.successors[li].empty()) {
          h = polyline_heading(map.lanelets[g.successors[li].front()].centreline, true, params.heading_window_m);
        }
        exits.push_back({li, ll.left.back(), ll.right.back(), ll.centreline.back(), h});
      }
      // The predecessors (approach lanes) carry the stop signs in Lanelet2 maps; collect both.
      std::vector<int> related = {li};
      related.insert(related.end(), g.predecessors[li].begin(), g.predecessors[li].end());
      for (int r : related) {
        for (std::int64_t reg_id : map.lanelets[r].regulatory_elements) {
          for (const auto& re : map.regulatory_elements) {
            if (re.id == reg_id && re.subtype != "speed_limit" && !re.subtype.empty()) control.insert(re.subtype);
          }
        }
      }
    }
    ix.approaches = group_gates(entries, params);
    ix.exits = group_gates(exits, params);
    for (const auto& c : control) ix.control += (ix.control.empty() ? "" : ",") + c;
    out.push_back(std::move(ix));
  }
  std::stable_sort(out.begin(), out.end(),
                   [](const Intersection& a, const Intersection& b) { return a.area.size() > b.area.size(); });
  for (std::size_t i = 0; i < out.size(); ++i) out[i].index = static_cast<int>(i);
  return out;
}

const char* to_string(TurnKind k) {
  switch (k) {
    case TurnKind::kLeft: return "left";
    case TurnKind::kRight: return "right";
    case TurnKind::kStraight: return "straight";
    case TurnKind::kUTurn: return "u-turn";
  }
  return "?";
}

TurnKind classify_turn(double turn_angle_rad, const IntersectionParams& p) {
  const double a = geom::wrap_angle(turn_angle_rad);
  if (a >= p.left_turn_min_rad && a <= p.left_turn_max_rad) return TurnKind::kLeft;
  if (-a >= p.left_turn_min_rad && -a <= p.left_turn_max_rad) return TurnKind::kRight;
  if (std::abs(a) < p.left_turn_min_rad) return TurnKind::kStraight;
  return TurnKind::kUTurn;
}

Movement make_movement(const Intersection& ix, int approach, int exit, const IntersectionParams& params) {
  Movement m;
  m.approach = approach;
  m.exit = exit;
  m.turn_angle_rad = geom::wrap_angle(ix.exits.at(exit).heading_rad - ix.approaches.at(approach).heading_rad);
  m.kind = classify_turn(m.turn_angle_rad, params);
  m.name = (ix.index > 0 ? "ix" + std::to_string(ix.index) + ":" : "") + ix.approaches[approach].name + ">" +
           ix.exits[exit].name;
  return m;
}

namespace {

/// First crossing of any gate of `ends`, moving along it, from sample `from` on.
struct Crossing {
  int end = -1;
  int lanelet = -1;
  std::size_t sample = 0;
};
std::optional<Crossing> first_crossing(const Track& t, const std::vector<RoadEnd>& ends, std::size_t from, double margin) {
  for (std::size_t i = from + 1; i < t.samples.size(); ++i) {
    const Vec2 p0 = t.samples[i - 1].position;
    const Vec2 p1 = t.samples[i].position;
    if (p0 == p1) continue;
    for (const RoadEnd& e : ends) {
      for (const Gate& gate : e.gates) {
        const Vec2 dir = (gate.right - gate.left).normalized();
        if ((p1 - p0).dot(geom::unit(gate.heading_rad)) <= 0.0) continue;
        if (segment_crossing(p0, p1, gate.left - dir * margin, gate.right + dir * margin)) {
          return Crossing{e.index, gate.lanelet, i};
        }
      }
    }
  }
  return std::nullopt;
}

}  // namespace

std::optional<TrackPassage> find_passage(const Track& track, const Intersection& ix, const IntersectionParams& params) {
  const auto in = first_crossing(track, ix.approaches, 0, params.gate_margin_m);
  if (!in) return std::nullopt;
  const auto out = first_crossing(track, ix.exits, in->sample, params.gate_margin_m);
  if (!out) return std::nullopt;
  TrackPassage p;
  p.approach = in->end;
  p.exit = out->end;
  p.entry_gate_lanelet = in->lanelet;
  p.exit_gate_lanelet = out->lanelet;
  p.entry_sample = in->sample - 1;
  p.exit_sample = out->sample;
  return p;
}

MovementGeometry movement_geometry(const LaneletMap& map, const Intersection& ix, const Movement& m,
                                   const IntersectionParams& params) {
  const RoadEnd& ap = ix.approaches.at(m.approach);
  const RoadEnd& ex = ix.exits.at(m.exit);
  const LaneletGraph g = build_lanelet_graph(map, params.join_tolerance_m);
  const std::set<int> area(ix.area.begin(), ix.area.end());
  // Reachability through the area from each entry lanelet.
  auto reaches = [&](int from, int to) {
    std::vector<int> stack{from};
    std::set<int> seen{from};
    while (!stack.empty()) {
      const int c = stack.back();
      stack.pop_back();
      if (c == to) return true;
      for (int s : g.successors[c]) {
        if (area.contains(s) && seen.insert(s).second) stack.push_back(s);
      }
    }
    return false;
  };
  const Gate* best_in = nullptr;
  const Gate* best_out = nullptr;
  double best_score = -std::numeric_limits<double>::infinity();
  for (const Gate& gi : ap.gates) {
    for (const Gate& go : ex.gates) {
      if (!reaches(gi.lanelet, go.lanelet)) continue;
      // Leftmost pair: largest left offsets relative to their own headings.
      const double score = left_offset(gi.centre, ap.gates.front().centre, ap.heading_rad) +
                           left_offset(go.centre, ex.gates.front().centre, ex.heading_rad);
      if (score > best_score) {
        best_score = score;
        best_in = &gi;
        best_out = &go;
      }
    }
  }
  auto leftmost = [](const RoadEnd& e) {
    const Gate* b = &e.gates.front();
    for (const Gate& gt : e.gates) {
      if (left_offset(gt.centre, b->centre, e.heading_rad) > 0.0) b = &gt;
    }
    return b;
  };
  if (best_in == nullptr) {  // the map does not connect them: use the leftmost lanes
    best_in = leftmost(ap);
    best_out = leftmost(ex);
  }
  MovementGeometry mg;
  mg.entry_lanelet = best_in->lanelet;
  mg.exit_lanelet = best_out->lanelet;
  mg.start_heading_rad = best_in->heading_rad;
  mg.exit_heading_rad = best_out->heading_rad;
  mg.A = best_in->centre;
  mg.E = best_out->centre;
  // A stop line near the gate moves A onto it.
  const Vec2 u = geom::unit(mg.start_heading_rad);
  double best_t = std::numeric_limits<double>::infinity();
  for (const MapWay* w : map.ways_of_type("stop_line")) {
    for (std::size_t i = 1; i < w->points.size(); ++i) {
      const auto t = segment_crossing(best_in->centre - u * params.stop_line_search_m,
                                      best_in->centre + u * params.stop_line_search_m, w->points[i - 1], w->points[i]);
      if (!t) continue;
      const double signed_m = (*t * 2.0 - 1.0) * params.stop_line_search_m;
      if (std::abs(signed_m) < std::abs(best_t)) best_t = signed_m;
    }
  }
  if (std::isfinite(best_t)) {
    mg.A = best_in->centre + u * best_t;
    mg.on_stop_line = true;
  }
  const Gate* div_in = leftmost(ap);
  mg.B = mg.A + u.left() * left_offset(div_in->left, mg.A, mg.start_heading_rad);
  const Gate* div_out = leftmost(ex);
  const Vec2 ue = geom::unit(mg.exit_heading_rad);
  mg.D = mg.E + ue.left() * left_offset(div_out->left, mg.E, mg.exit_heading_rad);
  return mg;
}

}  // namespace ctp::interaction
