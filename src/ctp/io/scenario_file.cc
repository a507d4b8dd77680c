#include "ctp/io/scenario_file.h"

#include <cstdlib>
#include <filesystem>

#include "ctp/common/error.h"
#include "ctp/io/intersection_file.h"
#include "ctp/maps/lanelet_map.h"
#include "ctp/maps/map_site.h"

namespace ctp::io {

namespace {

lt::VehicleSize parse_size(const YamlValue& v, lt::VehicleSize size) {
  size.length_m = v.get("length_m", size.length_m);
  size.width_m = v.get("width_m", size.width_m);
  if (!(size.length_m > 1.0 && size.length_m < 20.0)) v.fail("length_m: expected 1 to 20 m");
  if (!(size.width_m > 0.5 && size.width_m < 4.0)) v.fail("width_m: expected 0.5 to 4 m");
  return size;
}

// An arm name, or for a map site also the map's name of the approach (e.g. "N2").
ix::Arm parse_approach(const YamlValue& a, const ix::IntersectionSpec& x) {
  const std::string t = a.as_string();
  if (x.site) {
    for (ix::Arm arm : ix::kArms) {
      if (!x.site->arm_names[static_cast<int>(arm)].empty() && x.site->arm_names[static_cast<int>(arm)] == t) return arm;
    }
  }
  try {
    return ix::parse_arm(t, a.where());
  } catch (const InvalidInputError& e) {
    if (!x.site) throw;
    std::string names;
    for (ix::Arm arm : ix::kArms) {
      const std::string& n = x.site->arm_names[static_cast<int>(arm)];
      if (!n.empty()) names += (names.empty() ? "" : ", ") + n + " (" + std::string(ix::to_string(arm)) + ")";
    }
    throw InvalidInputError(std::string(e.what()) + "; or an approach of the map, named by its direction of travel: " + names);
  }
}

}  // namespace

std::string expand_variables(const std::string& text, const std::string& where) {
  std::string out;
  std::size_t i = 0;
  while (i < text.size()) {
    if (text.compare(i, 2, "${") != 0) {
      out += text[i++];
      continue;
    }
    const std::size_t close = text.find('}', i);
    if (close == std::string::npos) throw InvalidInputError(where + ": '${' without a closing '}' in '" + text + "'");
    const std::string inner = text.substr(i + 2, close - i - 2);
    const std::size_t dash = inner.find(":-");
    const std::string name = inner.substr(0, dash);
    if (name.empty() || name.find_first_not_of("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789_") != std::string::npos) {
      throw InvalidInputError(where + ": '${" + inner + "}': expected ${NAME} or ${NAME:-default}");
    }
    const char* value = std::getenv(name.c_str());
    if (value != nullptr && *value != '\0') {
      out += value;
    } else if (dash != std::string::npos) {
      out += inner.substr(dash + 2);
    } else {
      throw InvalidInputError(where + ": environment variable " + name + " is not set (write ${" + name +
                              ":-default} for a fallback)");
    }
    i = close + 1;
  }
  return out;
}

// intersection: {map: FILE.osm, movement: S>E}: a left-turn movement of a Lanelet2 map.
ix::IntersectionSpec parse_map_intersection(const YamlValue& x, const std::string& base_dir) {
  x.expect_map({"map", "movement", "route_beyond_m"});
  const YamlValue m = x.at("map");
  std::filesystem::path f = expand_variables(m.as_string(), m.where());
  if (f.is_relative()) f = std::filesystem::path(base_dir) / f;
  f = f.lexically_normal();
  if (!std::filesystem::exists(f)) m.fail("map file '" + f.string() + "' does not exist");
  const std::string movement = x.get("movement", "");
  if (x.has("movement") && movement.empty()) x.at("movement").fail("expected a movement such as S>E (omit the field for the map's first)");
  const double beyond_m = x.get("route_beyond_m", 30.0);
  if (!(beyond_m >= 5.0 && beyond_m <= 500.0)) x.fail("route_beyond_m: expected 5 to 500 m");
  maps::MapSite ms;
  try {
    ms = maps::build_map_site(maps::load_lanelet_map(f), movement, {}, beyond_m);
  } catch (const InvalidInputError& e) {
    x.fail(e.what());
  }
  ix::IntersectionSpec spec;
  spec.name = f.filename().string() + " " + ms.movement;
  spec.ego_approach = ms.ego_arm;
  spec.site = ms.site;
  return spec;
}

namespace {


sim::OncomingSpec parse_oncoming(const YamlValue& v, const ix::IntersectionSpec& x) {
  // An empty list item (a stray "-") is more likely a slip than a wish for a default vehicle.
  if (v.is_null()) v.fail("an empty list item; expected a vehicle's fields ({} for every default)");
  v.expect_map({"approach", "lane", "intention", "distance_m", "speed_mps", "behaviour", "style", "appear_s",
                "change_at_s", "change_to", "length_m", "width_m"});
  sim::OncomingSpec o;
  if (auto a = v.find("approach")) o.approach = parse_approach(*a, x);
  o.lane = v.get("lane", o.lane);
  if (auto i = v.find("intention")) o.intention = ix::parse_intention(i->as_string(), i->where());
  o.distance_m = v.get("distance_m", o.distance_m);
  o.speed_mps = v.get("speed_mps", o.speed_mps);
  if (auto b = v.find("behaviour")) o.behaviour = sim::parse_behaviour(b->as_string(), b->where());
  if (auto s = v.find("style")) o.style = sim::parse_style(s->as_string(), s->where());
  o.appear_s = v.get("appear_s", o.appear_s);
  if (auto c = v.find("change_at_s")) o.change_at_s = c->as_double();
  if (auto c = v.find("change_to")) o.change_to = ix::parse_intention(c->as_string(), c->where());
  o.size = parse_size(v, o.size);
  if (!(o.speed_mps >= 0.0 && o.speed_mps <= 25.0)) v.fail("speed_mps = " + std::to_string(o.speed_mps) + ": expected 0 to 25");
  if (!(o.distance_m >= 0.0 && o.distance_m <= 1000.0)) v.fail("distance_m: expected 0 to 1000 (metres before the stop line)");
  if (!(o.appear_s >= 0.0 && o.appear_s <= 3600.0)) v.fail("appear_s: expected 0 to 3600 s");
  // A change of mind needs both its time and its new intention, and must change something.
  if (o.change_at_s.has_value() != v.has("change_to")) {
    v.fail("change_at_s and change_to: give both (a change of mind at a time, to an intention) or neither");
  }
  if (o.change_at_s) {
    if (!(*o.change_at_s >= 0.0 && *o.change_at_s <= 3600.0)) v.at("change_at_s").fail("expected 0 to 3600 s");
    if (o.change_to == o.intention) v.at("change_to").fail("expected an intention other than the vehicle's own");
  }
  return o;
}

template <typename F>
void checked(const YamlValue& v, F&& f) {
  try {
    f();
  } catch (const InvalidInputError& e) {
    throw InvalidInputError(v.file() + ": " + e.what());
  }
}

}  // namespace

lt::PathFamily parse_path_family(const YamlValue& v) {
  const std::string t = v.as_string();
  if (t == "ctp") return lt::PathFamily::ctp;
  if (t == "baseline") return lt::PathFamily::baseline;
  v.fail("'" + t + "'; expected ctp or baseline");
}

lt::SolverKind parse_solver_kind(const YamlValue& v) {
  const std::string t = v.as_string();
  if (t == "abt") return lt::SolverKind::abt;
  if (t == "pomcp") return lt::SolverKind::pomcp;
  v.fail("'" + t + "'; expected abt or pomcp");
}

void parse_planner(const YamlValue& p, sim::Scenario& s, const std::string& base_dir) {
  p.expect_map({"paths", "paths_file", "ratios", "solver", "budget", "reuse_tree", "repair_on_new_vehicle", "accel_hysteresis",
                "safety_shield", "shield_min_prob", "shield_hypotheses", "shield_slowing_mps2", "shield_slowing_floor_mps", "shield_speeding_mps2", "shield_speeding_gain_mps", "oracle", "told_within_m", "commit_tolerance", "commit_min_belief", "model", "filter", "abt", "pomcp"});
  lt::PlannerParams& pp = s.planner;
  if (auto v = p.find("paths")) pp.paths = parse_path_family(*v);
  if (auto f = p.find("paths_file")) {
    std::filesystem::path file = f->as_string();
    if (file.is_relative()) file = std::filesystem::path(base_dir) / file;
    if (!std::filesystem::exists(file)) f->fail("path parameter file '" + file.string() + "' does not exist");
    s.intersection.paths = load_path_params_file(file.string(), s.intersection.paths);
  }
  if (auto r = p.find("ratios")) s.intersection.paths.ratios = r->as_doubles();
  if (auto v = p.find("solver")) pp.solver = parse_solver_kind(*v);
  if (auto b = p.find("budget")) {
    b->expect_map({"iterations", "time_ms"});
    s.budget.iterations = static_cast<std::uint64_t>(b->get("iterations", 0));
    s.budget.time_ms = b->get("time_ms", 0.0);
    if (b->get("iterations", 0) < 0) b->fail("iterations: expected >= 0");
    if (s.budget.iterations == 0 && !(s.budget.time_ms > 0.0)) b->fail("expected iterations > 0 or time_ms > 0");
  }
  pp.reuse_tree = p.get("reuse_tree", pp.reuse_tree);
  pp.repair_on_new_vehicle = p.get("repair_on_new_vehicle", pp.repair_on_new_vehicle);
  pp.accel_hysteresis = p.get("accel_hysteresis", pp.accel_hysteresis);
  if (!(pp.accel_hysteresis >= 0.0)) p.fail("accel_hysteresis: expected >= 0 (reward units)");
  pp.safety_shield = p.get("safety_shield", pp.safety_shield);
  pp.oracle = p.get("oracle", pp.oracle);
  if (p.has("told_within_m")) {
    pp.told_within_m = p.get("told_within_m", 0.0);
    if (!(*pp.told_within_m >= 0.0 && *pp.told_within_m <= 1000.0)) p.fail("told_within_m: expected 0 to 1000 m");
    if (pp.oracle) p.fail("told_within_m: not with oracle: true (an oracle is told every intention already)");
  }
  pp.shield_min_prob = p.get("shield_min_prob", pp.shield_min_prob);
  if (!(pp.shield_min_prob >= 0.0 && pp.shield_min_prob < 1.0)) p.fail("shield_min_prob: expected a probability in [0, 1)");
  pp.shield_hypotheses = p.get("shield_hypotheses", pp.shield_hypotheses);
  if (pp.shield_hypotheses < 0 || pp.shield_hypotheses > 729) p.fail("shield_hypotheses: expected 0 to 729 (joint intention hypotheses)");
  pp.shield_slowing_mps2 = p.get("shield_slowing_mps2", pp.shield_slowing_mps2);
  if (!(pp.shield_slowing_mps2 >= 0.0 && pp.shield_slowing_mps2 <= 10.0)) p.fail("shield_slowing_mps2: expected 0 (off) to 10 m/s^2");
  pp.shield_slowing_floor_mps = p.get("shield_slowing_floor_mps", pp.shield_slowing_floor_mps);
  if (!(pp.shield_slowing_floor_mps >= 0.0 && pp.shield_slowing_floor_mps <= 40.0)) p.fail("shield_slowing_floor_mps: expected 0 to 40 m/s");
  pp.shield_speeding_mps2 = p.get("shield_speeding_mps2", pp.shield_speeding_mps2);
  if (!(pp.shield_speeding_mps2 >= 0.0 && pp.shield_speeding_mps2 <= 10.0)) p.fail("shield_speeding_mps2: expected 0 (off) to 10 m/s^2");
  pp.shield_speeding_gain_mps = p.get("shield_speeding_gain_mps", pp.shield_speeding_gain_mps);
  if (!(pp.shield_speeding_gain_mps >= 0.0 && pp.shield_speeding_gain_mps <= 40.0)) p.fail("shield_speeding_gain_mps: expected 0 to 40 m/s");
  pp.commit_tolerance = p.get("commit_tolerance", pp.commit_tolerance);
  if (!(pp.commit_tolerance >= 0.0)) p.fail("commit_tolerance: expected >= 0 (reward units)");
  pp.commit_min_belief = p.get("commit_min_belief", pp.commit_min_belief);
  if (!(pp.commit_min_belief >= 0.0 && pp.commit_min_belief <= 1.0)) p.fail("commit_min_belief: expected a probability in [0, 1]");
  if (auto m = p.find("model")) {
    m->expect_map({"step_s", "discount", "accelerations_mps2", "v_ref_mps", "max_speed_mps", "lateral_accel_max_mps2",
                   "safe_distance_m", "collision_substeps", "obs_cell_m", "obs_cell_mps", "obs_noise_m", "obs_noise_mps",
                   "heuristic_steps", "stop_margin_m", "reward"});
    lt::ModelParams& mp = pp.model;
    mp.step_s = m->get("step_s", mp.step_s);
    mp.discount = m->get("discount", mp.discount);
    if (auto a = m->find("accelerations_mps2")) mp.accelerations_mps2 = a->as_doubles();
    mp.v_ref_mps = m->get("v_ref_mps", mp.v_ref_mps);
    mp.max_speed_mps = m->get("max_speed_mps", mp.max_speed_mps);
    mp.lateral_accel_max_mps2 = m->get("lateral_accel_max_mps2", mp.lateral_accel_max_mps2);
    mp.safe_distance_m = m->get("safe_distance_m", mp.safe_distance_m);
    mp.collision_substeps = m->get("collision_substeps", mp.collision_substeps);
    mp.obs_cell_m = m->get("obs_cell_m", mp.obs_cell_m);
    mp.obs_cell_mps = m->get("obs_cell_mps", mp.obs_cell_mps);
    mp.obs_noise_m = m->get("obs_noise_m", mp.obs_noise_m);
    mp.obs_noise_mps = m->get("obs_noise_mps", mp.obs_noise_mps);
    mp.heuristic_steps = m->get("heuristic_steps", mp.heuristic_steps);
    mp.stop_margin_m = m->get("stop_margin_m", mp.stop_margin_m);
    if (auto r = m->find("reward")) {
      r->expect_map({"collision", "goal", "speed_weight", "march_y", "march_x", "backwards", "lateral_weight"});
      lt::RewardParams& w = mp.reward;
      w.collision = r->get("collision", w.collision);
      w.goal = r->get("goal", w.goal);
      w.speed_weight = r->get("speed_weight", w.speed_weight);
      w.march_y = r->get("march_y", w.march_y);
      w.march_x = r->get("march_x", w.march_x);
      w.backwards = r->get("backwards", w.backwards);
      w.lateral_weight = r->get("lateral_weight", w.lateral_weight);
    }
    checked(*m, [&] { mp.validate(m->path()); });
  }
  if (auto f = p.find("filter")) {
    f->expect_map({"lateral_sigma_m", "switch_prob", "min_prob"});
    pp.filter.lateral_sigma_m = f->get("lateral_sigma_m", pp.filter.lateral_sigma_m);
    pp.filter.switch_prob = f->get("switch_prob", pp.filter.switch_prob);
    pp.filter.min_prob = f->get("min_prob", pp.filter.min_prob);
    checked(*f, [&] { pp.filter.validate(f->path()); });
  }
  for (const char* which : {"abt", "pomcp"}) {
    if (auto a = p.find(which)) {
      const bool is_abt = std::string(which) == "abt";
      if (is_abt) {
        a->expect_map({"ucb_c", "max_depth", "min_particles", "estimator", "recommendation"});
        if (auto e = a->find("estimator")) {
          const std::string t = e->as_string();
          const auto v = pomdp::parse_value_estimator(t);
          if (!v) e->fail("'" + t + "'; expected mean or max");
          pp.abt.estimator = *v;
        }
        if (auto r = a->find("recommendation")) {
          const std::string t = r->as_string();
          const auto v = pomdp::parse_recommendation(t);
          if (!v) r->fail("'" + t + "'; expected best-mean or most-visited");
          pp.abt.recommendation = *v;
        }
      } else {
        a->expect_map({"ucb_c", "max_depth", "min_particles"});
      }
      double& c = is_abt ? pp.abt.ucb_c : pp.pomcp.ucb_c;
      std::uint32_t& depth = is_abt ? pp.abt.max_depth : pp.pomcp.max_depth;
      std::uint32_t& particles = is_abt ? pp.abt.min_particles : pp.pomcp.min_particles;
      c = a->get("ucb_c", c);
      const int d = a->get("max_depth", static_cast<int>(depth));
      const int n = a->get("min_particles", static_cast<int>(particles));
      if (d < 1 || d > 200) a->fail("max_depth: expected 1 to 200");
      if (n < 1 || n > 100000) a->fail("min_particles: expected 1 to 100000");
      depth = static_cast<std::uint32_t>(d);
      particles = static_cast<std::uint32_t>(n);
    }
  }
}

sim::Scenario parse_scenario(const YamlValue& root, const std::string& base_dir) {
  root.expect_map({"name", "intersection", "ego", "oncoming", "planner", "run"});
  sim::Scenario s;
  s.name = root.get("name", s.name.c_str());
  if (auto x = root.find("intersection")) {
    if (x->is_map() && x->find("map")) {
      s.intersection = parse_map_intersection(*x, base_dir);
    } else if (x->is_map()) {
      s.intersection = parse_intersection(*x);
    } else {
      std::filesystem::path f = x->as_string();
      if (f.is_relative()) f = std::filesystem::path(base_dir) / f;
      if (!std::filesystem::exists(f)) x->fail("intersection file '" + f.string() + "' does not exist");
      s.intersection = load_intersection_file(f.string());
    }
  }
  if (auto e = root.find("ego")) {
    e->expect_map({"distance_m", "speed_mps", "length_m", "width_m"});
    s.ego.distance_m = e->get("distance_m", s.ego.distance_m);
    s.ego.speed_mps = e->get("speed_mps", s.ego.speed_mps);
    s.ego.size = parse_size(*e, s.ego.size);
    if (!(s.ego.distance_m >= 0.0 && s.ego.distance_m <= 1000.0)) e->fail("distance_m: expected 0 to 1000 (metres before the stop line)");
    if (!(s.ego.speed_mps >= 0.0 && s.ego.speed_mps <= 20.0)) e->fail("speed_mps: expected 0 to 20");
  }
  if (auto o = root.find("oncoming")) {
    if (!o->is_sequence() && !o->is_null()) o->fail("expected a list of vehicles");
    if (o->is_sequence()) {
      if (o->size() > static_cast<std::size_t>(lt::kMaxOthers)) o->fail("at most 8 oncoming vehicles");
      for (std::size_t i = 0; i < o->size(); ++i) s.oncoming.push_back(parse_oncoming((*o)[i], s.intersection));
    }
  }
  if (auto p = root.find("planner")) parse_planner(*p, s, base_dir);
  if (auto r = root.find("run")) {
    r->expect_map({"seed", "time_limit_s", "physics_step_s", "safe_distance_m", "car_following"});
    s.seed = r->get_uint64("seed", 1);
    s.world.car_following = r->get("car_following", s.world.car_following);
    s.world.time_limit_s = r->get("time_limit_s", s.world.time_limit_s);
    s.world.physics_step_s = r->get("physics_step_s", s.world.physics_step_s);
    s.world.safe_distance_m = r->get("safe_distance_m", s.world.safe_distance_m);
    checked(*r, [&] { s.world.validate(); });
  }
  checked(root, [&] {
    s.intersection.paths.validate("planner");
    const ix::Intersection x{s.intersection};
    (void)x.ego_paths();
    for (std::size_t i = 0; i < s.oncoming.size(); ++i) {
      const auto& o = s.oncoming[i];
      const std::string f = "oncoming[" + std::to_string(i) + "]";
      if (o.approach == s.intersection.ego_approach) throw InvalidInputError(f + ".approach: that is the ego's own approach");
      try {
        (void)x.route_from(o.approach, o.lane, o.intention);
        if (o.change_at_s) (void)x.route_from(o.approach, o.lane, o.change_to);
      } catch (const InvalidInputError& e) {
        throw InvalidInputError(f + ": " + e.what());
      }
    }
    s.planner.validate();
  });
  return s;
}

sim::Scenario load_scenario_file(const std::string& path) {
  return parse_scenario(YamlValue::load_file(path), std::filesystem::path(path).parent_path().string());
}

nlohmann::json to_json(const sim::Scenario& s) {
  using nlohmann::json;
  const ix::Intersection x{s.intersection};
  json j;
  j["name"] = s.name;
  if (const ix::SiteGeometry* site = x.site()) {
    json arms = json::object();
    for (ix::Arm a : ix::kArms) {
      if (site->arm_names[static_cast<int>(a)].empty()) continue;
      json routes = json::array();
      for (ix::Intention it : ix::kIntentions) {
        if (x.has_route(a, it)) routes.push_back(std::string(ix::to_string(it)));
      }
      arms[std::string(ix::to_string(a))] = {{"approach", site->arm_names[static_cast<int>(a)]}, {"routes", routes}};
    }
    j["intersection"] = {{"name", s.intersection.name},
                         {"map", site->file},
                         {"movement", site->movement},
                         {"arms", arms},
                         {"notes", site->notes},
                         {"ego_approach", std::string(ix::to_string(s.intersection.ego_approach))},
                         {"ratios", s.intersection.paths.ratios},
                         {"min_turn_radius_m", s.intersection.paths.min_turn_radius_m},
                         {"goal_beyond_exit_m", s.intersection.paths.goal_beyond_exit_m},
                         {"conflict_distance_m", s.intersection.paths.conflict_distance_m}};
  } else {
    json arms = json::object();
    for (ix::Arm a : ix::kArms) {
      const auto& arm = s.intersection.arm(a);
      arms[std::string(ix::to_string(a))] = {{"lanes_in", arm.lanes_in}, {"lanes_out", arm.lanes_out},
                                             {"lane_width_m", arm.lane_width_m}, {"stop_line_m", x.stop_line_m(a)}};
    }
    j["intersection"] = {{"name", s.intersection.name},
                         {"traffic", std::string(ix::to_string(s.intersection.traffic))},
                         {"arms", arms},
                         {"ego_approach", std::string(ix::to_string(s.intersection.ego_approach))},
                         {"ego_lane", s.intersection.ego_lane},
                         {"ego_target_lane", s.intersection.ego_target_lane},
                         {"ratios", s.intersection.paths.ratios},
                         {"min_turn_radius_m", s.intersection.paths.min_turn_radius_m},
                         {"goal_beyond_exit_m", s.intersection.paths.goal_beyond_exit_m},
                         {"conflict_distance_m", s.intersection.paths.conflict_distance_m}};
  }
  j["ego"] = {{"distance_m", s.ego.distance_m}, {"speed_mps", s.ego.speed_mps},
              {"length_m", s.ego.size.length_m}, {"width_m", s.ego.size.width_m}};
  j["oncoming"] = json::array();
  for (const auto& o : s.oncoming) {
    json v = {{"approach", std::string(ix::to_string(o.approach))},
              {"lane", o.lane},
              {"intention", std::string(ix::to_string(o.intention))},
              {"distance_m", o.distance_m},
              {"speed_mps", o.speed_mps},
              {"behaviour", std::string(sim::to_string(o.behaviour))},
              {"style", std::string(sim::to_string(o.style))},
              {"appear_s", o.appear_s},
              {"length_m", o.size.length_m},
              {"width_m", o.size.width_m}};
    if (o.change_at_s) {
      v["change_at_s"] = *o.change_at_s;
      v["change_to"] = std::string(ix::to_string(o.change_to));
    }
    j["oncoming"].push_back(v);
  }
  const lt::PlannerParams& p = s.planner;
  const lt::ModelParams& m = p.model;
  j["planner"] = {
      {"paths", p.paths == lt::PathFamily::ctp ? "ctp" : "baseline"},
      {"solver", p.solver == lt::SolverKind::abt ? "abt" : "pomcp"},
      {"budget", {{"iterations", s.budget.iterations}, {"time_ms", s.budget.time_ms}}},
      {"reuse_tree", p.reuse_tree},
      {"repair_on_new_vehicle", p.repair_on_new_vehicle},
      {"accel_hysteresis", p.accel_hysteresis},
      {"safety_shield", p.safety_shield},
      {"shield_min_prob", p.shield_min_prob},
      {"shield_hypotheses", p.shield_hypotheses},
      {"shield_slowing_mps2", p.shield_slowing_mps2},
      {"shield_slowing_floor_mps", p.shield_slowing_floor_mps},
      {"shield_speeding_mps2", p.shield_speeding_mps2},
      {"shield_speeding_gain_mps", p.shield_speeding_gain_mps},
      {"oracle", p.oracle},
      {"told_within_m", p.told_within_m ? nlohmann::json(*p.told_within_m) : nlohmann::json(nullptr)},
      {"commit_tolerance", p.commit_tolerance},
      {"commit_min_belief", p.commit_min_belief},
      {"model",
       {{"step_s", m.step_s}, {"discount", m.discount}, {"accelerations_mps2", m.accelerations_mps2},
        {"v_ref_mps", m.v_ref_mps}, {"max_speed_mps", m.max_speed_mps},
        {"lateral_accel_max_mps2", m.lateral_accel_max_mps2}, {"safe_distance_m", m.safe_distance_m},
        {"collision_substeps", m.collision_substeps}, {"obs_cell_m", m.obs_cell_m}, {"obs_cell_mps", m.obs_cell_mps},
        {"obs_noise_m", m.obs_noise_m}, {"obs_noise_mps", m.obs_noise_mps}, {"heuristic_steps", m.heuristic_steps},
        {"stop_margin_m", m.stop_margin_m},
        {"reward",
         {{"collision", m.reward.collision}, {"goal", m.reward.goal}, {"speed_weight", m.reward.speed_weight},
          {"march_y", m.reward.march_y}, {"march_x", m.reward.march_x}, {"backwards", m.reward.backwards},
          {"lateral_weight", m.reward.lateral_weight}}}}},
      {"filter", {{"lateral_sigma_m", p.filter.lateral_sigma_m}, {"switch_prob", p.filter.switch_prob},
                  {"min_prob", p.filter.min_prob}}},
      {"abt",
       {{"ucb_c", p.abt.ucb_c},
        {"max_depth", p.abt.max_depth},
        {"min_particles", p.abt.min_particles},
        {"estimator", pomdp::to_string(p.abt.estimator)},
        {"recommendation", pomdp::to_string(p.abt.recommendation)}}},
      {"pomcp", {{"ucb_c", p.pomcp.ucb_c}, {"max_depth", p.pomcp.max_depth}, {"min_particles", p.pomcp.min_particles}}}};
  j["run"] = {{"seed", s.seed}, {"time_limit_s", s.world.time_limit_s}, {"physics_step_s", s.world.physics_step_s},
              {"safe_distance_m", s.world.safe_distance_m}, {"car_following", s.world.car_following}};
  return j;
}

}  // namespace ctp::io
