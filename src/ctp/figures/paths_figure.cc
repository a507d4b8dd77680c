#include "ctp/figures/paths_figure.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

namespace ctp::figures {

using geometry::Vec2;
using viz::Color;
using viz::Stroke;

std::vector<Vec2> polyline_of(const geometry::Path& p, double spacing_m, double before_m) {
  std::vector<Vec2> pts;
  if (before_m > 0.0) pts.push_back(p.point_at(-before_m));
  for (const auto& s : p.sample(spacing_m)) pts.push_back(s.point);
  return pts;
}

namespace {

using Legend = std::vector<viz::Canvas::LegendEntry>;

std::string fixed(double v, int digits) {
  std::ostringstream os;
  os.setf(std::ios::fixed);
  os.precision(digits);
  os << v;
  return os.str();
}

/// The critical zone (orange) and its bounding square.
void draw_zone(viz::Canvas& c, const intersection::TurnPaths& tp) {
  c.polygon(tp.zone.polygon, Color::hex(0xff9f1c, 0.35), Stroke{Color::hex(0xe07b00), 1.5, {}});
  c.polygon(std::vector<Vec2>(tp.zone.square.begin(), tp.zone.square.end()), std::nullopt,
            Stroke{Color::hex(0xe07b00), 1.0, {4.0, 4.0}});
}

/// The routes of the other vehicles, coloured by intention.
void draw_routes(viz::Canvas& c, const std::vector<FigureRoute>& routes, Legend& legend) {
  const struct {
    intersection::Intention intention;
    Color colour;
    const char* label;
  } kinds[] = {{intersection::Intention::straight, Color::hex(0x444444), "oncoming routes: straight"},
               {intersection::Intention::left, Color::hex(0x6a3d9a), "oncoming routes: left"},
               {intersection::Intention::right, Color::hex(0x1b9e77), "oncoming routes: right"}};
  for (const auto& k : kinds) {
    bool any = false;
    for (const FigureRoute& r : routes) {
      if (r.intention != k.intention) continue;
      c.polyline(polyline_of(*r.path, 0.25, 8.0), {k.colour.with_alpha(0.75), 1.5, {2.0, 4.0}});
      any = true;
    }
    if (any) legend.push_back({k.label, {k.colour, 1.5, {2.0, 4.0}}});
  }
}

/// The candidates' conflict regions with the opposite approach's routes (the potential collision
/// area, Fig. 1 (b)).
void draw_conflicts(viz::Canvas& c, const intersection::TurnPaths& tp, const std::vector<FigureRoute>& routes,
                    double conflict_distance_m, Legend& legend) {
  for (const geometry::Path& p : tp.candidates) {
    for (const FigureRoute& r : routes) {
      if (!r.opposite) continue;
      for (const auto& cr : intersection::conflict_regions(p, *r.path, conflict_distance_m)) {
        std::vector<Vec2> pts;
        for (double s = cr.ego_s.begin_m; s <= cr.ego_s.end_m; s += 0.1) pts.push_back(p.point_at(s));
        c.polyline(pts, {Color::hex(0xd62728, 0.25), 9.0, {}});
      }
    }
  }
  legend.push_back({"conflict with opposite approach", {Color::hex(0xd62728, 0.4), 9.0, {}}});
}

/// The baseline and the candidate paths, and the CTPs.
void draw_ego_paths(viz::Canvas& c, const intersection::TurnPaths& tp, Legend& legend) {
  c.polyline(polyline_of(tp.baseline, 0.25, 6.0), {Color::hex(0x000000), 2.0, {8.0, 5.0}});
  const bool quarter = std::abs(std::abs(tp.zone.turn_angle_rad) - std::numbers::pi / 2.0) < 0.02;
  legend.push_back({std::string("baseline (") + (quarter ? "one quarter circle" : "one arc") + ", R = " +
                        fixed(tp.baseline_radius_m, 2) + " m)",
                    {Color::hex(0x000000), 2.0, {8.0, 5.0}}});
  for (std::size_t i = 0; i < tp.candidates.size(); ++i) {
    const Color col = viz::palette(i);
    c.polyline(polyline_of(tp.candidates[i], 0.25, 6.0), {col, 2.5, {}});
    const auto& k = tp.ctps[i];
    legend.push_back({intersection::ctp_path_name(k.index - 1) + ": c = " + fixed(k.ratio, 2) + ", l = " +
                          fixed(k.distance_m, 2) + " m, R = " + fixed(k.radius_m, 2) + " m",
                      {col, 2.5, {}}});
  }
  for (std::size_t i = 0; i < tp.ctps.size(); ++i) {
    c.circle(tp.ctps[i].position, 5.0, Color::hex(0xd62728), Stroke{Color::hex(0xffffff), 1.5, {}});
    const double side = tp.zone.turn_angle_rad > 0 ? 1.0 : -1.0;
    c.text(tp.ctps[i].position, "CTP" + std::to_string(tp.ctps[i].index), 12.0, Color::hex(0xd62728),
           side > 0 ? viz::Anchor::left : viz::Anchor::right, {side * 9.0, 4.0});
  }
}

/// The points A to E and the goal.
void draw_zone_points(viz::Canvas& c, const intersection::TurnPaths& tp, Legend& legend) {
  const struct {
    Vec2 p;
    const char* name;
  } pts[] = {{tp.zone.A, "A"}, {tp.zone.B, "B"}, {tp.zone.C, "C"}, {tp.zone.D, "D"}, {tp.zone.E, "E"}};
  for (const auto& q : pts) {
    c.circle(q.p, 3.5, Color::hex(0x000000));
    c.text(q.p, q.name, 13.0, Color::hex(0x000000), viz::Anchor::left, {5.0, -5.0});
  }
  c.circle(tp.goal, 5.0, Color::hex(0x2ca02c), Stroke{Color::hex(0xffffff), 1.5, {}});
  c.text(tp.goal, "goal", 12.0, Color::hex(0x1a6b1a), viz::Anchor::centre, {0.0, -10.0});
  legend.push_back({"critical zone, L = " + fixed(tp.zone.L_m, 2) + " m", {Color::hex(0xff9f1c, 0.8), 8.0, {}}});
}

}  // namespace

void draw_turn_overlay(viz::Canvas& c, const intersection::TurnPaths& tp, const std::vector<FigureRoute>& routes,
                       double conflict_distance_m, const PathsFigureOptions& opt, const std::string& caption) {
  draw_zone(c, tp);
  Legend legend;
  if (opt.show_routes) draw_routes(c, routes, legend);
  const bool any_opposite = std::any_of(routes.begin(), routes.end(), [](const FigureRoute& r) { return r.opposite; });
  if (opt.show_conflicts && any_opposite) draw_conflicts(c, tp, routes, conflict_distance_m, legend);
  draw_ego_paths(c, tp, legend);
  draw_zone_points(c, tp, legend);
  c.legend(legend);
  c.text_px({static_cast<double>(c.width_px()) - 12.0, static_cast<double>(c.height_px()) - 12.0},
            caption + ", 1 px = " + fixed(1.0 / c.px_per_m(), 3) + " m",
            12.0, Color::hex(0x333333), viz::Anchor::right);
}

std::unique_ptr<viz::Canvas> draw_paths_figure(const intersection::Intersection& x, const intersection::TurnPaths& tp,
                                               const std::vector<intersection::Route>& routes, const PathsFigureOptions& opt) {
  viz::Bounds view;
  if (x.site() != nullptr) {
    // A map site: the turn, and the routes from 10 m before their stop lines to 10 m past their exits.
    for (const intersection::Route& r : routes) {
      const double end = std::max(0.0, r.path.length_m() - 20.0);
      for (double s = -10.0; s <= end; s += 2.0) view.include(r.path.point_at(s));
    }
  } else {
    for (intersection::Arm a : intersection::kArms) {
      const Vec2 u = intersection::Intersection::out_direction(a);
      view.include(u * (x.stop_line_m(a) + 8.0));
      const auto& s = x.spec().arm(a);
      view.include(u * x.stop_line_m(a) + u.left() * (std::max(s.lanes_in, s.lanes_out) * s.lane_width_m));
      view.include(u * x.stop_line_m(a) - u.left() * (std::max(s.lanes_in, s.lanes_out) * s.lane_width_m));
    }
  }
  for (const Vec2& p : tp.zone.square) view.include(p);
  view.include(tp.goal);
  view.pad(opt.view_margin_m);
  auto canvas = std::make_unique<viz::Canvas>(view, opt.width_px, 10.0);
  viz::Canvas& c = *canvas;
  c.fill_background(Color::hex(0xe8eee4));

  // Roads.
  for (const auto& quad : x.road_surfaces()) c.polygon(quad, Color::hex(0x9a9a9a));
  for (const intersection::Marking& m : x.markings()) {
    switch (m.kind) {
      case intersection::Marking::Kind::centre_line: c.segment(m.a, m.b, {Color::hex(0xf2c300), 2.0, {}}); break;
      case intersection::Marking::Kind::lane_line: c.segment(m.a, m.b, {Color::hex(0xffffff), 1.5, {10.0, 10.0}}); break;
      case intersection::Marking::Kind::edge: c.segment(m.a, m.b, {Color::hex(0xffffff), 2.0, {}}); break;
      case intersection::Marking::Kind::stop_line: c.segment(m.a, m.b, {Color::hex(0xffffff), 5.0, {}}); break;
    }
  }

  std::vector<FigureRoute> drawn;
  const intersection::Arm opposite = intersection::Intersection::exit_arm(x.spec().ego_approach, intersection::Intention::straight);
  for (const intersection::Route& r : routes) drawn.push_back({&r.path, r.intention, r.approach == opposite});
  draw_turn_overlay(c, tp, drawn, x.spec().paths.conflict_distance_m, opt,
                    x.site() != nullptr ? x.site()->source
                                        : x.spec().name + " (" + std::string(intersection::to_string(x.spec().traffic)) + "-hand traffic)");
  return canvas;
}

}  // namespace ctp::figures
