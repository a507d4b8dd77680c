#pragma once
/// The paper's CTP validation on recorded traffic (Section II.A.2, Fig. 3): left turns per
/// movement, their turn onsets, each onset's distance along the approach from the start of the
/// turn and its ratio to the movement's critical-zone size L, k-means clusters of the onsets with
/// the fit of every k, bootstrap intervals of the centres and a test of even spacing.
///
/// This layer does not know how L is measured: the caller passes each movement's frame (A, the
/// approach heading and L), which movement_frame() (ctp_analysis.h) takes from the map's turn and
/// its intersection::critical_zone.

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "ctp/common/enum_names.h"
#include "ctp/geometry/vec2.h"
#include "ctp/interaction/kmeans.h"
#include "ctp/interaction/onset.h"
#include "ctp/interaction/passage.h"
#include "ctp/interaction/tracks.h"
#include "ctp/maps/junctions.h"
#include "ctp/maps/lanelet_map.h"

namespace ctp::interaction {

/// What k-means clusters: the onsets' map positions (as the paper does) or their ratios.
enum class ClusterFeature { kPosition, kRatio };
inline constexpr NamedValue<ClusterFeature> kClusterFeatureNames[] = {{ClusterFeature::kPosition, "position"},
                                                                      {ClusterFeature::kRatio, "ratio"}};
constexpr std::span<const NamedValue<ClusterFeature>> enum_names(ClusterFeature) { return kClusterFeatureNames; }

/// Bounds of the clustering's work (docs/interaction.md, "Limits"), checked before any file is read.
inline constexpr int kMaxRestarts = 1000;
inline constexpr int kMaxBootstrapSamples = 100000;

/// Parameters of the analysis. Defaults and reasons: docs/interaction.md.
struct AnalysisParams {
  maps::JunctionParams junction;   ///< `intersection` in clusters.json and the docs
  OnsetParams onset;
  ClusterFeature feature = ClusterFeature::kPosition;
  int k = 3;                       ///< clusters reported as critical ratios (the paper's three CTPs)
  int k_max = 6;                   ///< the fit is reported for every k from 1 to k_max
  std::uint64_t seed = 20240601;   ///< seeds k-means++ and the bootstrap
  int restarts = 10;               ///< k-means++ seedings per fit (the lowest inertia wins)
  int bootstrap_samples = 1000;    ///< resamples of the onsets for the intervals
  double confidence = 0.95;        ///< level of the bootstrap percentile intervals
  double evenness_tolerance = 0.25;  ///< spacing is even when every gap is within this fraction of the mean gap
  int min_onsets = 10;             ///< movements with fewer onsets are listed but not clustered
  /// Throws InvalidInputError naming the field.
  void validate() const;
};

/// A movement's frame for the ratios: A, the approach direction and the critical-zone size L.
struct MovementFrame {
  geometry::Vec2 A;
  double heading_rad = 0.0;
  double L_m = 0.0;
};

/// One left turn of one track through one junction.
struct LeftTurn {
  std::size_t track = 0;        ///< index into the analysed tracks
  int junction = 0;             ///< maps::Junction::index
  maps::Movement movement;
  TrackPassage passage;
  std::optional<Onset> onset;   ///< nullopt: the yaw signal never reached the threshold
};

/// Every left turn of every track through every junction, with its onset.
std::vector<LeftTurn> find_left_turns(const std::vector<maps::Junction>& junctions, const std::vector<Track>& tracks,
                                      const AnalysisParams& params);

/// Movement counts of all kinds (for the report), keyed by movement name.
struct MovementCount {
  std::string name;
  maps::TurnKind kind = maps::TurnKind::kStraight;
  int tracks = 0;
};
std::vector<MovementCount> count_movements(const std::vector<maps::Junction>& junctions,
                                           const std::vector<Track>& tracks, const maps::JunctionParams& params);

/// A turn onset measured in its movement's frame.
struct TurnPoint {
  std::string file;
  std::int64_t track_id = 0;
  std::string movement;
  geometry::Vec2 onset;
  double distance_m = 0.0;    ///< (onset - A) . unit(heading)
  double ratio = 0.0;         ///< distance / L
  double time_s = 0.0;        ///< onset time from the track's first sample
  double peak_yaw_rate_radps = 0.0;
  int cluster = -1;           ///< 0-based, ordered by ratio; -1 if the movement was not clustered
};
TurnPoint measure_turn_point(const Track& track, const LeftTurn& turn, const MovementFrame& frame);

struct ClusterStat {
  double centre_ratio = 0.0;
  double centre_distance_m = 0.0;
  geometry::Vec2 centre_position;
  int size = 0;
  double spread_ratio = 0.0;   ///< standard deviation of the members' ratios
  double spread_m = 0.0;       ///< standard deviation of the members' distances
  double ci_low = 0.0;         ///< bootstrap percentile interval of the centre ratio
  double ci_high = 0.0;
};

struct FitForK {
  int k = 0;
  double inertia = 0.0;
  std::optional<double> silhouette;   ///< undefined for k = 1
};

/// Whether the centres are evenly spaced: the bootstrap interval of the gaps' relative deviation
/// lies within the tolerance (even), above it (uneven), or straddles it (inconclusive).
enum class SpacingVerdict { kEven, kUneven, kInconclusive };
inline constexpr NamedValue<SpacingVerdict> kSpacingVerdictNames[] = {{SpacingVerdict::kEven, "even"},
                                                                      {SpacingVerdict::kUneven, "uneven"},
                                                                      {SpacingVerdict::kInconclusive, "inconclusive"}};
constexpr std::span<const NamedValue<SpacingVerdict>> enum_names(SpacingVerdict) { return kSpacingVerdictNames; }

/// Evenness of the centres' spacing (the paper's "isometric sequential pattern"), k >= 3.
struct Spacing {
  std::vector<double> gaps;                ///< differences of consecutive centre ratios
  double relative_deviation = 0.0;         ///< max |gap - mean gap| / mean gap
  double ci_low = 0.0, ci_high = 0.0;      ///< its bootstrap interval
  SpacingVerdict verdict = SpacingVerdict::kInconclusive;
};

/// The result for one movement.
struct MovementResult {
  std::string name;
  int junction = 0;               ///< maps::Junction::index
  MovementFrame frame;
  int left_turns = 0;             ///< tracks that made this movement
  int onsets = 0;                 ///< of which an onset was found
  bool clustered = false;
  std::vector<ClusterStat> clusters;
  std::vector<FitForK> fits;
  int best_k = 0;                 ///< the k of 2..k_max with the highest silhouette (0 if not clustered)
  std::optional<Spacing> spacing;
  std::string summary;            ///< what the data shows, in words
};

/// Clusters the movement's turn points (sets their `cluster`) and reports the result.
MovementResult analyze_movement(const std::string& name, int junction, const MovementFrame& frame, int left_turns,
                                std::vector<TurnPoint>& points, const AnalysisParams& params);

/// Recorded positions inside some lanelet.
struct LaneletCoverage {
  std::size_t positions = 0;
  std::size_t inside = 0;
  double fraction() const { return positions == 0 ? 0.0 : static_cast<double>(inside) / static_cast<double>(positions); }
};
LaneletCoverage lanelet_coverage(const maps::LaneletMap& map, const std::vector<Track>& tracks);

}  // namespace ctp::interaction
