#pragma once
/// Intention prediction on recorded drivers (`ctp intentions`): every recorded vehicle that comes
/// towards a left-turn movement of the map is observed as the planner observes it in simulation
/// (scene::PerceivedVehicle: position, speed and size, every decision period), its observations are
/// folded into the planner's own intention filter (leftturn::IntentionFilter, on the routes of the
/// movement's map site), and the probability the filter gives the vehicle's true exit (from the
/// log) is recorded against its distance to, and time before, its stop line. Two baselines are
/// scored beside it: the prior (the recorded frequencies of the exits of its approach) and the
/// nearest route (by lateral offset and heading, memoryless). Method and figures:
/// docs/interaction.md, "Intention prediction on recorded drivers".

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "ctp/common/enum_names.h"
#include "ctp/common/params.h"
#include "ctp/interaction/tracks.h"
#include "ctp/intersection/intersection.h"
#include "ctp/leftturn/intention_filter.h"
#include "ctp/maps/junctions.h"
#include "ctp/maps/lanelet_map.h"
#include "ctp/scene/scene.h"

namespace ctp::interaction {

/// Which routes the filter and the nearest-route baseline are given: the map site's, as the
/// planner has them (every route of an arm starts from one entry pose: the straight movement's
/// lane on its stop line), or the routes of the entry lane the vehicle is in where it is first
/// observed: each exit's route from that lane's stop line to the exit lane the map's lanelets
/// connect it to (from the nearest lane that reaches the exit, where that lane does not).
enum class RouteSource { site, lane };
inline constexpr NamedValue<RouteSource> kRouteSourceNames[] = {{RouteSource::site, "site"}, {RouteSource::lane, "lane"}};
constexpr std::span<const NamedValue<RouteSource>> enum_names(RouteSource) { return kRouteSourceNames; }

/// Parameters of the evaluation (the filter's own are leftturn::FilterParams).
struct IntentionEvalParams {
  RouteSource routes = RouteSource::site;  ///< the planner's site routes, or one route per exit from its own lane
  double start_distance_m = 50.0;          ///< observation starts this far before the stop line (or at the first sample, if nearer)
  double observe_step_s = 0.5;             ///< observation period: the planner's decision period (leftturn::ModelParams::step_s)
  double nearest_lateral_sigma_m = 0.5;    ///< the nearest-route baseline's spread of lateral offset (the filter's default)
  double nearest_heading_sigma_rad = 0.2;  ///< its spread of heading difference
  double prior_pseudo_count = 1.0;         ///< added to every possible exit's count in the prior (Laplace)
  /// The filter's prior weights of left, straight and right (renormalised over a vehicle's
  /// possible exits). 1, 1, 1: the planner's uniform prior.
  double filter_prior_left = 1.0;
  double filter_prior_straight = 1.0;
  double filter_prior_right = 1.0;

