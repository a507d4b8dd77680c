#include "ctp/sim/agent.h"

namespace ctp::sim {

PomdpAgent::PomdpAgent(const ix::Intersection& x, lt::PlannerParams params, pomdp::Budget budget, std::string name)
    : planner_(x, std::move(params)), budget_(budget), name_(std::move(name)) {}

AgentDecision PomdpAgent::decide(const lt::PlannerInput& input) {
  const lt::PlannerDecision d = planner_.step(input, budget_);
  AgentDecision a;
  a.accel_mps2 = d.accel_mps2;
  a.turn = d.turn;
  a.path = d.path;
  a.fallback = d.fallback;
  a.shielded = d.shielded;
  a.safe_share = d.safe_share;
  a.search_accel_mps2 = d.search_accel_mps2;
  a.search_turn = d.search_turn;
  a.planning_ms = d.total_ms;
  a.iterations = d.stats.iterations;
  a.vehicle_ids = d.vehicle_ids;
  a.beliefs = d.beliefs;
  return a;
}

}  // namespace ctp::sim
