#pragma once
/// The paper's Fig. 1 (a) to (c) for one intersection: lanes, stop lines, the critical zone, the
/// CTPs, the candidate paths, the baseline path and the routes of the other vehicles.

#include <string>
#include <vector>

#include "ctp/intersection/conflict.h"
#include "ctp/intersection/intersection.h"
#include "ctp/viz/canvas.h"

namespace ctp::figures {

struct PathsFigureOptions {
  int width_px = 1100;
  bool show_routes = true;
  bool show_conflicts = true;  ///< conflict regions of the candidates with the opposite approach's routes
  double view_margin_m = 6.0;  ///< shown around the critical zone and the stop lines
};

/// Draws onto a new canvas; the caller writes it as PNG and/or SVG.
std::unique_ptr<viz::Canvas> draw_paths_figure(const ix::Intersection& x, const ix::TurnPaths& paths,
                                               const std::vector<ix::Route>& routes, const PathsFigureOptions& opt = {});

/// Samples a path (including a straight run-in of `before_m` before s = 0) as a polyline.
std::vector<geom::Vec2> polyline_of(const geom::Path& p, double spacing_m = 0.25, double before_m = 0.0);

}  // namespace ctp::figures
