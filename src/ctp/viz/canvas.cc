#include "ctp/viz/canvas.h"

#include <cairo-svg.h>
#include <cairo.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include "ctp/common/error.h"
#include "ctp/common/safe_file.h"

namespace ctp::viz {

struct Canvas::Impl {
  cairo_surface_t* recording = nullptr;
  cairo_t* cr = nullptr;
};

Color Color::hex(unsigned rgb, double alpha) {
  return {((rgb >> 16) & 0xFF) / 255.0, ((rgb >> 8) & 0xFF) / 255.0, (rgb & 0xFF) / 255.0, alpha};
}

Color colormap(double t) {
  // Viridis, sampled at 9 points and interpolated linearly.
  static constexpr std::array<unsigned, 9> kStops{0x440154, 0x472c7a, 0x3b518b, 0x2c718e, 0x21908d,
                                                  0x27ad81, 0x5cc863, 0xaadc32, 0xfde725};
  t = std::clamp(std::isfinite(t) ? t : 0.0, 0.0, 1.0) * (kStops.size() - 1);
  const auto i = std::min(static_cast<std::size_t>(t), kStops.size() - 2);
  const double f = t - static_cast<double>(i);
  const Color a = Color::hex(kStops[i]);
  const Color b = Color::hex(kStops[i + 1]);
  return {a.r + (b.r - a.r) * f, a.g + (b.g - a.g) * f, a.b + (b.b - a.b) * f, 1.0};
}

Color palette(std::size_t i) {
  static constexpr std::array<unsigned, 10> kTab10{0x1f77b4, 0xff7f0e, 0x2ca02c, 0xd62728, 0x9467bd,
                                                   0x8c564b, 0xe377c2, 0x7f7f7f, 0xbcbd22, 0x17becf};
  return Color::hex(kTab10[i % kTab10.size()]);
}

void Bounds::include(geometry::Vec2 p) {
  min_x = std::min(min_x, p.x);
  min_y = std::min(min_y, p.y);
  max_x = std::max(max_x, p.x);
  max_y = std::max(max_y, p.y);
}

void Bounds::pad(double m) {
  min_x -= m;
  min_y -= m;
  max_x += m;
  max_y += m;
}

namespace {
void set_color(cairo_t* cr, Color c) { cairo_set_source_rgba(cr, c.r, c.g, c.b, c.a); }
void set_stroke(cairo_t* cr, const Stroke& s) {
  set_color(cr, s.color);
  cairo_set_line_width(cr, s.width_px);
  cairo_set_dash(cr, s.dash_px.empty() ? nullptr : s.dash_px.data(), static_cast<int>(s.dash_px.size()), 0.0);
}
}  // namespace

Canvas::Canvas(const Bounds& world, int width_px, double margin_px)
    : impl_(std::make_unique<Impl>()), world_(world), margin_px_(margin_px) {
  if (!world.valid()) throw Error("canvas: empty world bounds");
  if (width_px < 50 || width_px > 20000) throw Error("canvas: width_px must be 50 to 20000");
  width_px_ = width_px;
  scale_ = (width_px - 2.0 * margin_px) / world.width();
  height_px_ = static_cast<int>(std::ceil(world.height() * scale_ + 2.0 * margin_px));
  const cairo_rectangle_t extents{0.0, 0.0, static_cast<double>(width_px_), static_cast<double>(height_px_)};
  impl_->recording = cairo_recording_surface_create(CAIRO_CONTENT_COLOR_ALPHA, &extents);
  impl_->cr = cairo_create(impl_->recording);
  cairo_set_line_join(impl_->cr, CAIRO_LINE_JOIN_ROUND);
  cairo_set_line_cap(impl_->cr, CAIRO_LINE_CAP_ROUND);
}

Canvas::~Canvas() {
  if (impl_->cr != nullptr) cairo_destroy(impl_->cr);
  if (impl_->recording != nullptr) cairo_surface_destroy(impl_->recording);
}

geometry::Vec2 Canvas::to_px(geometry::Vec2 w) const {
  return {margin_px_ + (w.x - world_.min_x) * scale_, margin_px_ + (world_.max_y - w.y) * scale_};
}

void Canvas::fill_background(Color c) {
  set_color(impl_->cr, c);
  cairo_paint(impl_->cr);
}

void Canvas::trace(std::span<const geometry::Vec2> pts) {
  cairo_t* cr = impl_->cr;
  cairo_new_path(cr);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const geometry::Vec2 p = to_px(pts[i]);
    if (i == 0) {
      cairo_move_to(cr, p.x, p.y);
    } else {
      cairo_line_to(cr, p.x, p.y);
    }
  }
}