  template <typename V>
  void describe(V& v) {
    v.field(routes, {.name = "routes", .doc = "the map site's routes (the planner's), or those of the entry lane the vehicle is in"});
    v.field(start_distance_m, {.name = "start_distance_m", .unit = "m", .doc = "observation starts this far before the stop line",
                               .range = params::between(1.0, 500.0)});
    v.field(observe_step_s, {.name = "observe_step_s", .unit = "s", .doc = "observation period (a multiple of the 0.1 s sample period)",
                             .range = params::between(0.1, 5.0)});
    v.field(nearest_lateral_sigma_m, {.name = "nearest_lateral_sigma_m", .unit = "m", .doc = "nearest-route baseline: lateral spread",
                                      .range = params::between(0.01, 10.0)});
    v.field(nearest_heading_sigma_rad, {.name = "nearest_heading_sigma_rad", .unit = "rad", .doc = "nearest-route baseline: heading spread",
                                        .range = params::between(0.01, 3.2)});
    v.field(prior_pseudo_count, {.name = "prior_pseudo_count", .doc = "prior: added to every possible exit's count",
                                 .range = params::between(0.0, 1000.0)});
    v.field(filter_prior_left, {.name = "filter_prior_left", .doc = "the filter's prior weight of a left turn (1, 1, 1: the planner's uniform prior)",
                                .range = params::between(1e-6, 1e6)});
    v.field(filter_prior_straight, {.name = "filter_prior_straight", .doc = "the filter's prior weight of going straight",
                                    .range = params::between(1e-6, 1e6)});
    v.field(filter_prior_right, {.name = "filter_prior_right", .doc = "the filter's prior weight of a right turn",
                                 .range = params::between(1e-6, 1e6)});
  }
  /// Throws FieldError naming the field (prefixed by `where`).
  void validate(const std::string& where = "intentions") const { params::validate(*this, where); }
};

/// The predictors scored: the planner's filter and the two baselines.
enum class Predictor { filter = 0, prior = 1, nearest = 2 };
inline constexpr int kNumPredictors = 3;
inline constexpr NamedValue<Predictor> kPredictorNames[] = {
    {Predictor::filter, "filter"}, {Predictor::prior, "prior"}, {Predictor::nearest, "nearest"}};
constexpr std::span<const NamedValue<Predictor>> enum_names(Predictor) { return kPredictorNames; }

using IntentionProbs = std::array<double, scene::kNumIntentions>;

/// One observation of a vehicle and what each predictor made of it.
struct IntentionSnapshot {
  std::size_t sample = 0;        ///< index into the track's samples
  double distance_m = 0.0;       ///< before its stop line along the approach; past it, minus the distance driven since
  double time_to_line_s = 0.0;   ///< until it crosses its stop line (negative: after)
  double speed_mps = 0.0;
  std::array<IntentionProbs, kNumPredictors> p{};  ///< [Predictor][Intention]
};

/// One recorded vehicle through one approach of a map site.
struct EvaluatedVehicle {
  std::size_t track = 0;         ///< index into the evaluated tracks
  std::string movement;          ///< the ego's left-turn movement whose site it was observed on
  intersection::Arm arm = intersection::Arm::north;  ///< its arm on that site
  std::string passage;           ///< its own recorded movement (e.g. "N>W")
  int truth = 0;                 ///< its true intention (intersection::Intention), from the log
  std::array<bool, scene::kNumIntentions> possible{};
  std::vector<IntentionSnapshot> snapshots;
};

/// The nearest-route baseline: p_k proportional to exp(-(d_k / sigma_d)^2 / 2 - (dpsi_k / sigma_psi)^2 / 2)
/// over the possible routes (d_k the lateral offset from route k, dpsi_k the heading difference at
/// the nearest point), floored at `floor` and renormalised.
IntentionProbs nearest_route_probs(const scene::OtherVehicle& v, geometry::Vec2 xy, double psi_rad,
                                   const IntentionEvalParams& params, double floor);

/// A scene whose routes of one arm are those of one of its entry lanes, with that lane's entry
/// pose (on its stop line, heading into the junction).
struct LaneScene {
  const scene::Scene* scene = nullptr;
  geometry::Pose2 entry;
};

/// Observes the track every params.observe_step_s up to sample `end`, from where it came onto the
/// approach (walking back from sample `entry`, at most params.start_distance_m before the stop
/// line), as the planner does: the first
/// observation adds the vehicle (arm, lane 0, the recorded size) to a copy of `base` and to a fresh
/// filter; each later one updates it. Fills the filter's and the nearest route's probabilities
/// (the prior's is left for the caller). nullopt, with `why`, when the vehicle is first seen past
/// its stop line or never reaches it. With `lanes`, the vehicle is observed on the scene of the
/// lane whose entry line (through its entry pose, along its heading) passes nearest the vehicle
/// where it is first observed, instead of on `base`.
std::optional<std::vector<IntentionSnapshot>> observe_track(const scene::Scene& base, intersection::Arm arm, const Track& track,
                                                            std::size_t entry, std::size_t end,
                                                            const leftturn::FilterParams& filter,
                                                            const IntentionEvalParams& params, std::string* why,
                                                            std::span<const LaneScene> lanes = {});

/// Where the predictors are scored: when a vehicle first reaches `at` metres before its stop line
/// (distance) or `at` seconds before it crosses (time).
enum class CheckpointAxis { distance, time };
inline constexpr NamedValue<CheckpointAxis> kCheckpointAxisNames[] = {{CheckpointAxis::distance, "distance"},
                                                                      {CheckpointAxis::time, "time"}};
constexpr std::span<const NamedValue<CheckpointAxis>> enum_names(CheckpointAxis) { return kCheckpointAxisNames; }
struct Checkpoint {
  CheckpointAxis axis = CheckpointAxis::distance;
  double at = 0.0;   ///< metres before the stop line, or seconds before crossing it
};
/// The checkpoints reported: 40 m before the line to 10 m past it, 8 s to 0 s before crossing it.
std::vector<Checkpoint> default_checkpoints();
/// The snapshot at which the vehicle first reaches the checkpoint, or nullopt if it was first
/// observed already past it (or never reaches it).
std::optional<std::size_t> snapshot_at(const std::vector<IntentionSnapshot>& s, const Checkpoint& c);

/// Credit for the truth being most probable: 1 if it alone is, 1/n if it ties with n - 1 others
/// (the expected accuracy of breaking ties at random), 0 otherwise.
double top_credit(const IntentionProbs& p, const std::array<bool, scene::kNumIntentions>& possible, int truth);

/// A reliability (calibration) bin: every (vehicle, possible intention) whose predicted
/// probability lies in [p_lo, p_hi) ([.., 1] for the last bin).
struct ReliabilityBin {
  double p_lo = 0.0, p_hi = 0.0;
  int count = 0;
  double mean_p = 0.0;       ///< mean predicted probability in the bin
  double frequency = 0.0;    ///< fraction of them that were the true intention
};
struct Outcome {
  IntentionProbs p{};
  std::array<bool, scene::kNumIntentions> possible{};
  int truth = 0;
};
/// `bins` equal bins over [0, 1]; the counts sum to the number of possible intentions over all outcomes.
std::vector<ReliabilityBin> reliability_bins(std::span<const Outcome> outcomes, int bins);
/// Expected calibration error: sum over bins of count / total * |mean_p - frequency|.
double calibration_error(std::span<const ReliabilityBin> bins);

/// One predictor's score at one checkpoint.
struct PredictorScore {
  double accuracy = 0.0;   ///< mean top_credit
  double log_loss = 0.0;   ///< mean -ln p(truth), nats
  double calibration_error = 0.0;   ///< over 10 reliability bins
};
struct CheckpointScore {
  Checkpoint checkpoint;
  int vehicles = 0;
  std::array<PredictorScore, kNumPredictors> score{};
};
/// Scores every predictor at the checkpoint over the vehicles that reach it.
CheckpointScore score_checkpoint(const std::vector<EvaluatedVehicle>& vehicles, const Checkpoint& c);
/// The outcomes of one predictor at one checkpoint (for reliability_bins).
std::vector<Outcome> outcomes_at(const std::vector<EvaluatedVehicle>& vehicles, const Checkpoint& c, Predictor predictor);

/// Which site an approach's vehicles are observed on.
struct ApproachSite {
  int junction = 0;
  std::string approach;    ///< the map's approach name
  std::string movement;    ///< the left-turn movement whose site holds it ("" if none does)
  intersection::Arm arm = intersection::Arm::north;
  bool oncoming = false;   ///< it is the arm opposite that movement's approach
  int vehicles = 0;        ///< evaluated on it
  /// The routes its vehicles were observed on, per entry lane (one with site routes), per
  /// intention (for drawing; nullopt: none).
  std::vector<std::array<std::optional<geometry::Path>, scene::kNumIntentions>> routes;
};

/// The whole evaluation of a recording on its map.
struct IntentionEvaluation {
  std::vector<maps::Junction> junctions;   ///< the map's (for drawing)
  std::vector<ApproachSite> approaches;
  std::vector<EvaluatedVehicle> vehicles;
  std::map<std::string, int> skipped;     ///< reason -> (track, junction) passages left out
  std::vector<std::string> notes;         ///< sites that could not be built, and why
  std::vector<CheckpointScore> scores;    ///< at default_checkpoints()
  std::size_t tracks = 0;
  double seconds = 0.0;                   ///< wall time (not the loading)
};
/// Every vehicle passing through a junction of the map, on an approach that some left-turn
/// movement's site holds (preferably as its oncoming arm; each vehicle is observed once), scored
/// at every checkpoint. Throws InvalidInputError for bad parameters or a map without left turns.
IntentionEvaluation evaluate_intentions(const maps::LaneletMap& map, const std::vector<Track>& tracks,
                                        const leftturn::FilterParams& filter, const IntentionEvalParams& params,
                                        const maps::JunctionParams& junction = {});

/// DIR/intentions.csv: one row per vehicle per checkpoint it reaches.
void write_intentions_csv(const std::string& path, const IntentionEvaluation& e, const std::vector<Track>& tracks);
/// The summary tables (Markdown): the scores per checkpoint, the reliability at the stop line, the
/// approaches and sites, what was left out, the target's verdict and the parameters.
std::string intentions_summary_md(const IntentionEvaluation& e, const leftturn::FilterParams& filter,
                                  const IntentionEvalParams& params, const std::string& map_file);
/// Writes `text` as the whole of `path`, crash-safe (common/safe_file.h: write_file_atomic).
void write_atomically(const std::string& path, const std::string& text);
/// DIR/scores.csv: axis,at,vehicles and per predictor accuracy, log loss and calibration error.
void write_scores_csv(const std::string& path, const IntentionEvaluation& e);

}  // namespace ctp::interaction
