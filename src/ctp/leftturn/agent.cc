#include "ctp/leftturn/agent.h"

namespace ctp::leftturn {

PomdpAgent::PomdpAgent(const intersection::Intersection& x, PlannerParams params, pomdp::Budget budget, std::string name)
    : planner_(x, std::move(params)), budget_(budget), name_(std::move(name)) {}

}  // namespace ctp::leftturn
