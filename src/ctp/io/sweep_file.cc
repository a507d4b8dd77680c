#include "ctp/io/sweep_file.h"

#include <algorithm>
#include <filesystem>
#include <limits>

#include "ctp/common/error.h"
#include "ctp/io/params_yaml.h"
#include "ctp/io/scenario_file.h"

namespace ctp::io {

namespace {

using eval::AgentKind;
using eval::PlannerSpec;
using eval::SweepSpec;

constexpr std::string_view kPomdpOnly[] = {"paths", "solver", "oracle", "told_within_m"};

PlannerSpec read_planner_spec(const YamlValue& v, FieldLocations& where) {
  where.record(v);
  PlannerSpec p;
  YamlParamReader::read_section(v, p, where);
  if (!v.has("name")) v.fail("missing required field 'name'");
  // Each kind takes only its own fields: a rule-based agent's POMDP fields (or the reverse) would be ignored.
  const bool rule = p.kind != AgentKind::pomdp;
  for (std::string_view f : kPomdpOnly) {
    if (rule && v.has(f)) v.at(f).fail("only for kind: pomdp (rule-based agents drive one CTP path, see `path`)");
  }
  for (std::string_view f : params::keys_of(p.rule)) {
    if (!rule && v.has(f)) v.at(f).fail("only for kind: gap_acceptance or cautious");
  }
  return p;
}

void read_planners(const YamlValue& planners, SweepSpec& s, FieldLocations& where) {
  if (!planners.is_sequence() || planners.size() == 0) planners.fail("expected a non-empty list of planners");
  if (planners.size() > 64) planners.fail(std::to_string(planners.size()) + " planners: expected at most 64");
  for (std::size_t i = 0; i < planners.size(); ++i) {
    PlannerSpec p = read_planner_spec(planners[i], where);
    for (const PlannerSpec& q : s.planners) {
      if (q.name == p.name) planners[i].at("name").fail("duplicate planner name '" + p.name + "'");
      // Regret is measured against one oracle.
      if (q.kind == AgentKind::pomdp && q.oracle && p.kind == AgentKind::pomdp && p.oracle) {
        planners[i].at("oracle").fail("a second oracle planner ('" + q.name + "' is one); regret is measured against one");
      }
    }
    s.planners.push_back(std::move(p));
  }
}

// The shared planner section: a scenario file's, but what is chosen per planner or per intersection.
void read_shared_planner(const YamlValue& root, SweepSpec& s, const std::string& base_dir, FieldLocations& where) {
  const auto p = root.find("planner");
  if (!p || !p->has("budget")) root.fail("planner.budget: required, {iterations: N} (reproducible) or {time_ms: T} (latency studies)");
  for (std::string_view k : kPomdpOnly) {
    if (p->has(k)) p->at(k).fail("paths, solver, oracle and told_within_m are chosen per planner in `planners`");
  }
  // The paths come with each intersection, set per scenario: a profile here would not reach them.
  if (p->has("profile")) p->at("profile").fail("the profile is chosen per planner in `planners` (or by ctp sweep --profile)");
  // The candidate paths come with each intersection of scenarios.intersections; ratios given
  // here would be dropped when the intersection is set per scenario.
  for (const char* k : {"ratios", "paths_file"}) {
    if (p->has(k)) p->at(k).fail("the critical ratios come with each intersection of scenarios.intersections (its `paths:` section)");
  }
  read_planner(*p, s.base, base_dir, where);
}

void read_intersections(const YamlValue& sc, SweepSpec& s, const std::string& base_dir) {
  eval::ScenarioSpace& sp = s.space;
  const auto x = sc.find("intersections");
  if (!x) {
    sp.intersections.push_back(s.base.intersection);
    sp.intersection_names.push_back(s.base.intersection.name);
    return;
  }
  if (!x->is_sequence() || x->size() == 0) x->fail("expected a non-empty list of intersection files or maps");
  if (x->size() > 256) x->fail(std::to_string(x->size()) + " intersections: expected at most 256");
  for (std::size_t i = 0; i < x->size(); ++i) {
    const YamlValue e = (*x)[i];
    sp.intersections.push_back(parse_intersection_entry(e, base_dir));
    // The name is a column of episodes.csv, which has no quoting.
    if (sp.intersections.back().name.find_first_of(",\n\r\"") != std::string::npos) {
      e.fail("intersection name '" + sp.intersections.back().name + "': expected no comma, quote or line break (it is a CSV column)");
    }
    sp.intersection_names.push_back(sp.intersections.back().name);
  }
}

void read_scenarios(const YamlValue& sc, SweepSpec& s, const std::string& base_dir, FieldLocations& where) {
  where.record(sc);
  eval::ScenarioSpace& sp = s.space;
  YamlParamReader::read_section(sc, sp, where, {"intersections", "approach"});
  read_intersections(sc, s, base_dir);
  if (auto a = sc.find("approach")) {
    if (a->as_string() != "opposite") sp.approach = intersection::parse_arm(a->as_string(), a->where() + " (or opposite)");
  }
  if (!(sp.appear_s < s.base.world.time_limit_s)) {
    const auto a = sc.find("appear_s");
    (a ? *a : sc).fail(params::format_number(sp.appear_s) + ": expected 0 to the time limit (run.time_limit_s)");
  }
  for (double t : sp.late_times_s) {
    if (!(t < s.base.world.time_limit_s)) sc.at("late_times_s").fail(params::format_number(t) + ": expected 0 to the time limit (run.time_limit_s)");
  }
  // Every intersection must hold the oncoming routes the space asks for.
  for (std::size_t i = 0; i < sp.intersections.size(); ++i) {
    try {
      const intersection::Intersection x{sp.intersections[i]};
      (void)x.ego_paths();
      const intersection::Arm from = sp.approach ? *sp.approach : intersection::Intersection::exit_arm(sp.intersections[i].ego_approach, intersection::Intention::straight);
      if (from == sp.intersections[i].ego_approach) throw InvalidInputError("approach: that is the ego's own approach");
      // Every lane the vehicles may draw (beyond the arm's lanes: its outermost, as make_episode takes it).
      for (int lane : sp.lanes) {
        const int l = std::max(0, std::min(lane, sp.intersections[i].arm(from).lanes_in - 1));
        for (intersection::Intention it : intersection::kIntentions) (void)x.route_from(from, l, it);
      }
    } catch (const Error& e) {
      sc.fail("intersection '" + sp.intersection_names[i] + "': " + e.what());
    }
  }
}

void check_mode(const YamlValue& root, const SweepSpec& s) {
  if (s.mode == eval::SweepMode::random && s.draws < 1) root.fail("draws: expected >= 1 scenarios in random mode");
  if (s.mode == eval::SweepMode::grid && root.has("draws")) root.at("draws").fail("only in random mode (grid mode: repeats)");
  if (s.mode == eval::SweepMode::random && root.has("repeats")) root.at("repeats").fail("only in grid mode (random mode: draws)");
}

}  // namespace

SweepSpec parse_sweep(const YamlValue& root, const std::string& base_dir) {
  SweepSpec s;
  FieldLocations where;
  where.record(root);
  YamlParamReader::read_section(root, s, where, {"planners", "scenarios", "planner", "run"});
  check_mode(root, s);
  read_planners(root.at("planners"), s, where);
  read_shared_planner(root, s, base_dir, where);
  if (auto r = root.find("run")) {
    where.record(*r);
    YamlParamReader::read_section(*r, s.base.world, where);
  }
  try {
    params::validate(s, "");
    for (std::size_t i = 0; i < s.planners.size(); ++i) s.planners[i].validate("planners[" + std::to_string(i) + "]");
    s.base.planner.validate("planner");
    s.base.budget.validate("planner.budget");
    s.base.world.validate("run");
  } catch (const FieldError& e) {
    where.fail(e, root);
  }
  read_scenarios(root.at("scenarios"), s, base_dir, where);
  try {
    params::validate(s.space, "scenarios");
  } catch (const FieldError& e) {
    where.fail(e, root);
  }
  if (s.num_episodes() == 0) root.fail("the sweep has no episodes");
  if (s.num_episodes() > eval::kMaxEpisodes) {
    const std::size_t n = s.num_scenarios();
    const std::string count = n == std::numeric_limits<std::size_t>::max() ? "more than 2^64" : std::to_string(n);
    root.fail(count + " scenarios times " + std::to_string(s.planners.size()) + " planners: expected at most " +
              std::to_string(eval::kMaxEpisodes) + " episodes (fewer list entries, repeats or draws)");
  }
  return s;
}

SweepSpec load_sweep_file(const std::string& path) {
  return parse_sweep(YamlValue::load_file(path), std::filesystem::path(path).parent_path().string());
}

}  // namespace ctp::io
