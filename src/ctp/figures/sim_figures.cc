#include "ctp/figures/sim_figures.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "ctp/figures/paths_figure.h"
#include "ctp/viz/chart.h"

namespace ctp::figures {

using viz::Color;

namespace {
std::string fmt1(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.1f", v);
  return b;
}

/// A chart against the episode's time, without panels yet.
viz::FigureSpec time_figure(const std::string& title) {
  viz::FigureSpec f;
  f.title = title;
  f.x_label = "time (s)";
  return f;
}

std::vector<double> step_times(const sim::EpisodeResult& r) {
  std::vector<double> t;
  for (const auto& st : r.steps) t.push_back(st.t_s);
  return t;
}
}  // namespace

void write_trajectory_figure(const sim::Scenario& s, const sim::EpisodeResult& r, const std::string& png_path) {
  const intersection::Intersection x{s.intersection};
  const intersection::TurnPaths tp = x.ego_paths();
  std::vector<intersection::Route> routes;
  for (const auto& o : s.oncoming) routes.push_back(x.route_from(o.approach, o.lane, o.intention));
  PathsFigureOptions opt;
  opt.show_conflicts = false;
  auto canvas = draw_paths_figure(x, tp, routes, opt);
  viz::Canvas& c = *canvas;
  double vmax = 1.0;
  for (const auto& st : r.steps) {
    vmax = std::max(vmax, st.ego_v_mps);
    for (const auto& v : st.vehicles) vmax = std::max(vmax, v.v_mps);
  }
  for (const auto& st : r.steps) {
    for (const auto& v : st.vehicles) {
      if (v.present) c.circle({v.x_m, v.y_m}, 4.0, viz::colormap(v.v_mps / vmax), viz::Stroke{Color::hex(0x333333), 0.8, {}});
    }
    c.circle({st.ego_x_m, st.ego_y_m}, 5.0, viz::colormap(st.ego_v_mps / vmax), viz::Stroke{Color::hex(0x000000), 1.2, {}});
  }
  // Colour bar.
  const double x0 = c.width_px() - 260.0;
  const double y0 = 20.0;
  for (int i = 0; i < 200; ++i) c.fill_rect_px({x0 + i, y0 - 10.0}, 1.5, 12.0, viz::colormap(i / 199.0));
  c.text_px({x0, y0 + 18.0}, "0", 11.0, Color::hex(0x222222));
  c.text_px({x0 + 200.0, y0 + 18.0}, fmt1(vmax) + " m/s", 11.0, Color::hex(0x222222), viz::Anchor::right);
  c.text_px({x0 + 100.0, y0 + 34.0}, "speed (ego: black ring)", 11.0, Color::hex(0x222222), viz::Anchor::centre);
  c.text_px({12.0, static_cast<double>(c.height_px()) - 12.0},
            s.name + ": " + std::string(sim::to_string(r.metrics.outcome)) + ", path " + r.metrics.path_name +
                (r.metrics.time_to_pass_s ? ", passed at " + fmt1(*r.metrics.time_to_pass_s) + " s" : ""),
            13.0, Color::hex(0x111111), viz::Anchor::left, true);
  c.write_png(png_path);
}

void write_belief_figure(const sim::Scenario& s, const sim::EpisodeResult& r, const std::string& png_path) {
  viz::FigureSpec f =
      time_figure(s.name + ": belief over each oncoming vehicle's intention, and the ego's acceleration");
  const std::vector<double> t = step_times(r);
  const std::size_t nv = r.steps.empty() ? 0 : r.steps.front().vehicles.size();
  static const unsigned kColours[3] = {0x6a3d9a, 0x444444, 0x1b9e77};  // per intersection::kIntentions
  for (std::size_t i = 0; i < nv; ++i) {
    viz::Panel p;
    p.y_label = "vehicle " + std::to_string(i) + " (true: " +
                std::string(intersection::to_string(r.steps.back().vehicles[i].intention)) + ")";
    p.y_min = 0.0;
    p.y_max = 1.0;
    for (int k = 0; k < 3; ++k) {
      viz::Series se;
      se.label =
          "P(" + std::string(intersection::to_string(intersection::kIntentions[static_cast<std::size_t>(k)])) + ")";
      se.stroke = {Color::hex(kColours[k]), 2.0, {}};
      se.x = t;
      for (const auto& st : r.steps) {
        const auto& v = st.vehicles[i];
        se.y.push_back(v.present && (v.belief[0] + v.belief[1] + v.belief[2]) > 0.0 ? v.belief[static_cast<std::size_t>(k)]
                                                                                    : std::nan(""));
      }
      p.series.push_back(se);
    }
    f.panels.push_back(p);
  }
  viz::Panel a;
  a.y_label = "acceleration (m/s^2)";
  a.y_min = -4.5;
  a.y_max = 4.5;
  viz::Series acc;
  acc.label = "chosen acceleration";
  acc.stroke = {Color::hex(0xd62728), 2.0, {}};
  acc.steps = true;
  acc.x = t;
  for (const auto& st : r.steps) acc.y.push_back(st.decision.accel_mps2);
  a.series.push_back(acc);
  for (const auto& st : r.steps) {
    if (st.decision.turn) a.vlines.emplace_back(st.t_s, "turn: " + intersection::ctp_path_name(st.decision.path));
  }
  f.panels.push_back(a);
  viz::write_chart(f, png_path);
}

void write_speed_figure(const sim::Scenario& s, const sim::EpisodeResult& r, const std::string& png_path) {
  viz::FigureSpec f = time_figure(s.name + ": speed and marching ratio of the ego");
  const std::vector<double> t = step_times(r);
  viz::Panel sp;
  sp.y_label = "speed (m/s)";
  sp.y_min = 0.0;
  viz::Series ego;
  ego.label = "ego";
  ego.stroke = {viz::palette(0), 2.2, {}};
  ego.x = t;
  for (const auto& st : r.steps) ego.y.push_back(st.ego_v_mps);
  sp.series.push_back(ego);
  for (std::size_t i = 0; !r.steps.empty() && i < r.steps.front().vehicles.size(); ++i) {
    viz::Series o;
    o.label = "oncoming " + std::to_string(i);
    o.stroke = {viz::palette(i + 1), 1.5, {6.0, 4.0}};
    o.x = t;
    for (const auto& st : r.steps) o.y.push_back(st.vehicles[i].present ? st.vehicles[i].v_mps : std::nan(""));
    sp.series.push_back(o);
  }
  viz::Panel mr;
  mr.y_label = "marching ratio s / path length";
  viz::Series m;
  m.label = "ego";
  m.stroke = {viz::palette(0), 2.2, {}};
  m.x = t;
  for (const auto& st : r.steps) m.y.push_back(st.march_ratio);
  mr.series.push_back(m);
  mr.vlines.emplace_back(0.0, "");
  if (r.metrics.time_to_pass_s) {
    sp.vlines.emplace_back(*r.metrics.time_to_pass_s, "left the intersection");
    mr.vlines.emplace_back(*r.metrics.time_to_pass_s, "left the intersection");
  }
  f.panels.push_back(sp);
  f.panels.push_back(mr);
  viz::write_chart(f, png_path);
}

}  // namespace ctp::figures
