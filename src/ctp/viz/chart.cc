#include "ctp/viz/chart.h"

#include <cairo-svg.h>
#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "ctp/common/error.h"
#include "ctp/common/safe_file.h"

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

constexpr double kLeft = 70, kRight = 20, kTop = 36, kGap = 30;

struct Range {
  double lo = 1e300, hi = -1e300;
  void include(const std::vector<double>& values) {
    for (double v : values) {
      if (std::isfinite(v)) {
        lo = std::min(lo, v);
        hi = std::max(hi, v);
      }
    }
  }
};

/// The x range every panel shares: the data's, unless the figure fixes an end.
Range x_range(const FigureSpec& f) {
  Range r;
  for (const Panel& p : f.panels) {
    for (const Series& s : p.series) r.include(s.x);
  }
  if (f.x_min) r.lo = *f.x_min;
  if (f.x_max) r.hi = *f.x_max;
  if (!(r.hi > r.lo)) r = {0, 1};
  return r;
}

/// A panel's y range: the data's with a 5 % margin at each end the panel does not fix.
Range y_range(const Panel& p) {
  Range r;
  for (const Series& s : p.series) r.include(s.y);
  if (p.y_min) r.lo = *p.y_min;
  if (p.y_max) r.hi = *p.y_max;
  if (!(r.hi > r.lo)) {
    r.lo -= 1;
    r.hi += 1;
  } else if (!p.y_min || !p.y_max) {
    const double pad = 0.05 * (r.hi - r.lo);
    if (!p.y_min) r.lo -= pad;
    if (!p.y_max) r.hi += pad;
  }
  return r;
}

/// Where a panel is drawn (pixels) and the data ranges it shows.
struct PanelFrame {
  double top = 0, pw = 0, ph = 0;
  Range x, y;
  double left = kLeft;  ///< the plot area's left edge (columns side by side)
  double X(double v) const { return left + (v - x.lo) / (x.hi - x.lo) * pw; }
  double Y(double v) const { return top + ph - (v - y.lo) / (y.hi - y.lo) * ph; }
};

/// Grid lines with their tick labels (x labels under the bottom panel only), the frame and the
/// y label.
void draw_axes(cairo_t* cr, const PanelFrame& fr, const Panel& p, bool bottom) {
  cairo_set_line_width(cr, 1.0);
  cairo_set_dash(cr, nullptr, 0, 0);
  for (double t : nice_ticks(fr.y.lo, fr.y.hi, 5)) {
    cairo_set_source_rgba(cr, 0.88, 0.88, 0.88, 1);
    cairo_move_to(cr, fr.left, fr.Y(t));
    cairo_line_to(cr, fr.left + fr.pw, fr.Y(t));
    cairo_stroke(cr);
    set_color(cr, Color{0.2, 0.2, 0.2, 1});
    text(cr, fr.left - 6, fr.Y(t) + 4, label_of(t), 11, Anchor::right);
  }
  for (double t : nice_ticks(fr.x.lo, fr.x.hi, 10)) {
    cairo_set_source_rgba(cr, 0.92, 0.92, 0.92, 1);
    cairo_move_to(cr, fr.X(t), fr.top);
    cairo_line_to(cr, fr.X(t), fr.top + fr.ph);
    cairo_stroke(cr);
    if (bottom) {
      set_color(cr, Color{0.2, 0.2, 0.2, 1});
      text(cr, fr.X(t), fr.top + fr.ph + 16, label_of(t), 11, Anchor::centre);
    }
  }
  cairo_set_source_rgb(cr, 0.3, 0.3, 0.3);
  cairo_rectangle(cr, fr.left, fr.top, fr.pw, fr.ph);
  cairo_stroke(cr);
  set_color(cr, Color{0.1, 0.1, 0.1, 1});
  text(cr, fr.left - kLeft + 18, fr.top + fr.ph / 2, p.y_label, 12, Anchor::centre, false, true);
}

void draw_vlines(cairo_t* cr, const PanelFrame& fr, const Panel& p) {
  for (const auto& [x, label] : p.vlines) {
    cairo_set_source_rgba(cr, 0.2, 0.3, 0.8, 0.8);
    const double dash[] = {5.0, 4.0};
    cairo_set_dash(cr, dash, 2, 0);
    cairo_move_to(cr, fr.X(x), fr.top);
    cairo_line_to(cr, fr.X(x), fr.top + fr.ph);
    cairo_stroke(cr);
    cairo_set_dash(cr, nullptr, 0, 0);
    text(cr, fr.X(x) + 3, fr.top + 12, label, 10, Anchor::left);
  }
}

