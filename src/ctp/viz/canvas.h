#pragma once
/// A drawing surface in world coordinates (metres, x east, y north) that writes the same picture
/// as PNG and SVG. Drawing is recorded once (a cairo recording surface) and replayed into each
/// output, so the two files always agree.

#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "ctp/geometry/vec2.h"

namespace ctp::viz {

struct Color {
  double r = 0.0, g = 0.0, b = 0.0, a = 1.0;
  /// From 0xRRGGBB.
  static Color hex(unsigned rgb, double alpha = 1.0);
  Color with_alpha(double alpha) const { return {r, g, b, alpha}; }
};

/// A colour map from [0, 1] (viridis-like), for speeds and similar scalars.
Color colormap(double t);
/// The i-th colour of a qualitative palette (tab10).
Color palette(std::size_t i);

struct Stroke {
  Color color{};
  double width_px = 1.5;
  std::vector<double> dash_px{};  ///< empty: solid
};

struct Bounds {
  double min_x = 1e300, min_y = 1e300, max_x = -1e300, max_y = -1e300;
  void include(geometry::Vec2 p);
  void pad(double m);
  bool valid() const { return max_x > min_x && max_y > min_y; }
  double width() const { return max_x - min_x; }
  double height() const { return max_y - min_y; }
};

enum class Anchor { left, centre, right };

class Canvas {
 public:
  /// A canvas of `width_px` showing `world` with a margin; the height follows the aspect ratio.
  Canvas(const Bounds& world, int width_px, double margin_px = 30.0);
  ~Canvas();
  Canvas(const Canvas&) = delete;
  Canvas& operator=(const Canvas&) = delete;

  int width_px() const { return width_px_; }
  int height_px() const { return height_px_; }
  double px_per_m() const { return scale_; }
  /// World to pixel coordinates (y down).
  geometry::Vec2 to_px(geometry::Vec2 world) const;

  void fill_background(Color c);
  void polyline(std::span<const geometry::Vec2> pts, const Stroke& s);
  void polygon(std::span<const geometry::Vec2> pts, std::optional<Color> fill, std::optional<Stroke> outline = std::nullopt);
  void segment(geometry::Vec2 a, geometry::Vec2 b, const Stroke& s);
  void circle(geometry::Vec2 centre, double radius_px, std::optional<Color> fill, std::optional<Stroke> outline = std::nullopt);
  /// Text at a world point, offset in pixels, with a white halo for legibility over drawings.
  void text(geometry::Vec2 at, const std::string& s, double size_px, Color c, Anchor anchor = Anchor::left,
            geometry::Vec2 offset_px = {}, bool halo = true);
  /// A filled rectangle in pixel coordinates (colour bars).
  void fill_rect_px(geometry::Vec2 origin_px, double w_px, double h_px, Color c);
  /// Text at a pixel position (titles, legends).
  void text_px(geometry::Vec2 at_px, const std::string& s, double size_px, Color c, Anchor anchor = Anchor::left,
               bool bold = false);
  /// A legend box in the top-left corner: one row per entry (colour line + label).
  struct LegendEntry {
    std::string label;
    Stroke stroke;
    bool marker = false;
  };
  void legend(const std::vector<LegendEntry>& entries, geometry::Vec2 at_px = {12.0, 12.0});

  /// Throw ctp::Error when the file cannot be written.
  void write_png(const std::string& path) const;
  void write_svg(const std::string& path) const;

 private:
  // Starts a new cairo path through the points (world coordinates).
  void trace(std::span<const geometry::Vec2> pts);
  struct Impl;
  std::unique_ptr<Impl> impl_;
  Bounds world_;
  int width_px_ = 0;
  int height_px_ = 0;
  double scale_ = 1.0;
  double margin_px_ = 0.0;
};

}  // namespace ctp::viz
