#pragma once
/// The whole CTP analysis of recorded tracks on a Lanelet2 map (`ctp analyze-ctp`): the map's
/// junctions and left-turn movements (ctp_maps), the left turns of the tracks with their onsets,
/// the per-movement clusters (analysis.h), and the files written from them.

#include <cstddef>
#include <string>
#include <vector>

#include "ctp/interaction/analysis.h"
#include "ctp/interaction/tracks.h"
#include "ctp/maps/junctions.h"
#include "ctp/maps/lanelet_map.h"
#include "ctp/maps/map_turns.h"

namespace ctp::interaction {

/// The frame for ratios: A and the approach heading of the spec, L of the zone.
MovementFrame movement_frame(const maps::MapTurn& turn);

/// The whole analysis of recorded tracks on a map.
struct CtpAnalysis {
  std::vector<maps::Junction> junctions;
  std::vector<maps::MapTurn> map_turns;
  LaneletCoverage coverage;
  std::vector<MovementCount> movement_counts;  ///< every movement, every kind
  std::vector<LeftTurn> turns;                 ///< every left turn found
  std::vector<TurnPoint> points;               ///< the onsets, measured in their movement's frame
  std::vector<MovementResult> movements;       ///< per left-turn movement with at least one left turn
  std::size_t tracks = 0;
  double seconds = 0.0;                        ///< wall time of the analysis (not the loading)
};
CtpAnalysis analyze_ctp(const maps::LaneletMap& map, const std::vector<Track>& tracks, const AnalysisParams& params);

/// DIR/turn_points.csv: file,track_id,movement,onset_x_m,onset_y_m,distance_m,ratio,time_s,peak_yaw_rate_radps,cluster
void write_turn_points_csv(const std::string& path, const std::vector<TurnPoint>& points);
/// DIR/clusters.json: inputs, parameters, coverage, movement counts and per movement L, the
/// centres, sizes, spread, intervals, the fit per k, the spacing and the summary.
void write_clusters_json(const std::string& path, const CtpAnalysis& a, const AnalysisParams& params,
                         const std::string& map_file, const std::vector<std::string>& track_inputs);
/// A planner parameter file (YAML `paths:` section, as in the intersection and scenario files)
/// with the movement's learnt ratios. Returns false (and writes nothing) if they are not valid
/// planner ratios (strictly increasing in [0, 1)); `why` says why.
bool write_ratio_params(const std::string& path, const MovementResult& m, std::string* why);

}  // namespace ctp::interaction