/// Dots, or a line (a staircase with `steps`) broken where y is not finite.
void draw_series(cairo_t* cr, const PanelFrame& fr, const Series& s) {
  const std::size_t n = std::min(s.x.size(), s.y.size());
  if (s.markers) {
    for (std::size_t i = 0; i < n; ++i) {
      if (!std::isfinite(s.y[i])) continue;
      set_color(cr, i < s.marker_colors.size() ? s.marker_colors[i] : s.stroke.color);
      cairo_arc(cr, fr.X(s.x[i]), fr.Y(s.y[i]), std::max(2.0, s.stroke.width_px), 0, 2 * std::numbers::pi);
      cairo_fill(cr);
    }
    return;
  }
  set_color(cr, s.stroke.color);
  cairo_set_line_width(cr, s.stroke.width_px);
  cairo_set_dash(cr, s.stroke.dash_px.empty() ? nullptr : s.stroke.dash_px.data(),
                 static_cast<int>(s.stroke.dash_px.size()), 0);
  bool pen = false;
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(s.y[i])) {
      pen = false;
      continue;
    }
    if (!pen) {
      cairo_move_to(cr, fr.X(s.x[i]), fr.Y(s.y[i]));
      pen = true;
    } else {
      if (s.steps) cairo_line_to(cr, fr.X(s.x[i]), fr.Y(s.y[i - 1]));
      cairo_line_to(cr, fr.X(s.x[i]), fr.Y(s.y[i]));
    }
  }
  cairo_stroke(cr);
  cairo_set_dash(cr, nullptr, 0, 0);
}

/// The labelled series, top right of the panel.
void draw_legend(cairo_t* cr, const PanelFrame& fr, const Panel& p) {
  double ly = fr.top + 14;
  for (const Series& s : p.series) {
    if (s.label.empty()) continue;
    set_color(cr, s.stroke.color);
    if (s.markers) {
      cairo_arc(cr, fr.left + fr.pw - 150, ly - 4, 3.5, 0, 2 * std::numbers::pi);
      cairo_fill(cr);
    } else {
      cairo_set_line_width(cr, std::max(2.0, s.stroke.width_px));
      cairo_move_to(cr, fr.left + fr.pw - 162, ly - 4);
      cairo_line_to(cr, fr.left + fr.pw - 140, ly - 4);
      cairo_stroke(cr);
    }
    set_color(cr, Color{0.1, 0.1, 0.1, 1});
    text(cr, fr.left + fr.pw - 134, ly, s.label, 11, Anchor::left);
    ly += 15;
  }
}

void draw_panel(cairo_t* cr, const PanelFrame& fr, const Panel& p, bool bottom) {
  draw_axes(cr, fr, p, bottom);
  cairo_save(cr);  // the data, clipped to the panel
  cairo_rectangle(cr, fr.left, fr.top, fr.pw, fr.ph);
  cairo_clip(cr);
  draw_vlines(cr, fr, p);
  for (const Series& s : p.series) draw_series(cr, fr, s);
  cairo_restore(cr);
  draw_legend(cr, fr, p);
}

int rows_of(const FigureSpec& f, int columns) {
  const auto cols = static_cast<std::size_t>(std::max(1, columns));
  return static_cast<int>((f.panels.size() + cols - 1) / cols);
}

void draw(cairo_t* cr, const FigureSpec& f, int height, int columns) {
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  const auto cols = static_cast<std::size_t>(std::max(1, columns));
  const double cell_w = static_cast<double>(f.width_px) / static_cast<double>(cols);
  const double pw = cell_w - kLeft - kRight;
  const double ph = f.panel_height_px - kGap;
  set_color(cr, Color{0.1, 0.1, 0.1, 1});
  text(cr, f.width_px / 2.0, 22, f.title, 15, Anchor::centre, true);
  const Range x = x_range(f);
  for (std::size_t pi = 0; pi < f.panels.size(); ++pi) {
    const double row = static_cast<double>(pi / cols), col = static_cast<double>(pi % cols);
    const PanelFrame fr{kTop + row * f.panel_height_px, pw, ph, x, y_range(f.panels[pi]), col * cell_w + kLeft};
    draw_panel(cr, fr, f.panels[pi], pi + cols >= f.panels.size());
  }
  set_color(cr, Color{0.1, 0.1, 0.1, 1});
  text(cr, f.width_px / 2.0, height - 10, f.x_label, 12, Anchor::centre);
}

/// cairo's stream callback: the image's bytes collected in memory, then written crash-safe.
cairo_status_t append_bytes(void* out, const unsigned char* data, unsigned int length) {
  static_cast<std::string*>(out)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}

}  // namespace

void write_chart(const FigureSpec& f, const std::string& png_path, const std::string& svg_path, int columns) {
  const int height = 36 + rows_of(f, columns) * f.panel_height_px + 44;
  cairo_surface_t* img = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, f.width_px, height);
  cairo_t* cr = cairo_create(img);
  draw(cr, f, height, columns);
  cairo_destroy(cr);
  std::string bytes;
  const cairo_status_t st = cairo_surface_write_to_png_stream(img, append_bytes, &bytes);
  cairo_surface_destroy(img);
  if (st != CAIRO_STATUS_SUCCESS) throw Error(png_path + ": cannot write PNG: " + cairo_status_to_string(st));
  write_file_atomic(png_path, bytes);
  if (!svg_path.empty()) {
    bytes.clear();
    cairo_surface_t* svg = cairo_svg_surface_create_for_stream(append_bytes, &bytes, f.width_px, height);
    cairo_t* c2 = cairo_create(svg);
    draw(c2, f, height, columns);
    cairo_destroy(c2);
    cairo_surface_finish(svg);
    const cairo_status_t s2 = cairo_surface_status(svg);
    cairo_surface_destroy(svg);
    if (s2 != CAIRO_STATUS_SUCCESS) throw Error(svg_path + ": cannot write SVG: " + cairo_status_to_string(s2));
    write_file_atomic(svg_path, bytes);
  }
}

}  // namespace ctp::viz
