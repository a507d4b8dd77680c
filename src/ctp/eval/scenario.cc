#include "ctp/eval/scenario.h"

#include "ctp/common/params_json.h"
#include "ctp/leftturn/agent.h"

namespace ctp::eval {

leftturn::PlannerParams planner_params(const Scenario& s) {
  leftturn::PlannerParams p = s.planner;
  p.seed = s.seed;
  p.ego_size = s.ego.size;
  return p;
}

sim::EgoControl ego_control(const leftturn::PlannerParams& p) { return {p.paths, leftturn::ego_limits(p.model), p.model.step_s}; }

sim::EpisodeResult run_scenario(const Scenario& s) {
  leftturn::PomdpAgent agent(intersection::Intersection{s.intersection}, planner_params(s), s.budget);
  return run_scenario(s, agent);
}

sim::EpisodeResult run_scenario(const Scenario& s, scene::Agent& agent) {
  return sim::run_episode(s, agent, ego_control(s.planner));
}

namespace {

nlohmann::json site_json(const Scenario& s, const intersection::Intersection& x, const intersection::SiteGeometry& site) {
  using nlohmann::json;
  json arms = json::object();
  for (intersection::Arm a : intersection::kArms) {
    if (site.arm_names[static_cast<int>(a)].empty()) continue;
    json routes = json::array();
    for (intersection::Intention it : intersection::kIntentions) {
      if (x.has_route(a, it)) routes.push_back(std::string(intersection::to_string(it)));
    }
    arms[std::string(intersection::to_string(a))] = {{"approach", site.arm_names[static_cast<int>(a)]}, {"routes", routes}};
  }
  json j = {{"name", s.intersection.name},
            {"map", site.file},
            {"movement", site.movement},
            {"arms", arms},
            {"notes", site.notes},
            {"ego_approach", std::string(intersection::to_string(s.intersection.ego_approach))}};
  j.update(params::params_json(s.intersection.paths));
  return j;
}

nlohmann::json parametric_json(const Scenario& s, const intersection::Intersection& x) {
  using nlohmann::json;
  json arms = json::object();
  for (intersection::Arm a : intersection::kArms) {
    const auto& arm = s.intersection.arm(a);
    arms[std::string(intersection::to_string(a))] = {{"lanes_in", arm.lanes_in}, {"lanes_out", arm.lanes_out},
                                           {"lane_width_m", arm.lane_width_m}, {"stop_line_m", x.stop_line_m(a)}};
  }
  json j = {{"name", s.intersection.name},
            {"traffic", std::string(intersection::to_string(s.intersection.traffic))},
            {"arms", arms},
            {"ego_approach", std::string(intersection::to_string(s.intersection.ego_approach))},
            {"ego_lane", s.intersection.ego_lane},
            {"ego_target_lane", s.intersection.ego_target_lane}};
  j.update(params::params_json(s.intersection.paths));
  return j;
}

}  // namespace

nlohmann::json to_json(const Scenario& s) {
  using nlohmann::json;
  const intersection::Intersection x{s.intersection};
  json j;
  j["name"] = s.name;
  j["intersection"] = x.site() != nullptr ? site_json(s, x, *x.site()) : parametric_json(s, x);
  j["ego"] = params::params_json(s.ego);
  j["oncoming"] = json::array();
  for (const auto& o : s.oncoming) {
    json v = params::params_json(o);
    v["approach"] = std::string(intersection::to_string(o.approach));
    if (!o.change_at_s) {
      v.erase("change_at_s");
      v.erase("change_to");
    }
    j["oncoming"].push_back(v);
  }
  j["planner"] = params::params_json(s.planner);
  j["planner"]["budget"] = params::params_json(s.budget);
  j["run"] = params::params_json(s.world);
  j["run"]["seed"] = s.seed;
  return j;
}

}  // namespace ctp::eval
