#include "ctp/eval/scenario.h"

#include "ctp/common/params_json.h"
#include "ctp/leftturn/agent.h"

namespace ctp::eval {

lt::PlannerParams planner_params(const Scenario& s) {
  lt::PlannerParams p = s.planner;
  p.seed = s.seed;
  p.ego_size = s.ego.size;
  return p;
}

sim::EgoControl ego_control(const lt::PlannerParams& p) { return {p.paths, lt::speed_limits(p.model), p.model.step_s}; }

sim::EpisodeResult run_scenario(const Scenario& s) {
  lt::PomdpAgent agent(ix::Intersection{s.intersection}, planner_params(s), s.budget);
  return run_scenario(s, agent);
}

sim::EpisodeResult run_scenario(const Scenario& s, scene::Agent& agent) {
  return sim::run_episode(s, agent, ego_control(s.planner));
}

namespace {

nlohmann::json site_json(const Scenario& s, const ix::Intersection& x, const ix::SiteGeometry& site) {
  using nlohmann::json;
  json arms = json::object();
  for (ix::Arm a : ix::kArms) {
    if (site.arm_names[static_cast<int>(a)].empty()) continue;
    json routes = json::array();
    for (ix::Intention it : ix::kIntentions) {
      if (x.has_route(a, it)) routes.push_back(std::string(ix::to_string(it)));
    }
    arms[std::string(ix::to_string(a))] = {{"approach", site.arm_names[static_cast<int>(a)]}, {"routes", routes}};
  }
  json j = {{"name", s.intersection.name},
            {"map", site.file},
            {"movement", site.movement},
            {"arms", arms},
            {"notes", site.notes},
            {"ego_approach", std::string(ix::to_string(s.intersection.ego_approach))}};
  j.update(params::params_json(s.intersection.paths));
  return j;
}

nlohmann::json parametric_json(const Scenario& s, const ix::Intersection& x) {
  using nlohmann::json;
  json arms = json::object();
  for (ix::Arm a : ix::kArms) {
    const auto& arm = s.intersection.arm(a);
    arms[std::string(ix::to_string(a))] = {{"lanes_in", arm.lanes_in}, {"lanes_out", arm.lanes_out},
                                           {"lane_width_m", arm.lane_width_m}, {"stop_line_m", x.stop_line_m(a)}};
  }
  json j = {{"name", s.intersection.name},
            {"traffic", std::string(ix::to_string(s.intersection.traffic))},
            {"arms", arms},
            {"ego_approach", std::string(ix::to_string(s.intersection.ego_approach))},
            {"ego_lane", s.intersection.ego_lane},
            {"ego_target_lane", s.intersection.ego_target_lane}};
  j.update(params::params_json(s.intersection.paths));
  return j;
}

}  // namespace

nlohmann::json to_json(const Scenario& s) {
  using nlohmann::json;
  const ix::Intersection x{s.intersection};
  json j;
  j["name"] = s.name;
  j["intersection"] = x.site() != nullptr ? site_json(s, x, *x.site()) : parametric_json(s, x);
  j["ego"] = params::params_json(s.ego);
  j["oncoming"] = json::array();
  for (const auto& o : s.oncoming) {
    json v = params::params_json(o);
    v["approach"] = std::string(ix::to_string(o.approach));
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
