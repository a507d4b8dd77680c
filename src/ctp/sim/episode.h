#pragma once
/// One closed-loop episode: an agent decides every decision period, the world integrates in
/// between, until the goal, a collision or the time limit. Records every step and the episode's
/// metrics. The agent may be any planner behind scene::Agent.

#include <optional>
#include <string>
#include <vector>

#include "ctp/scene/agent.h"
#include "ctp/sim/avoidability.h"
#include "ctp/sim/world.h"

namespace ctp::sim {

/// The world of an episode: the intersection, the ego's start, the other vehicles, the world's
/// parameters and the seed of its behaviours' noise.
struct Scenario {
  std::string name = "scenario";
  intersection::IntersectionSpec intersection{};
  EgoStart ego{};
  std::vector<OncomingSpec> oncoming;
  WorldParams world{};
  std::uint64_t seed = 1;          ///< seeds the planner and the world's behaviours
};

/// How the ego carries decisions out: the geometry of its paths, its speed envelope and how often
/// it decides (its planner's).
struct EgoControl {
  scene::PathFamily paths = scene::PathFamily::ctp;
  scene::EgoLimits limits{};
  double decision_step_s = 0.5;
};

struct VehicleRecord {
  int id = 0;
  bool present = false;
  double x_m = 0.0, y_m = 0.0, v_mps = 0.0;
  intersection::Intention intention = intersection::Intention::straight;
  std::array<double, scene::kNumIntentions> belief{};  ///< the agent's, when it has seen the vehicle
};

struct StepRecord {
  double t_s = 0.0;
  double ego_x_m = 0.0, ego_y_m = 0.0, ego_s_m = 0.0, ego_v_mps = 0.0;
  double march_ratio = 0.0;  ///< s / path length (the paper's marching ratio; negative before the stop line)
  scene::Decision decision;  ///< what the agent decided at this step, and why
  std::vector<VehicleRecord> vehicles;
};

/// An episode's measures, as a sweep's episodes.csv carries them.
struct EpisodeMetrics {
  Outcome outcome = Outcome::running;
  std::optional<double> time_to_pass_s;  ///< when the ego left the intersection (passed E)
  double duration_s = 0.0;
  std::optional<double> min_distance_m;  ///< smallest footprint clearance (unset: no other vehicle)
  std::optional<double> min_ttc_s;       ///< smallest time to collision (unset: never on a collision course)
  bool too_close = false;                ///< came closer than the safe distance
  std::string path_name;                 ///< the path taken (ctp1..., baseline; none)
  ComfortReport comfort;                 ///< the ego's motion against nuPlan's comfort bounds
  /// The omniscient check (avoidability.h) of the collision, or else of coming too close; unset
  /// when neither happened.
  std::optional<Avoidability> avoidability;
  int emergency_brakes = 0;              ///< decisions that braked at the physical limit
  /// Per rule of the safety layer (index: scene::Override; none unused), the decisions it changed.
  std::array<int, scene::kNumOverrides> overrides{};
  double planning_mean_ms = 0.0;
  double planning_p99_ms = 0.0;
  std::size_t decisions = 0;
  int fallbacks = 0;
};

struct EpisodeResult {
  EpisodeMetrics metrics;
  int path = -1;                          ///< index of the path taken (-1: none)
  double max_lateral_accel_mps2 = 0.0;
  double planning_max_ms = 0.0;
  std::vector<StepRecord> steps;
  std::vector<MotionSample> trajectory;   ///< the ego's motion every World::kSample_s
};

/// Runs one episode of `scenario` with `agent`, deciding every control.decision_step_s. Throws
/// InvalidInputError/GeometryError for impossible scenarios.
EpisodeResult run_episode(const Scenario& scenario, scene::Agent& agent, const EgoControl& control);

}  // namespace ctp::sim
