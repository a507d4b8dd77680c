#pragma once
/// One closed-loop episode: the planner decides every step_s, the world integrates in between,
/// until the goal, a collision or the time limit. Records every step and the episode's metrics.

#include <optional>
#include <string>
#include <vector>

#include "ctp/leftturn/planner.h"
#include "ctp/sim/agent.h"
#include "ctp/sim/world.h"

namespace ctp::sim {

/// A whole scenario: what `ctp simulate` reads from a scenario file.
struct Scenario {
  std::string name = "scenario";
  ix::IntersectionSpec intersection{};
  EgoStart ego{};
  std::vector<OncomingSpec> oncoming;
  lt::PlannerParams planner{};
  pomdp::Budget budget{0, 100.0};  ///< per decision
  WorldParams world{};
  std::uint64_t seed = 1;          ///< seeds the planner and the world's behaviours
};

struct VehicleRecord {
  int id = 0;
  bool present = false;
  double x_m = 0.0, y_m = 0.0, v_mps = 0.0;
  ix::Intention intention = ix::Intention::straight;
  std::array<double, lt::kIntentions> belief{};  ///< the planner's, when it has seen the vehicle
};

struct StepRecord {
  double t_s = 0.0;
  double ego_x_m = 0.0, ego_y_m = 0.0, ego_s_m = 0.0, ego_v_mps = 0.0;
  double accel_mps2 = 0.0;
  bool turn = false;
  int path = -1;
  double march_ratio = 0.0;  ///< s / path length (the paper's marching ratio; negative before the stop line)
  double planning_ms = 0.0;
  std::uint64_t iterations = 0;
  bool fallback = false;
  bool shielded = false;
  double safe_share = 1.0;         ///< below 1: no action was safe for every plausible intention
  double search_accel_mps2 = 0.0;  ///< the search's own recommendation (rule-based agents: the action)
  bool search_turn = false;
  std::vector<VehicleRecord> vehicles;
};

struct EpisodeResult {
  Outcome outcome = Outcome::running;
  std::optional<double> time_to_pass_s;  ///< when the ego left the intersection (passed E)
  double duration_s = 0.0;
  double min_distance_m = 0.0;           ///< smallest footprint clearance
  double min_ttc_s = 0.0;
  bool too_close = false;                ///< came closer than the safe distance
  int path = -1;
  std::string path_name;
  double hardest_braking_mps2 = 0.0;     ///< most negative commanded acceleration (as a positive number)
  double max_jerk_mps3 = 0.0;            ///< largest change of commanded acceleration per second
  double max_lateral_accel_mps2 = 0.0;
  double planning_mean_ms = 0.0;
  double planning_p99_ms = 0.0;
  double planning_max_ms = 0.0;
  int fallbacks = 0;
  std::vector<StepRecord> steps;
};

/// Runs one episode with the scenario's POMDP planner. Throws InvalidInputError/GeometryError for
/// impossible scenarios.
EpisodeResult run_episode(const Scenario& scenario);
/// Runs one episode with any agent (its decisions every scenario.planner.model.step_s).
EpisodeResult run_episode(const Scenario& scenario, Agent& agent);

}  // namespace ctp::sim