void Canvas::polyline(std::span<const geometry::Vec2> pts, const Stroke& s) {
  if (pts.size() < 2) return;
  cairo_t* cr = impl_->cr;
  trace(pts);
  set_stroke(cr, s);
  cairo_stroke(cr);
}

void Canvas::polygon(std::span<const geometry::Vec2> pts, std::optional<Color> fill, std::optional<Stroke> outline) {
  if (pts.size() < 3) return;
  cairo_t* cr = impl_->cr;
  trace(pts);
  cairo_close_path(cr);
  if (fill) {
    set_color(cr, *fill);
    cairo_fill_preserve(cr);
  }
  if (outline) {
    set_stroke(cr, *outline);
    cairo_stroke_preserve(cr);
  }
  cairo_new_path(cr);
}

void Canvas::segment(geometry::Vec2 a, geometry::Vec2 b, const Stroke& s) {
  const std::array<geometry::Vec2, 2> pts{a, b};
  polyline(pts, s);
}

void Canvas::circle(geometry::Vec2 centre, double radius_px, std::optional<Color> fill, std::optional<Stroke> outline) {
  cairo_t* cr = impl_->cr;
  const geometry::Vec2 p = to_px(centre);
  cairo_new_path(cr);
  cairo_arc(cr, p.x, p.y, radius_px, 0.0, 2.0 * std::numbers::pi);
  if (fill) {
    set_color(cr, *fill);
    cairo_fill_preserve(cr);
  }
  if (outline) {
    set_stroke(cr, *outline);
    cairo_stroke_preserve(cr);
  }
  cairo_new_path(cr);
}

void Canvas::fill_rect_px(geometry::Vec2 o, double w, double h, Color c) {
  cairo_new_path(impl_->cr);
  cairo_rectangle(impl_->cr, o.x, o.y, w, h);
  set_color(impl_->cr, c);
  cairo_fill(impl_->cr);
}

void Canvas::text_px(geometry::Vec2 at, const std::string& s, double size_px, Color c, Anchor anchor, bool bold) {
  cairo_t* cr = impl_->cr;
  cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL, bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size_px);
  cairo_text_extents_t ext;
  cairo_text_extents(cr, s.c_str(), &ext);
  double x = at.x;
  if (anchor == Anchor::centre) x -= ext.x_advance / 2.0;
  if (anchor == Anchor::right) x -= ext.x_advance;
  set_color(cr, c);
  cairo_move_to(cr, x, at.y);
  cairo_show_text(cr, s.c_str());
  cairo_new_path(cr);
}

void Canvas::text(geometry::Vec2 at, const std::string& s, double size_px, Color c, Anchor anchor, geometry::Vec2 offset_px,
                  bool halo) {
  const geometry::Vec2 p = to_px(at) + offset_px;
  if (halo) {
    cairo_t* cr = impl_->cr;
    cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
    cairo_set_font_size(cr, size_px);
    cairo_text_extents_t ext;
    cairo_text_extents(cr, s.c_str(), &ext);
    double x = p.x;
    if (anchor == Anchor::centre) x -= ext.x_advance / 2.0;
    if (anchor == Anchor::right) x -= ext.x_advance;
    cairo_move_to(cr, x, p.y);
    cairo_text_path(cr, s.c_str());
    cairo_set_source_rgba(cr, 1.0, 1.0, 1.0, 0.85);
    cairo_set_line_width(cr, 3.0);
    cairo_set_dash(cr, nullptr, 0, 0.0);
    cairo_stroke(cr);
  }
  text_px(p, s, size_px, c, anchor);
}

