#pragma once
/// The POMDP planner (ABT or POMCP, CTP or baseline paths, oracle or not) behind the one planner
/// interface (scene::Agent) that the simulator and the evaluation drive.

#include <string>

#include "ctp/leftturn/planner.h"
#include "ctp/scene/agent.h"

namespace ctp::leftturn {

class PomdpAgent : public scene::Agent {
 public:
  PomdpAgent(const intersection::Intersection& x, PlannerParams params, pomdp::Budget budget, std::string name = "pomdp");
  scene::Decision decide(const scene::Perception& input) override { return planner_.step(input, budget_); }
  std::string name() const override { return name_; }
  const Planner& planner() const { return planner_; }

 private:
  Planner planner_;
  pomdp::Budget budget_;
  std::string name_;
};

}  // namespace ctp::leftturn
