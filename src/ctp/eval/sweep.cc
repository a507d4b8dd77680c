#include "ctp/eval/sweep.h"

#include <algorithm>
#include <array>
#include <limits>

#include "ctp/common/error.h"
#include "ctp/leftturn/agent.h"
#include "ctp/pomdp/rng.h"

namespace ctp::eval {

std::size_t SweepSpec::num_scenarios() const {
  if (mode == SweepMode::random) return draws;
  const ScenarioSpace& s = space;
  std::size_t n = repeats;
  for (std::size_t k : {s.intersections.size(), s.counts.size(), s.intentions.size(), s.speeds_mps.size(), s.gaps_m.size(),
                        s.headways_m.size(), s.behaviours.size(), s.ego_speeds_mps.size(), s.ego_distances_m.size()}) {
    if (k != 0 && n > std::numeric_limits<std::size_t>::max() / k) return std::numeric_limits<std::size_t>::max();
    n *= k;
  }
  return n;
}

int SweepSpec::oracle_index() const {
  for (std::size_t i = 0; i < planners.size(); ++i) {
    if (planners[i].kind == AgentKind::pomdp && planners[i].oracle) return static_cast<int>(i);
  }
  return -1;
}

namespace {

intersection::Arm oncoming_arm(const ScenarioSpace& sp, const intersection::IntersectionSpec& x) {
  return sp.approach ? *sp.approach : intersection::Intersection::exit_arm(x.ego_approach, intersection::Intention::straight);
}


/// What a scenario's vehicles share: the space, the intersection and the scenario's own draws.
struct VehicleDraw {
  const ScenarioSpace& sp;
  const intersection::IntersectionSpec& x;
  int count;
  intersection::Intention intention;
  double speed_mps, gap_m, headway_m;
};

template <typename T>
T draw_from(const std::vector<T>& list, pomdp::Rng& rng) {
  return list[rng.below(static_cast<std::uint32_t>(list.size()))];
}

/// The variant vehicle j of a `mixed` scenario takes: one of the sweep's other behaviours.
Variant mixed_variant(const ScenarioSpace& sp, pomdp::Rng& extra) {
  std::array<Variant, std::size(kVariantNames)> options{};
  std::size_t n = 0;
  for (Variant v : sp.behaviours) {
    if (v != Variant::mixed) options[n++] = v;
  }
  return n == 0 ? Variant::constant_speed : options[extra.below(static_cast<std::uint32_t>(n))];
}

/// Applies variant `v` to vehicle `o` (the vehicle it is for, docs/evaluation.md).
void apply_variant(const VehicleDraw& d, Variant v, sim::OncomingSpec& o, pomdp::Rng& rng, pomdp::Rng& extra, bool mixed) {
  const ScenarioSpace& sp = d.sp;
  switch (v) {
    case Variant::slow_to_turn: o.behaviour = sim::Behaviour::slow_to_turn; break;
    case Variant::noisy: o.behaviour = sim::Behaviour::noisy; break;
    default: o.behaviour = sim::Behaviour::constant_speed; break;
  }
  if (v == Variant::late_appearance) {
    o.appear_s = sp.late_times_s.empty() ? sp.appear_s : draw_from(sp.late_times_s, extra);
    if (!sp.late_distances_m.empty()) o.distance_m = draw_from(sp.late_distances_m, extra);
  } else if (v == Variant::change_of_mind) {
    o.change_at_s = sp.change_at_s;
    const auto other = 1 + (mixed ? extra : rng).below(2);  // one of the two other intentions
    o.change_to = static_cast<intersection::Intention>((static_cast<int>(o.intention) + static_cast<int>(other)) % 3);
  } else if (v == Variant::creeping || v == Variant::stopped) {
    o.start_speed_mps = v == Variant::stopped ? 0.0 : std::min(o.speed_mps, draw_from(sp.creep_speeds_mps, extra));
    o.move_off_s = draw_from(sp.move_off_s, extra);
  } else if (v == Variant::speed_change) {
    o.speed_change_at_s = draw_from(sp.speed_change_at_s, extra);
    o.speed_change_to_mps = draw_from(sp.speed_change_to_mps, extra);
  }
}

/// Vehicle j of a scenario of variant `variant`: in the queue at gap + j headways, its lane,
/// intention, style and behaviour drawn.
sim::OncomingSpec make_vehicle(const VehicleDraw& d, Variant variant, int j, pomdp::Rng& rng, pomdp::Rng& extra) {
  const ScenarioSpace& sp = d.sp;
  sim::OncomingSpec o;
  o.approach = oncoming_arm(sp, d.x);
  const int lanes_in = d.x.arm(o.approach).lanes_in;
  const int lane = draw_from(sp.lanes, extra);
  o.lane = std::max(0, std::min(lane, lanes_in - 1));
  o.intention = j == 0 ? d.intention : draw_from(sp.intentions, rng);
  o.distance_m = d.gap_m + d.headway_m * j;
  o.speed_mps = d.speed_mps;
  o.style = draw_from(sp.styles, rng);
  if (variant == Variant::mixed) {
    apply_variant(d, mixed_variant(sp, extra), o, rng, extra, true);
    return o;
  }
  // Slowing to turn and noise apply to every vehicle; a late appearance to the last; the others
  // to the first (the queue behind it follows it).
  const bool every = variant == Variant::slow_to_turn || variant == Variant::noisy;
  const bool applies = every || (variant == Variant::late_appearance ? j == d.count - 1 : j == 0);
  apply_variant(d, applies ? variant : Variant::constant_speed, o, rng, extra, false);
  return o;
}

}  // namespace

void PlannerSpec::check_relations(const std::string& where) const {
  if (name.empty() || name.find_first_of(",\"\n\r ") != std::string::npos) {
    throw FieldError(where + ".name", "'" + name + "'", "expected a name without spaces, commas, quotes or line breaks (it is a CSV column)");
  }
  if (told_within_m && oracle) {
    throw FieldError(where + ".told_within_m", "not with oracle: true (an oracle is told every intention already)");
  }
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
  const intersection::Intention intention = sp.intentions[pick(sp.intentions.size())];
  const double speed = sp.speeds_mps[pick(sp.speeds_mps.size())];
  const double gap = sp.gaps_m[pick(sp.gaps_m.size())];
  const double headway = sp.headways_m[pick(sp.headways_m.size())];
  const Variant variant = sp.behaviours[pick(sp.behaviours.size())];
  const double ego_speed = sp.ego_speeds_mps[pick(sp.ego_speeds_mps.size())];
  const double ego_distance = sp.ego_distances_m[pick(sp.ego_distances_m.size())];

  Scenario s = sweep.base;
  s.name = sweep.name + "#" + std::to_string(index);
  s.intersection = sp.intersections[xi];
  e.intersection = sp.intersection_names[xi];
  e.behaviour = variant;
  s.ego.distance_m = ego_distance;
  s.ego.speed_mps = ego_speed;
  s.oncoming.clear();
  // The draws of the newer per-vehicle choices come from a stream of their own, so that a sweep
  // that does not use them resolves every episode as before.
  pomdp::Rng extra(e.seed ^ 0x3c6ef372fe94f82bULL);
  const VehicleDraw draw{sp, s.intersection, count, intention, speed, gap, headway};
  for (int j = 0; j < count; ++j) s.oncoming.push_back(make_vehicle(draw, variant, j, rng, extra));
  const PlannerSpec& p = sweep.planners[e.planner];
  s.planner.paths = p.kind == AgentKind::pomdp ? p.paths : scene::PathFamily::ctp;
  s.planner.solver = p.solver;
  s.planner.oracle = p.kind == AgentKind::pomdp && p.oracle;
  s.planner.told_within_m = p.kind == AgentKind::pomdp ? p.told_within_m : std::nullopt;
  // The ego's vehicle (its controller, its paths) is every kind's: the profile applies to each.
  if (p.profile) leftturn::apply_profile(*p.profile, s.planner, s.intersection.paths);
  s.planner.seed = e.seed;
  s.planner.ego_size = s.ego.size;
  s.planner.precompute_lanes = false;  // identical results; most lanes never see a vehicle in an episode
  s.seed = e.seed;
  e.scenario_def = std::move(s);
  return e;
}

baselines::RuleEgo rule_ego(const leftturn::PlannerParams& pp) {
  return {pp.ego_size, leftturn::ego_limits(pp.model), pp.model.safe_distance_m + 0.3, pp.model.v_ref_mps, pp.model.step_s};
}

std::unique_ptr<scene::Agent> make_agent(const PlannerSpec& p, const Scenario& s) {
  const intersection::Intersection x{s.intersection};
  switch (p.kind) {
    case AgentKind::pomdp: return std::make_unique<leftturn::PomdpAgent>(x, s.planner, s.budget, p.name);
    case AgentKind::gap_acceptance: return std::make_unique<baselines::GapAcceptanceAgent>(x, rule_ego(s.planner), p.rule, p.name);
    case AgentKind::cautious: return std::make_unique<baselines::CautiousAgent>(x, rule_ego(s.planner), p.rule, p.name);
  }
  throw InvalidInputError("planner " + p.name + ": unknown kind");
}

}  // namespace ctp::eval
