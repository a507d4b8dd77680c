#pragma once
/// The paper's Fig. 1 (a) to (c) for one intersection: lanes, stop lines, the critical zone, the
/// CTPs, the candidate paths, the baseline path and the routes of the other vehicles.

#include <string>
#include <vector>

#include "ctp/intersection/conflict.h"
#include "ctp/intersection/intersection.h"
#include "ctp/intersection/turn.h"
#include "ctp/viz/canvas.h"

namespace ctp::figures {

struct PathsFigureOptions {
  int width_px = 1100;
  bool show_routes = true;
  bool show_conflicts = true;  ///< conflict regions of the candidates with the opposite approach's routes
  double view_margin_m = 6.0;  ///< shown around the critical zone and the stop lines
};

/// A route of another vehicle as drawn: coloured by intention; conflict regions of the candidates
/// are drawn with the routes marked `opposite` (the approach the ego turns across).
struct FigureRoute {
  const geometry::Path* path = nullptr;
  intersection::Intention intention = intersection::Intention::straight;
  bool opposite = false;
};

/// Draws onto a new canvas; the caller writes it as PNG and/or SVG.
std::unique_ptr<viz::Canvas> draw_paths_figure(const intersection::Intersection& x, const intersection::TurnPaths& paths,
                                               const std::vector<intersection::Route>& routes, const PathsFigureOptions& opt = {});

/// Everything but the roads: the critical zone, the routes, the conflict regions, the baseline and
/// candidate paths, the CTPs, the points A to E, the goal, the legend and `caption` (bottom right).
/// Shared by the parametric figure and the map figure (map_figure.h).
void draw_turn_overlay(viz::Canvas& c, const intersection::TurnPaths& paths, const std::vector<FigureRoute>& routes,
                       double conflict_distance_m, const PathsFigureOptions& opt, const std::string& caption);

/// Samples a path (including a straight run-in of `before_m` before s = 0) as a polyline.
std::vector<geometry::Vec2> polyline_of(const geometry::Path& p, double spacing_m = 0.25, double before_m = 0.0);

}  // namespace ctp::figures
