#pragma once
/// A scenario as `ctp simulate` runs it: the world of an episode (sim::Scenario) and the POMDP
/// planner that drives the ego in it, with its budget per decision.

#include <nlohmann/json.hpp>

#include "ctp/leftturn/planner.h"
#include "ctp/pomdp/search_types.h"
#include "ctp/sim/episode.h"

namespace ctp::eval {

struct Scenario : sim::Scenario {
  leftturn::PlannerParams planner{};
  pomdp::Budget budget{0, 100.0};  ///< per decision
};

/// The planner's parameters as a scenario runs them: its seed and the ego's size from the scenario.
leftturn::PlannerParams planner_params(const Scenario& s);
/// How the ego carries out its planner's decisions: its paths, speed envelope and decision period.
sim::EgoControl ego_control(const leftturn::PlannerParams& p);

/// Runs the scenario with its POMDP planner. Throws InvalidInputError/GeometryError for impossible
/// scenarios.
sim::EpisodeResult run_scenario(const Scenario& s);
/// Runs the scenario's world with any agent, deciding at the scenario's planner's period.
sim::EpisodeResult run_scenario(const Scenario& s, scene::Agent& agent);

/// Every parameter of the scenario, resolved (written beside results).
nlohmann::json to_json(const Scenario& s);

}  // namespace ctp::eval
