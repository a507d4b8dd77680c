#include "ctp/eval/sweep.h"

#include <filesystem>

#include "ctp/common/error.h"
#include "ctp/eval/agents.h"
#include "ctp/io/intersection_file.h"
#include "ctp/io/scenario_file.h"
#include "ctp/pomdp/rng.h"

namespace ctp::eval {

std::string_view to_string(AgentKind k) {
  switch (k) {
    case AgentKind::pomdp: return "pomdp";
    case AgentKind::gap_acceptance: return "gap_acceptance";
    case AgentKind::cautious: return "cautious";
  }
  return "?";
}

std::string_view to_string(Variant v) {
  switch (v) {
    case Variant::constant_speed: return "constant_speed";
    case Variant::slow_to_turn: return "slow_to_turn";
    case Variant::noisy: return "noisy";
    case Variant::late_appearance: return "late_appearance";
    case Variant::change_of_mind: return "change_of_mind";
  }
  return "?";
}

void RuleParams::validate(const std::string& field) const {
  auto need = [&](bool ok, const char* name, const char* what) {
    if (!ok) throw InvalidInputError(field + "." + name + ": expected " + what);
  };
  need(gap_s >= 0.0 && gap_s <= 30.0, "gap_s", "0 to 30 s");
  need(path >= 0 && path < 16, "path", "a candidate path number from 1");
  need(go_accel_mps2 > 0.0 && go_accel_mps2 <= 6.0, "go_accel_mps2", "0 to 6");
  need(brake_mps2 > 0.0 && brake_mps2 <= 8.0, "brake_mps2", "0 to 8");
  need(stop_margin_m >= 0.0 && stop_margin_m <= 10.0, "stop_margin_m", "0 to 10 m");
  need(creep_mps >= 0.0 && creep_mps <= 10.0, "creep_mps", "0 to 10 m/s");
  need(lateral_gate_m > 0.0 && lateral_gate_m <= 10.0, "lateral_gate_m", "0 to 10 m");
  need(other_accel_mps2 >= 0.0 && other_accel_mps2 <= 8.0, "other_accel_mps2", "0 to 8");
  need(other_max_mps > 0.0 && other_max_mps <= 40.0, "other_max_mps", "0 to 40 m/s");
  need(margin_s >= 0.0 && margin_s <= 30.0, "margin_s", "0 to 30 s");
}

std::size_t SweepSpec::num_scenarios() const {
  if (mode == SweepMode::random) return draws;
  const ScenarioSpace& s = space;
  return s.intersections.size() * s.counts.size() * s.intentions.size() * s.speeds_mps.size() * s.gaps_m.size() *
         s.headways_m.size() * s.behaviours.size() * s.ego_speeds_mps.size() * s.ego_distances_m.size() * repeats;
}

int SweepSpec::oracle_index() const {
  for (std::size_t i = 0; i < planners.size(); ++i) {
    if (planners[i].kind == AgentKind::pomdp && planners[i].oracle) return static_cast<int>(i);
  }
  return -1;
}

namespace {

std::vector<std::string> strings_of(const io::YamlValue& v) {
  std::vector<std::string> out;
  if (!v.is_sequence()) v.fail("expected a list");
  for (std::size_t i = 0; i < v.size(); ++i) out.push_back(v[i].as_string());
  if (out.empty()) v.fail("expected a non-empty list");
  return out;
}

std::vector<double> doubles_of(const io::YamlValue& v, double lo, double hi, const char* unit) {
  if (!v.is_sequence()) v.fail("expected a list");
  std::vector<double> out = v.as_doubles();
  if (out.empty()) v.fail("expected a non-empty list");
  for (double d : out) {
    if (!(d >= lo && d <= hi)) v.fail("value " + std::to_string(d) + ": expected " + std::to_string(lo) + " to " + std::to_string(hi) + " " + unit);
  }
  return out;
}

ix::Arm oncoming_arm(const ScenarioSpace& sp, const ix::IntersectionSpec& x) {
  return sp.approach ? *sp.approach : ix::Intersection::exit_arm(x.ego_approach, ix::Intention::straight);
}

Variant parse_variant(const std::string& t, const io::YamlValue& v) {
  for (Variant x : {Variant::constant_speed, Variant::slow_to_turn, Variant::noisy, Variant::late_appearance,
                    Variant::change_of_mind}) {
    if (t == to_string(x)) return x;
  }
  v.fail("'" + t + "'; expected constant_speed, slow_to_turn, noisy, late_appearance or change_of_mind");
}

PlannerSpec parse_planner_spec(const io::YamlValue& v) {
  v.expect_map({"name", "kind", "paths", "solver", "oracle", "told_within_m", "gap_s", "path", "go_accel_mps2", "brake_mps2",
                "stop_margin_m", "creep_mps", "lateral_gate_m", "other_accel_mps2", "other_max_mps", "margin_s"});
  PlannerSpec p;
  p.name = v.at("name").as_string();
  if (p.name.empty() || p.name.find_first_of(",\"\n ") != std::string::npos) v.at("name").fail("expected a name without spaces or commas");
  const std::string kind = v.get("kind", "pomdp");
  if (kind == "pomdp") {
    p.kind = AgentKind::pomdp;
  } else if (kind == "gap_acceptance") {
    p.kind = AgentKind::gap_acceptance;
  } else if (kind == "cautious") {
    p.kind = AgentKind::cautious;
  } else {
    v.at("kind").fail("'" + kind + "'; expected pomdp, gap_acceptance or cautious");
  }
  if (auto x = v.find("paths")) p.paths = io::parse_path_family(*x);
  if (auto x = v.find("solver")) p.solver = io::parse_solver_kind(*x);

  p.oracle = v.get("oracle", false);
  if (v.has("told_within_m")) {
    p.told_within_m = v.get("told_within_m", 0.0);
    if (!(*p.told_within_m >= 0.0 && *p.told_within_m <= 1000.0)) v.at("told_within_m").fail("expected 0 to 1000 m");
    if (p.oracle) v.at("told_within_m").fail("not with oracle: true (an oracle is told every intention already)");
  }
  const bool rule = p.kind != AgentKind::pomdp;
  for (const char* f : {"paths", "solver", "oracle", "told_within_m"}) {
    if (rule && v.has(f)) v.at(f).fail(std::string("only for kind: pomdp (rule-based agents drive one CTP path, see `path`)"));
  }
  for (const char* f : {"gap_s", "path", "go_accel_mps2", "brake_mps2", "stop_margin_m", "creep_mps", "lateral_gate_m",
                        "other_accel_mps2", "other_max_mps", "margin_s"}) {
    if (!rule && v.has(f)) v.at(f).fail("only for kind: gap_acceptance or cautious");
  }
  RuleParams& r = p.rule;
  r.gap_s = v.get("gap_s", r.gap_s);
  r.path = v.get("path", r.path + 1) - 1;
  r.go_accel_mps2 = v.get("go_accel_mps2", r.go_accel_mps2);
  r.brake_mps2 = v.get("brake_mps2", r.brake_mps2);
  r.stop_margin_m = v.get("stop_margin_m", r.stop_margin_m);
  r.creep_mps = v.get("creep_mps", r.creep_mps);
  r.lateral_gate_m = v.get("lateral_gate_m", r.lateral_gate_m);
  r.other_accel_mps2 = v.get("other_accel_mps2", r.other_accel_mps2);
  r.other_max_mps = v.get("other_max_mps", r.other_max_mps);
  r.margin_s = v.get("margin_s", r.margin_s);
  try {
    r.validate(p.name);
  } catch (const InvalidInputError& e) {
    v.fail(e.what());
  }
  return p;
}

}  // namespace

SweepSpec parse_sweep(const io::YamlValue& root, const std::string& base_dir) {
  root.expect_map({"name", "seed", "mode", "draws", "repeats", "planners", "scenarios", "planner", "run"});
  SweepSpec s;
  s.name = root.get("name", s.name.c_str());
  s.seed = root.get_uint64("seed", 1);
  const std::string mode = root.get("mode", "grid");
  if (mode == "grid") {
    s.mode = SweepMode::grid;
  } else if (mode == "random") {
    s.mode = SweepMode::random;
  } else {
    root.at("mode").fail("'" + mode + "'; expected grid or random");
  }
  const int draws = root.get("draws", 0);
  const int repeats = root.get("repeats", 1);
  if (s.mode == SweepMode::random && draws < 1) root.fail("draws: expected >= 1 scenarios in random mode");
  if (s.mode == SweepMode::grid && root.has("draws")) root.at("draws").fail("only in random mode (grid mode: repeats)");
  if (s.mode == SweepMode::random && root.has("repeats")) root.at("repeats").fail("only in grid mode (random mode: draws)");
  if (repeats < 1) root.at("repeats").fail("expected >= 1");
  s.draws = static_cast<std::size_t>(std::max(draws, 0));
  s.repeats = static_cast<std::size_t>(repeats);

  const io::YamlValue planners = root.at("planners");
  if (!planners.is_sequence() || planners.size() == 0) planners.fail("expected a non-empty list of planners");
  for (std::size_t i = 0; i < planners.size(); ++i) {
    PlannerSpec p = parse_planner_spec(planners[i]);
    for (const PlannerSpec& q : s.planners) {
      if (q.name == p.name) planners[i].at("name").fail("duplicate planner name '" + p.name + "'");
      // Regret is measured against one oracle.
      if (q.kind == AgentKind::pomdp && q.oracle && p.kind == AgentKind::pomdp && p.oracle) {
        planners[i].at("oracle").fail("a second oracle planner ('" + q.name + "' is one); regret is measured against one");
      }
    }
    s.planners.push_back(std::move(p));
  }

  // Shared planner and run parameters: the scenario file's sections.
  if (auto p = root.find("planner")) {
    if (p->has("paths") || p->has("solver") || p->has("oracle") || p->has("told_within_m")) {
      p->fail("paths, solver, oracle and told_within_m are chosen per planner in `planners`");
    }
    // The candidate paths come with each intersection of scenarios.intersections; ratios given
    // here would be dropped when the intersection is set per scenario.
    for (const char* k : {"ratios", "paths_file"}) {
      if (p->has(k)) p->at(k).fail("the critical ratios come with each intersection of scenarios.intersections (its `paths:` section)");
    }
    io::parse_planner(*p, s.base, base_dir);
  }
  {
    const auto p = root.find("planner");
    if (!p || !p->has("budget")) {
      root.fail("planner.budget: required, {iterations: N} (reproducible) or {time_ms: T} (latency studies)");
    }
  }
  if (auto r = root.find("run")) {
    r->expect_map({"time_limit_s", "physics_step_s", "safe_distance_m", "car_following"});
    s.base.world.car_following = r->get("car_following", s.base.world.car_following);
    s.base.world.time_limit_s = r->get("time_limit_s", s.base.world.time_limit_s);
    s.base.world.physics_step_s = r->get("physics_step_s", s.base.world.physics_step_s);
    s.base.world.safe_distance_m = r->get("safe_distance_m", s.base.world.safe_distance_m);
    try {
      s.base.world.validate();
    } catch (const InvalidInputError& e) {
      r->fail(e.what());
    }
  }

  const io::YamlValue sc = root.at("scenarios");
  sc.expect_map({"intersections", "oncoming", "intentions", "speeds_mps", "gaps_m", "headways_m", "behaviours", "styles",
                 "ego_speeds_mps", "ego_distances_m", "appear_s", "change_at_s", "approach"});
  ScenarioSpace& sp = s.space;
  if (auto x = sc.find("intersections")) {
    if (!x->is_sequence() || x->size() == 0) x->fail("expected a non-empty list of intersection files or maps");
    for (std::size_t i = 0; i < x->size(); ++i) {
      const io::YamlValue e = (*x)[i];
      if (e.is_map() && e.find("map")) {
        sp.intersections.push_back(io::parse_map_intersection(e, base_dir));
      } else if (e.is_map()) {
        sp.intersections.push_back(io::parse_intersection(e));
      } else {
        std::filesystem::path f = e.as_string();
        if (f.is_relative()) f = std::filesystem::path(base_dir) / f;
        if (!std::filesystem::exists(f)) e.fail("intersection file '" + f.string() + "' does not exist");
        sp.intersections.push_back(io::load_intersection_file(f.string()));
      }
      // The name is a column of episodes.csv, which has no quoting.
      if (sp.intersections.back().name.find_first_of(",\n\r\"") != std::string::npos) {
        e.fail("intersection name '" + sp.intersections.back().name + "': expected no comma, quote or line break (it is a CSV column)");
      }
      sp.intersection_names.push_back(sp.intersections.back().name);
    }
  } else {
    sp.intersections.push_back(s.base.intersection);
    sp.intersection_names.push_back(s.base.intersection.name);
  }
  if (auto x = sc.find("oncoming")) {
    if (!x->is_sequence() || x->size() == 0) x->fail("expected a non-empty list of vehicle counts");
    sp.counts.clear();
    for (std::size_t i = 0; i < x->size(); ++i) {
      const int n = (*x)[i].as_int();
      if (n < 1 || n > lt::kMaxOthers) (*x)[i].fail("expected 1 to 8 oncoming vehicles");
      sp.counts.push_back(n);
    }
  }
  if (auto x = sc.find("intentions")) {
    sp.intentions.clear();
    for (const std::string& t : strings_of(*x)) sp.intentions.push_back(ix::parse_intention(t, x->where()));
  }
  if (auto x = sc.find("speeds_mps")) sp.speeds_mps = doubles_of(*x, 0.0, 25.0, "m/s");
  if (auto x = sc.find("gaps_m")) sp.gaps_m = doubles_of(*x, 0.0, 200.0, "m");
  if (auto x = sc.find("headways_m")) sp.headways_m = doubles_of(*x, 6.0, 200.0, "m");
  if (auto x = sc.find("behaviours")) {
    sp.behaviours.clear();
    for (const std::string& t : strings_of(*x)) sp.behaviours.push_back(parse_variant(t, *x));
  }
  if (auto x = sc.find("styles")) {
    sp.styles.clear();
    for (const std::string& t : strings_of(*x)) sp.styles.push_back(sim::parse_style(t, x->where()));
  }
  if (auto x = sc.find("ego_speeds_mps")) sp.ego_speeds_mps = doubles_of(*x, 0.0, 20.0, "m/s");
  if (auto x = sc.find("ego_distances_m")) sp.ego_distances_m = doubles_of(*x, 0.0, 200.0, "m");
  sp.appear_s = sc.get("appear_s", sp.appear_s);
  sp.change_at_s = sc.get("change_at_s", sp.change_at_s);
  if (!(sp.appear_s >= 0.0 && sp.appear_s < s.base.world.time_limit_s)) sc.at("appear_s").fail("expected 0 to the time limit");
  if (!(sp.change_at_s >= 0.0)) sc.at("change_at_s").fail("expected >= 0");
  if (auto a = sc.find("approach")) {
    if (a->as_string() != "opposite") sp.approach = ix::parse_arm(a->as_string(), a->where() + " (or opposite)");
  }

  // Every intersection must hold the oncoming routes the space asks for.
  for (std::size_t i = 0; i < sp.intersections.size(); ++i) {
    try {
      const ix::Intersection x{sp.intersections[i]};
      (void)x.ego_paths();
      const ix::Arm from = oncoming_arm(sp, sp.intersections[i]);
      if (from == sp.intersections[i].ego_approach) throw InvalidInputError("approach: that is the ego's own approach");
      for (ix::Intention it : ix::kIntentions) (void)x.route_from(from, 0, it);
    } catch (const InvalidInputError& e) {
      sc.fail("intersection '" + sp.intersection_names[i] + "': " + e.what());
    }
  }
  try {
    s.base.planner.validate();
  } catch (const InvalidInputError& e) {
    root.fail(e.what());
  }
  if (s.num_episodes() == 0) root.fail("the sweep has no episodes");
  return s;
}

SweepSpec load_sweep_file(const std::string& path) {
  return parse_sweep(io::YamlValue::load_file(path), std::filesystem::path(path).parent_path().string());
}

std::uint64_t scenario_seed(std::uint64_t sweep_seed, std::size_t scenario) {
  std::uint64_t x = sweep_seed * 0x9e3779b97f4a7c15ULL + 0x632be59bd9b4e019ULL;
  const std::uint64_t a = pomdp::splitmix64(x);
  std::uint64_t y = a ^ (static_cast<std::uint64_t>(scenario) + 1) * 0xd1b54a32d192ed03ULL;
  return pomdp::splitmix64(y) >> 1U;  // 63 bits: also a valid signed 64-bit integer for other tools
}

EpisodeSpec make_episode(const SweepSpec& sweep, std::size_t index) {
  if (index >= sweep.num_episodes()) {
    throw InvalidInputError("episode " + std::to_string(index) + ": expected 0 to " + std::to_string(sweep.num_episodes() - 1));
  }
  const ScenarioSpace& sp = sweep.space;
  EpisodeSpec e;
  e.index = index;
  e.scenario = index / sweep.planners.size();
  e.planner = index % sweep.planners.size();
  e.seed = scenario_seed(sweep.seed, e.scenario);
  pomdp::Rng rng(e.seed ^ 0x7a5c3e1f0b9d2468ULL);

  // Grid: mixed-radix digits of the scenario index (repeats innermost); random: uniform draws.
  std::size_t rest = sweep.mode == SweepMode::grid ? e.scenario / sweep.repeats : 0;
  auto pick = [&](std::size_t n) -> std::size_t {
    if (sweep.mode == SweepMode::random) return rng.below(static_cast<std::uint32_t>(n));
    const std::size_t d = rest % n;
    rest /= n;
    return d;
  };
  const std::size_t xi = pick(sp.intersections.size());
  const int count = sp.counts[pick(sp.counts.size())];
  const ix::Intention intention = sp.intentions[pick(sp.intentions.size())];
  const double speed = sp.speeds_mps[pick(sp.speeds_mps.size())];
  const double gap = sp.gaps_m[pick(sp.gaps_m.size())];
  const double headway = sp.headways_m[pick(sp.headways_m.size())];
  const Variant variant = sp.behaviours[pick(sp.behaviours.size())];
  const double ego_speed = sp.ego_speeds_mps[pick(sp.ego_speeds_mps.size())];
  const double ego_distance = sp.ego_distances_m[pick(sp.ego_distances_m.size())];

  sim::Scenario s = sweep.base;
  s.name = sweep.name + "#" + std::to_string(index);
  s.intersection = sp.intersections[xi];
  e.intersection = sp.intersection_names[xi];
  e.behaviour = variant;
  s.ego.distance_m = ego_distance;
  s.ego.speed_mps = ego_speed;
  s.oncoming.clear();
  for (int j = 0; j < count; ++j) {
    sim::OncomingSpec o;
    o.approach = oncoming_arm(sp, s.intersection);
    o.lane = 0;
    o.intention = j == 0 ? intention : sp.intentions[rng.below(static_cast<std::uint32_t>(sp.intentions.size()))];
    o.distance_m = gap + headway * j;
    o.speed_mps = speed;
    o.style = sp.styles[rng.below(static_cast<std::uint32_t>(sp.styles.size()))];
    switch (variant) {
      case Variant::constant_speed:
      case Variant::late_appearance:
      case Variant::change_of_mind: o.behaviour = sim::Behaviour::constant_speed; break;
      case Variant::slow_to_turn: o.behaviour = sim::Behaviour::slow_to_turn; break;
      case Variant::noisy: o.behaviour = sim::Behaviour::noisy; break;
    }
    if (variant == Variant::late_appearance && j == count - 1) o.appear_s = sp.appear_s;
    if (variant == Variant::change_of_mind && j == 0) {
      o.change_at_s = sp.change_at_s;
      const auto other = 1 + rng.below(2);  // one of the two other intentions
      o.change_to = static_cast<ix::Intention>((static_cast<int>(o.intention) + static_cast<int>(other)) % 3);
    }
    s.oncoming.push_back(o);
  }
  const PlannerSpec& p = sweep.planners[e.planner];
  s.planner.paths = p.kind == AgentKind::pomdp ? p.paths : lt::PathFamily::ctp;
  s.planner.solver = p.solver;
  s.planner.oracle = p.kind == AgentKind::pomdp && p.oracle;
  s.planner.told_within_m = p.kind == AgentKind::pomdp ? p.told_within_m : std::nullopt;
  s.planner.seed = e.seed;
  s.planner.ego_size = s.ego.size;
  s.planner.precompute_lanes = false;  // identical results; most lanes never see a vehicle in an episode
  s.seed = e.seed;
  e.scenario_def = std::move(s);
  return e;
}

std::unique_ptr<sim::Agent> make_agent(const PlannerSpec& p, const sim::Scenario& s) {
  const ix::Intersection x{s.intersection};
  switch (p.kind) {
    case AgentKind::pomdp: return std::make_unique<sim::PomdpAgent>(x, s.planner, s.budget, p.name);
    case AgentKind::gap_acceptance: return std::make_unique<GapAcceptanceAgent>(x, s.planner, p.rule, p.name);
    case AgentKind::cautious: return std::make_unique<CautiousAgent>(x, s.planner, p.rule, p.name);
  }
  throw InvalidInputError("planner " + p.name + ": unknown kind");
}

}  // namespace ctp::eval
