#pragma once
/// The simulator's one planner interface: anything that turns what the ego perceives into an
/// acceleration and a turn flag. The POMDP planner is one; rule-based baselines are others.

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "ctp/leftturn/planner.h"

namespace ctp::sim {

struct AgentDecision {
  double accel_mps2 = 0.0;
  bool turn = false;
  int path = -1;                 ///< committed path after this decision (-1: none yet)
  bool fallback = false;
  bool shielded = false;         ///< a rule of the planner (the safety shield) replaced the search's action
  double safe_share = 1.0;       ///< below 1: no action was safe for every plausible intention (PlannerDecision)
  double search_accel_mps2 = 0.0;  ///< what the search itself recommended (before the planner's rules)
  bool search_turn = false;
  double planning_ms = 0.0;
  std::uint64_t iterations = 0;
  std::vector<int> vehicle_ids;  ///< order of `beliefs` (empty for agents without beliefs)
  std::vector<std::array<double, lt::kIntentions>> beliefs;
};

class Agent {
 public:
  virtual ~Agent() = default;
  virtual AgentDecision decide(const lt::PlannerInput& input) = 0;
  virtual std::string name() const = 0;
};

/// The POMDP planner (ABT or POMCP, CTP or baseline paths, oracle or not) as an agent.
class PomdpAgent : public Agent {
 public:
  PomdpAgent(const ix::Intersection& x, lt::PlannerParams params, pomdp::Budget budget, std::string name = "pomdp");
  AgentDecision decide(const lt::PlannerInput& input) override;
  std::string name() const override { return name_; }
  const lt::Planner& planner() const { return planner_; }

 private:
  lt::Planner planner_;
  pomdp::Budget budget_;
  std::string name_;
};

}  // namespace ctp::sim