void Canvas::legend(const std::vector<LegendEntry>& entries, geometry::Vec2 at) {
  if (entries.empty()) return;
  cairo_t* cr = impl_->cr;
  constexpr double kRow = 18.0;
  constexpr double kSize = 12.0;
  double width = 0.0;
  cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, kSize);
  for (const auto& e : entries) {
    cairo_text_extents_t ext;
    cairo_text_extents(cr, e.label.c_str(), &ext);
    width = std::max(width, ext.x_advance);
  }
  const double h = kRow * static_cast<double>(entries.size()) + 8.0;
  cairo_new_path(cr);
  cairo_rectangle(cr, at.x, at.y, width + 48.0, h);
  cairo_set_source_rgba(cr, 1.0, 1.0, 1.0, 0.9);
  cairo_fill_preserve(cr);
  cairo_set_source_rgba(cr, 0.6, 0.6, 0.6, 1.0);
  cairo_set_line_width(cr, 1.0);
  cairo_set_dash(cr, nullptr, 0, 0.0);
  cairo_stroke(cr);
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const double y = at.y + 4.0 + kRow * (static_cast<double>(i) + 0.5);
    const auto& e = entries[i];
    if (e.marker) {
      cairo_new_path(cr);
      cairo_arc(cr, at.x + 20.0, y, 4.0, 0.0, 2.0 * std::numbers::pi);
      set_color(cr, e.stroke.color);
      cairo_fill(cr);
    } else {
      cairo_new_path(cr);
      cairo_move_to(cr, at.x + 6.0, y);
      cairo_line_to(cr, at.x + 34.0, y);
      set_stroke(cr, e.stroke);
      cairo_stroke(cr);
    }
    text_px({at.x + 40.0, y + 4.0}, e.label, kSize, Color{0.1, 0.1, 0.1, 1.0});
  }
}

namespace {
cairo_status_t replay(cairo_surface_t* target, cairo_surface_t* recording) {
  cairo_t* cr = cairo_create(target);
  cairo_set_source_surface(cr, recording, 0.0, 0.0);
  cairo_paint(cr);
  const cairo_status_t st = cairo_status(cr);
  cairo_destroy(cr);
  return st;
}
}  // namespace

namespace {
/// cairo's stream callback: the image's bytes collected in memory, then written crash-safe.
cairo_status_t append_bytes(void* out, const unsigned char* data, unsigned int length) {
  static_cast<std::string*>(out)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}
}  // namespace

void Canvas::write_png(const std::string& path) const {
  cairo_surface_t* img = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, width_px_, height_px_);
  cairo_status_t st = replay(img, impl_->recording);
  std::string bytes;
  if (st == CAIRO_STATUS_SUCCESS) st = cairo_surface_write_to_png_stream(img, append_bytes, &bytes);
  cairo_surface_destroy(img);
  if (st != CAIRO_STATUS_SUCCESS) throw Error(path + ": cannot write PNG: " + cairo_status_to_string(st));
  write_file_atomic(path, bytes);
}

void Canvas::write_svg(const std::string& path) const {
  std::string bytes;
  cairo_surface_t* svg = cairo_svg_surface_create_for_stream(append_bytes, &bytes, width_px_, height_px_);
  cairo_status_t st = cairo_surface_status(svg);
  if (st == CAIRO_STATUS_SUCCESS) st = replay(svg, impl_->recording);
  cairo_surface_finish(svg);
  if (st == CAIRO_STATUS_SUCCESS) st = cairo_surface_status(svg);
  cairo_surface_destroy(svg);
  if (st != CAIRO_STATUS_SUCCESS) throw Error(path + ": cannot write SVG: " + cairo_status_to_string(st));
  write_file_atomic(path, bytes);
}

}  // namespace ctp::viz
