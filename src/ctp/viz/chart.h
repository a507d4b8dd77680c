#pragma once
/// Simple line and scatter charts with axes, ticks, labels and a legend, stacked in panels (or a grid of them)
/// that share the x axis, written as PNG (and SVG). For the simulation figures.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "ctp/viz/canvas.h"

namespace ctp::viz {

struct Series {
  std::string label;
  std::vector<double> x, y;
  Stroke stroke{};
  bool markers = false;    ///< dots instead of a line
  bool steps = false;      ///< a staircase (value held until the next x)
  std::vector<Color> marker_colors{};  ///< per point (scatter coloured by a value)
};

struct Panel {
  std::string y_label;
  std::optional<double> y_min, y_max;  ///< unset: fitted to the data
  std::vector<Series> series;
  std::vector<std::pair<double, std::string>> vlines{};  ///< vertical marks (x, label)
};

struct FigureSpec {
  std::string title;
  std::string x_label;
  std::optional<double> x_min, x_max;
  int width_px = 1000;
  int panel_height_px = 260;
  std::vector<Panel> panels;
};

/// Renders the figure; throws ctp::Error when a file cannot be written. `columns` > 1 puts the
/// panels side by side in rows of that many (filled row by row, each `width_px / columns` wide,
/// sharing the x range); 1 stacks them.
void write_chart(const FigureSpec& fig, const std::string& png_path, const std::string& svg_path = "", int columns = 1);

/// "Nice" tick positions covering [lo, hi].
std::vector<double> nice_ticks(double lo, double hi, int target = 6);

}  // namespace ctp::viz
