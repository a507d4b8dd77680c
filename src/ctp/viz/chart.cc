#include "ctp/viz/chart.h"

#include <cairo-svg.h>
#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "ctp/common/error.h"

namespace ctp::viz {

std::vector<double> nice_ticks(double lo, double hi, int target) {
  std::vector<double> out;
  if (!(hi > lo) || !std::isfinite(lo) || !std::isfinite(hi)) return {lo};
  const double raw = (hi - lo) / std::max(1, target);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0}) {
    step = m * mag;
    if (step >= raw) break;
  }
  for (double t = std::ceil(lo / step) * step; t <= hi + 1e-9 * step; t += step) out.push_back(std::abs(t) < 1e-12 * step ? 0.0 : t);
  return out;
}

namespace {

std::string label_of(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

void set_color(cairo_t* cr, Color c) { cairo_set_source_rgba(cr, c.r, c.g, c.b, c.a); }

void text(cairo_t* cr, double x, double y, const std::string& s, double size, Anchor a, bool bold = false,
          bool vertical = false) {
  cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL, bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
  cairo_text_extents_t e;
  cairo_text_extents(cr, s.c_str(), &e);
  double dx = 0.0;
  if (a == Anchor::centre) dx = -e.x_advance / 2.0;
  if (a == Anchor::right) dx = -e.x_advance;
  cairo_save(cr);
  cairo_translate(cr, x, y);
  if (vertical) cairo_rotate(cr, -std::numbers::pi / 2);
  cairo_move_to(cr, dx, 0.0);
  cairo_show_text(cr, s.c_str());
  cairo_restore(cr);
  cairo_new_path(cr);
}

void draw(cairo_t* cr, const FigureSpec& f, int height) {
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  constexpr double kLeft = 70, kRight = 20, kTop = 36, kGap = 30;
  const double pw = f.width_px - kLeft - kRight;
  const double ph = f.panel_height_px - kGap;
  set_color(cr, Color{0.1, 0.1, 0.1, 1});
  text(cr, f.width_px / 2.0, 22, f.title, 15, Anchor::centre, true);
  // Shared x range.
  double xlo = 1e300, xhi = -1e300;
  for (const Panel& p : f.panels) {
    for (const Series& s : p.series) {
      for (double v : s.x) {
        if (std::isfinite(v)) {
          xlo = std::min(xlo, v);
          xhi = std::max(xhi, v);
        }
      }
    }
  }
  if (f.x_min) xlo = *f.x_min;
  if (f.x_max) xhi = *f.x_max;
  if (!(xhi > xlo)) {
    xlo = 0;
    xhi = 1;
  }
  for (std::size_t pi = 0; pi < f.panels.size(); ++pi) {
    const Panel& p = f.panels[pi];
    const double top = kTop + static_cast<double>(pi) * f.panel_height_px;
    double ylo = 1e300, yhi = -1e300;
    for (const Series& s : p.series) {
      for (double v : s.y) {
        if (std::isfinite(v)) {
          ylo = std::min(ylo, v);
          yhi = std::max(yhi, v);
        }
      }
    }
    if (p.y_min) ylo = *p.y_min;
    if (p.y_max) yhi = *p.y_max;
    if (!(yhi > ylo)) {
      ylo -= 1;
      yhi += 1;
    } else if (!p.y_min || !p.y_max) {
      const double pad = 0.05 * (yhi - ylo);
      if (!p.y_min) ylo -= pad;
      if (!p.y_max) yhi += pad;
    }
    auto X = [&](double v) { return kLeft + (v - xlo) / (xhi - xlo) * pw; };
    auto Y = [&](double v) { return top + ph - (v - ylo) / (yhi - ylo) * ph; };
    // Frame, grid and ticks.
    cairo_set_line_width(cr, 1.0);
    cairo_set_dash(cr, nullptr, 0, 0);
    for (double t : nice_ticks(ylo, yhi, 5)) {
      cairo_set_source_rgba(cr, 0.88, 0.88, 0.88, 1);
      cairo_move_to(cr, kLeft, Y(t));
      cairo_line_to(cr, kLeft + pw, Y(t));
      cairo_stroke(cr);
      set_color(cr, Color{0.2, 0.2, 0.2, 1});
      text(cr, kLeft - 6, Y(t) + 4, label_of(t), 11, Anchor::right);
    }
    for (double t : nice_ticks(xlo, xhi, 10)) {
      cairo_set_source_rgba(cr, 0.92, 0.92, 0.92, 1);
      cairo_move_to(cr, X(t), top);
      cairo_line_to(cr, X(t), top + ph);
      cairo_stroke(cr);
      if (pi + 1 == f.panels.size()) {
        set_color(cr, Color{0.2, 0.2, 0.2, 1});
        text(cr, X(t), top + ph + 16, label_of(t), 11, Anchor::centre);
      }
    }
    cairo_set_source_rgb(cr, 0.3, 0.3, 0.3);
    cairo_rectangle(cr, kLeft, top, pw, ph);
    cairo_stroke(cr);
    set_color(cr, Color{0.1, 0.1, 0.1, 1});
    text(cr, 18, top + ph / 2, p.y_label, 12, Anchor::centre, false, true);
    // Data, clipped to the panel.
    cairo_save(cr);
    cairo_rectangle(cr, kLeft, top, pw, ph);
    cairo_clip(cr);
    for (const auto& [x, label] : p.vlines) {
      cairo_set_source_rgba(cr, 0.2, 0.3, 0.8, 0.8);
      const double dash[] = {5.0, 4.0};
      cairo_set_dash(cr, dash, 2, 0);
      cairo_move_to(cr, X(x), top);
      cairo_line_to(cr, X(x), top + ph);
      cairo_stroke(cr);
      cairo_set_dash(cr, nullptr, 0, 0);
      text(cr, X(x) + 3, top + 12, label, 10, Anchor::left);
    }
    for (const Series& s : p.series) {
      const std::size_t n = std::min(s.x.size(), s.y.size());
      if (s.markers) {
        for (std::size_t i = 0; i < n; ++i) {
          if (!std::isfinite(s.y[i])) continue;
          set_color(cr, i < s.marker_colors.size() ? s.marker_colors[i] : s.stroke.color);
          cairo_arc(cr, X(s.x[i]), Y(s.y[i]), std::max(2.0, s.stroke.width_px), 0, 2 * std::numbers::pi);
          cairo_fill(cr);
        }
        continue;
      }
      set_color(cr, s.stroke.color);
      cairo_set_line_width(cr, s.stroke.width_px);
      cairo_set_dash(cr, s.stroke.dash_px.empty() ? nullptr : s.stroke.dash_px.data(), static_cast<int>(s.stroke.dash_px.size()), 0);
      bool pen = false;
      for (std::size_t i = 0; i < n; ++i) {
        if (!std::isfinite(s.y[i])) {
          pen = false;
          continue;
        }
        if (!pen) {
          cairo_move_to(cr, X(s.x[i]), Y(s.y[i]));
          pen = true;
        } else {
          if (s.steps) cairo_line_to(cr, X(s.x[i]), Y(s.y[i - 1]));
          cairo_line_to(cr, X(s.x[i]), Y(s.y[i]));
        }
      }
      cairo_stroke(cr);
      cairo_set_dash(cr, nullptr, 0, 0);
    }
    cairo_restore(cr);
    // Legend (top right of the panel).
    double ly = top + 14;
    for (const Series& s : p.series) {
      if (s.label.empty()) continue;
      set_color(cr, s.stroke.color);
      if (s.markers) {
        cairo_arc(cr, kLeft + pw - 150, ly - 4, 3.5, 0, 2 * std::numbers::pi);
        cairo_fill(cr);
      } else {
        cairo_set_line_width(cr, std::max(2.0, s.stroke.width_px));
        cairo_move_to(cr, kLeft + pw - 162, ly - 4);
        cairo_line_to(cr, kLeft + pw - 140, ly - 4);
        cairo_stroke(cr);
      }
      set_color(cr, Color{0.1, 0.1, 0.1, 1});
      text(cr, kLeft + pw - 134, ly, s.label, 11, Anchor::left);
      ly += 15;
    }
  }
  set_color(cr, Color{0.1, 0.1, 0.1, 1});
  text(cr, kLeft + pw / 2, height - 10, f.x_label, 12, Anchor::centre);
}

}  // namespace

void write_chart(const FigureSpec& f, const std::string& png_path, const std::string& svg_path) {
  const int height = static_cast<int>(36 + f.panels.size() * static_cast<std::size_t>(f.panel_height_px) + 44);
  cairo_surface_t* img = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, f.width_px, height);
  cairo_t* cr = cairo_create(img);
  draw(cr, f, height);
  cairo_destroy(cr);
  const cairo_status_t st = cairo_surface_write_to_png(img, png_path.c_str());
  cairo_surface_destroy(img);
  if (st != CAIRO_STATUS_SUCCESS) throw Error(png_path + ": cannot write PNG: " + cairo_status_to_string(st));
  if (!svg_path.empty()) {
    cairo_surface_t* svg = cairo_svg_surface_create(svg_path.c_str(), f.width_px, height);
    cairo_t* c2 = cairo_create(svg);
    draw(c2, f, height);
    cairo_destroy(c2);
    cairo_surface_finish(svg);
    const cairo_status_t s2 = cairo_surface_status(svg);
    cairo_surface_destroy(svg);
    if (s2 != CAIRO_STATUS_SUCCESS) throw Error(svg_path + ": cannot write SVG: " + cairo_status_to_string(s2));
  }
}

}  // namespace ctp::viz
