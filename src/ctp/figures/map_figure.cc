#include "ctp/figures/map_figure.h"

namespace ctp::figures {

using geometry::Vec2;
using viz::Color;
using viz::Stroke;

void draw_lanelet_map(viz::Canvas& c, const maps::LaneletMap& map, const LaneletMapStyle& style) {
  if (style.lanelet_fill) {
    for (const auto& l : map.lanelets) {
      if (l.polygon.size() >= 3) c.polygon(l.polygon, *style.lanelet_fill);
    }
  }
  const Stroke lane{Color::hex(0x9a9a9a), 1.0, {}};
  const Stroke curb{Color::hex(0x505050), 1.6, {}};
  const Stroke virt{Color::hex(0xc8c8c8), 0.8, {4.0, 3.0}};
  const Stroke stop{Color::hex(0x202020), 3.0, {}};
  for (const auto& w : map.ways) {
    if (w.points.size() < 2 || w.type == "traffic_sign" || w.type.empty()) continue;
    if (w.type == "stop_line") {
      c.polyline(w.points, stop);
    } else if (w.type == "virtual") {
      c.polyline(w.points, virt);
    } else {
      c.polyline(w.points, w.type == "curbstone" ? curb : lane);
    }
  }
}

viz::Bounds junction_bounds(const maps::LaneletMap& map, const std::vector<maps::Junction>& junctions) {
  viz::Bounds b;
  for (const auto& junction : junctions) {
    for (int li : junction.area) {
      for (const Vec2& p : map.lanelets[static_cast<std::size_t>(li)].polygon) b.include(p);
    }
  }
  if (!b.valid()) {
    for (const auto& l : map.lanelets) {
      for (const Vec2& p : l.polygon) b.include(p);
    }
  }
  return b;
}

std::unique_ptr<viz::Canvas> draw_map_paths_figure(const maps::LaneletMap& map, const intersection::TurnPaths& tp,
                                                   const std::vector<FigureRoute>& routes, double conflict_distance_m,
                                                   const std::string& caption, const PathsFigureOptions& opt) {
  viz::Bounds view;
  for (const Vec2& p : tp.zone.square) view.include(p);
  for (const Vec2& p : tp.zone.polygon) view.include(p);
  view.include(tp.goal);
  for (const FigureRoute& r : routes) view.include(r.path->point_at(0.0));
  view.pad(opt.view_margin_m + 4.0);
  auto canvas = std::make_unique<viz::Canvas>(view, opt.width_px, 10.0);
  viz::Canvas& c = *canvas;
  c.fill_background(Color::hex(0xe8eee4));
  draw_lanelet_map(c, map, {Color::hex(0xc4c4c4)});
  draw_turn_overlay(c, tp, routes, conflict_distance_m, opt, caption);
  return canvas;
}

}  // namespace ctp::figures
