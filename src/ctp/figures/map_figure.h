#pragma once
/// Drawing a Lanelet2 map: its lanes (lanelet polygons, bound lines by type, stop lines), and the
/// paper's Fig. 1 for a left-turn movement of the map (`ctp paths --map`), overlaid with the same
/// code as the parametric intersections (draw_turn_overlay).

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "ctp/figures/paths_figure.h"
#include "ctp/maps/junctions.h"
#include "ctp/maps/lanelet_map.h"
#include "ctp/viz/canvas.h"

namespace ctp::figures {

struct LaneletMapStyle {
  std::optional<viz::Color> lanelet_fill;  ///< fill of every lanelet polygon (none: bound lines only)
};

/// Bound lines (curbstones darker, virtual lines dashed), stop lines thick; traffic signs and ways
/// without a type are skipped.
void draw_lanelet_map(viz::Canvas& c, const maps::LaneletMap& map, const LaneletMapStyle& style = {});

/// The area lanelets of the junctions (every lanelet if there are none), not padded.
viz::Bounds junction_bounds(const maps::LaneletMap& map, const std::vector<maps::Junction>& junctions);

/// Fig. 1 for one movement of a map: the lanes of `map` around the critical zone, then the zone,
/// the CTPs, the candidates, the baseline, the oncoming routes and their conflict regions.
/// `caption` names the map and the movement.
std::unique_ptr<viz::Canvas> draw_map_paths_figure(const maps::LaneletMap& map, const intersection::TurnPaths& paths,
                                                   const std::vector<FigureRoute>& routes, double conflict_distance_m,
                                                   const std::string& caption, const PathsFigureOptions& opt = {});

}  // namespace ctp::figures
