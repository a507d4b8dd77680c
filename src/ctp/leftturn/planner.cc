#include "ctp/leftturn/planner.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "ctp/common/error.h"
#include "ctp/leftturn/path_choice.h"
#include "ctp/pomdp/abt.h"
#include "ctp/pomdp/pomcp.h"

namespace ctp::leftturn {

pomdp::AbtParams PlannerParams::default_abt() {
  pomdp::AbtParams p;
  p.ucb_c = 1.0e6;        // rewards span +-4e6: exploration in the same units
  p.max_depth = 12;       // 6 s of tree; the heuristic looks further
  p.min_particles = 300;
  // The visit-weighted mean: the max over actions of sampled Q is biased upwards at thinly visited
  // nodes of a mixed belief (a lucky pair of samples of the benign intentions looks like a safe plan).
  p.estimator = pomdp::ValueEstimator::kMean;
  p.max_replenish_attempts = 20000;
  // The solver's incremental reclaim: each update moves a bounded share of the kept histories, so
  // that late in an episode, when every history stays under the new root, no decision overruns its
  // budget (the whole-tree compaction did, by up to 100 ms at 500 ms; docs/planner.md, `abt.prune`).
  p.prune = pomdp::PruneMode::kIncremental;
  return p;
}

pomdp::PomcpParams PlannerParams::default_pomcp() {
  pomdp::PomcpParams p;
  p.ucb_c = 1.0e6;
  p.max_depth = 12;
  p.min_particles = 300;
  p.max_replenish_attempts = 20000;
  p.leaf = pomdp::LeafEvaluation::kHeuristic;  // the same leaf values as ABT, for a fair comparison
  return p;
}

void PlannerParams::check_relations(const std::string& where) const {
  if (!(ego_size.length_m > 0.0 && ego_size.width_m > 0.0)) throw FieldError(where + ".ego_size", "expected > 0");
  if (told_within_m && oracle) {
    throw FieldError(where + ".told_within_m", "an oracle is told every intention already (oracle: true)");
  }
}

scene::EgoLimits ego_limits(const ModelParams& m) {
  scene::EgoLimits l;
  l.lateral_accel_max_mps2 = m.lateral_accel_max_mps2;
  l.brake_mps2 = 3.0;
  l.max_speed_mps = m.max_speed_mps;
  l.jerk_mps3 = m.jerk_mps3 > 0.0 ? m.jerk_mps3 : scene::kNoJerkLimit;
  l.emergency_brake_mps2 = m.emergency_brake_mps2;
  l.emergency_jerk_mps3 = m.emergency_jerk_mps3;
  l.yaw_rate_max_rps = m.yaw_rate_max_rps;
  l.yaw_accel_max_rps2 = m.yaw_accel_max_rps2;
  l.lateral_jerk_max_mps3 = m.lateral_jerk_max_mps3;
  return l;
}

struct Planner::Solver {
  std::unique_ptr<pomdp::Abt<Model>> abt;
  std::unique_ptr<pomdp::Pomcp<Model>> pomcp;
};

namespace {

PlannerParams validated(PlannerParams p) {
  p.validate();
  return p;
}

std::unique_ptr<scene::Scene> make_scene(const intersection::Intersection& x, const PlannerParams& p) {
  auto s = std::make_unique<scene::Scene>(x, p.paths, p.ego_size, ego_limits(p.model), p.model.safe_distance_m + 0.3);
  if (p.precompute_lanes) s->precompute_lanes();
  return s;
}

}  // namespace

Planner::Planner(const intersection::Intersection& intersection, PlannerParams params)
    : params_(validated(std::move(params))),
      scene_(make_scene(intersection, params_)),
      model_(std::make_unique<Model>(*scene_, params_.model, &belief_)),
      filter_(params_.filter),
      shield_(*model_, filter_, params_.shield),
      solver_(std::make_unique<Solver>()) {
  if (params_.solver == SolverKind::abt) {
    solver_->abt = std::make_unique<pomdp::Abt<Model>>(*model_, params_.abt, params_.seed);
    solver_->abt->reserve(params_.reserve_history_steps);
  } else {
    solver_->pomcp = std::make_unique<pomdp::Pomcp<Model>>(*model_, params_.pomcp, params_.seed);
  }
}

Planner::~Planner() = default;

void Planner::sync_belief(const scene::Perception& in) {
  belief_.step = step_;
  belief_.ego_s_m = in.ego_s_m;
  belief_.ego_v_mps = in.ego_v_mps;
  belief_.ego_a_mps2 = in.ego_a_mps2;
  belief_.path = static_cast<std::int8_t>(scene_->num_paths() == 1 ? 0 : in.ego_path);
  belief_.n_others = static_cast<std::uint8_t>(filter_.size());
  for (int i = 0; i < filter_.size(); ++i) {
    const VehicleTrack& t = filter_.track(i);
    auto& b = belief_.others[static_cast<std::size_t>(i)];
    b.p = t.p;
    b.s_m = t.s_m;
    b.v_mps = t.v_mps;
  }
}

Observation Planner::make_observation(const scene::Perception& in) const {
  Observation o;
  o.ego_path = static_cast<std::int8_t>(scene_->num_paths() == 1 ? 0 : in.ego_path);
  o.n_others = static_cast<std::uint8_t>(scene_->num_others());
  for (const scene::PerceivedVehicle& pv : in.others) {
    const auto it = std::find(ids_.begin(), ids_.end(), pv.id);
    if (it == ids_.end()) continue;  // not held (capacity)
    const auto i = static_cast<std::size_t>(it - ids_.begin());
    o.others[i] = {pv.position.x, pv.position.y, pv.speed_mps, filter_.approach_s_m(static_cast<int>(i)) >= 0.0};
  }
  return o;
}

void Planner::reset_tree() {
  if (solver_->abt) solver_->abt->reset();
  if (solver_->pomcp) solver_->pomcp->reset();
}

void Planner::set_executed(double accel_mps2, bool turn) {
  last_action_ = model_->canonical_action(shield_.base_state(), model_->encode(model_->accel_index(accel_mps2), turn));
}

namespace {

/// How long before vehicle `v` (arc lengths `s_m` on its routes, belief `p` over them, speed
/// `v_mps`) can reach a conflict region with an ego path on a route it may still take (belief
/// above kMinRouteBelief); infinite once it is past them all (it has left: it matters no more).
double time_to_conflict_s(const scene::OtherVehicle& v, const std::array<double, scene::kNumIntentions>& s_m,
                          const std::array<double, scene::kNumIntentions>& p, double v_mps) {
  constexpr double kMinSpeed_mps = 0.5;      // a stopped vehicle can start again
  constexpr double kMinRouteBelief = 0.01;   // a route the filter has ruled out (its floor is min_prob)
  double t_s = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < scene::kNumIntentions; ++k) {
    if (!v.possible[k] || p[k] < kMinRouteBelief) continue;
    for (const auto& per_path : v.conflicts) {
      for (const intersection::ConflictRegion& r : per_path[k]) {
        if (s_m[k] > r.other_s.end_m) continue;
        t_s = std::min(t_s, std::max(0.0, r.other_s.begin_m - s_m[k]) / std::max(v_mps, kMinSpeed_mps));
      }
    }
  }
  return t_s;
}

}  // namespace

// Held vehicle i's relevance, as its time to a conflict (infinite: not perceived now, or left).
double Planner::held_relevance_s(int i, const scene::Perception& in) const {
  const int id = ids_[static_cast<std::size_t>(i)];
  const bool seen = std::any_of(in.others.begin(), in.others.end(), [&](const scene::PerceivedVehicle& pv) { return pv.id == id; });
  if (!seen) return std::numeric_limits<double>::infinity();
  const VehicleTrack& t = filter_.track(i);
  return time_to_conflict_s(scene_->other(i), t.s_m, t.p, t.v_mps);
}

// A vehicle seen for the first time: its slot (a free one, else the least relevant held vehicle's),
// or -1 when it is less relevant than every held vehicle.
int Planner::admit(const scene::Perception& in, const scene::PerceivedVehicle& pv, PlannerDecision& d) {
  int i = scene_->num_others();
  if (i < scene::kMaxOthers) {
    i = scene_->add_vehicle(pv.approach, pv.lane, pv.size);
    ids_.push_back(pv.id);
  } else {
    double worst_s = -1.0;
    const int n = i;
    for (int j = 0; j < n; ++j) {
      const double r = held_relevance_s(j, in);
      if (r > worst_s) {
        worst_s = r;
        i = j;
      }
    }
    const scene::OtherVehicle& lane = scene_->lane_template(pv.approach, pv.lane, pv.size);
    std::array<double, scene::kNumIntentions> s_m{};
    for (std::size_t k = 0; k < scene::kNumIntentions; ++k) {
      if (lane.possible[k]) s_m[k] = lane.routes[k].to_frenet(pv.position).s_m;
    }
    if (!(time_to_conflict_s(lane, s_m, lane.prior, pv.speed_mps) < worst_s)) {
      ++d.vehicles_not_held;
      return -1;
    }
    if (std::isfinite(worst_s)) ++d.vehicles_replaced;
    scene_->replace_vehicle(i, pv.approach, pv.lane, pv.size);
    ids_[static_cast<std::size_t>(i)] = pv.id;
    slot_reused_ = true;
  }
  filter_.add(*scene_, i, pv.position, pv.speed_mps, scene_->other(i).prior);
  scene_->set_appearance(i, step_, filter_.approach_s_m(i), pv.speed_mps, filter_.track(i).p);
  return i;
}

// 1. Folds the observation into the intention filter, registers new vehicles (returned; a full
// planner makes room by the capacity rule), tells an oracle the intentions it may know, and
// updates the root belief and the shield's motions.
std::vector<int> Planner::observe(const scene::Perception& in, PlannerDecision& d) {
  std::vector<int> fresh;
  slot_reused_ = false;
  const double dt = params_.model.step_s;
  for (const scene::PerceivedVehicle& pv : in.others) {
    const auto it = std::find(ids_.begin(), ids_.end(), pv.id);
    int i = static_cast<int>(it - ids_.begin());
    if (it == ids_.end()) {
      i = admit(in, pv, d);
      if (i < 0) continue;
      fresh.push_back(i);
    } else {
      filter_.update(*scene_, i, pv.position, pv.speed_mps, dt);
    }
    if (params_.oracle || params_.told_within_m) {
      if (!pv.true_intention) throw InvalidInputError("oracle planner: the input lacks the vehicles' true intentions");
      // Limited foresight: told once within the distance of its stop line (s = 0 on every route).
      if (params_.oracle || filter_.approach_s_m(i) >= -*params_.told_within_m) {
        filter_.set_certain(i, static_cast<int>(*pv.true_intention));
      }
    }
  }
  replaced_ += d.vehicles_replaced;
  not_held_ += d.vehicles_not_held;
  sync_belief(in);
  shield_.observe();
  return fresh;
}

// 1b. The vehicles perceived but not held (capacity): the ego stops before a conflict region one
// of them could reach before the ego has cleared it (unheld_guard.h), a point the envelope holds
// the search, its policies and the shield to, as an owed stop.
void Planner::hold_for_unheld(const scene::Perception& in, PlannerDecision& d) {
  const std::optional<double> at = unheld_stop_at_s_m(*scene_, in, ids_, params_.unheld, params_.model.stop_margin_m);
  if (!at) return;
  d.held_for_unheld = true;
  scene_->set_stop_at(in.stop_at_s_m ? std::min(*in.stop_at_s_m, *at) : *at);
}

// 2. Moves the tree's root to the child of the real action and observation (or starts afresh).
void Planner::move_root(const scene::Perception& in, PlannerDecision& d) {
  if (last_action_ == pomdp::kNoAction) return;
  if (!params_.reuse_tree || slot_reused_) {  // a slot's states in the tree are another vehicle's
    reset_tree();
    return;
  }
  const Observation obs = make_observation(in);
  d.update = solver_->abt ? solver_->abt->update(last_action_, obs) : solver_->pomcp->update(last_action_, obs);
}

// 3. A vehicle that appeared is a model change: repaired in the kept tree (ABT), else the tree is rebuilt.
void Planner::repair(const std::vector<int>& fresh, PlannerDecision& d) {
  if (fresh.empty() || last_action_ == pomdp::kNoAction || !params_.reuse_tree || slot_reused_) return;
  if (!solver_->abt || !params_.repair_on_new_vehicle) {
    reset_tree();
    return;
  }
  const auto r0 = Clock::now();
  d.repair = solver_->abt->repair([&](const State& s) {
    pomdp::ChangeMask m = pomdp::kChangeNone;
    for (int i : fresh) m |= model_->change_for_new_vehicle(s, i);
    return m;
  });
  d.repair_ms = std::chrono::duration<double, std::milli>(Clock::now() - r0).count();
}

// 4. Searches within what is left of the budget; records the root's action values.
pomdp::Decision Planner::search(const pomdp::Budget& budget, Clock::time_point t0, PlannerDecision& d) {
  pomdp::Budget b = budget;
  if (b.time_ms > 0.0) {
    const double used = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    b.time_ms = std::max(0.05, b.time_ms - used - 1.5);  // kept for the safety shield and the answer
  }
  const pomdp::Decision sd = solver_->abt ? solver_->abt->search(b) : solver_->pomcp->search(b);
  d.stats = sd.stats;
  for (const auto& av : sd.stats.root_actions) {
    const ActionParts p = model_->decode(av.action);
    d.root_actions.push_back({p.accel_mps2, p.turn, av.visits, av.q});
  }
  return sd;
}

// The search's action, or the fallback's when the search has nothing to go on.
pomdp::Action Planner::recommendation(const pomdp::Decision& sd, PlannerDecision& d) const {
  std::uint64_t best_visits = 0;
  for (const auto& av : sd.stats.root_actions) {
    if (av.action == sd.action) best_visits = av.visits;
  }
  if (sd.status != pomdp::SearchStatus::kOk || sd.action == pomdp::kNoAction) {
    d.fallback = true;
    d.fallback_reason = std::string("search: ") + std::string(pomdp::to_string(sd.status));
  } else if (best_visits == 0) {
    d.fallback = true;
    d.fallback_reason = "search: no iteration reached the root's actions";
  }
  const pomdp::Action act = d.fallback ? shield_.fallback_action() : sd.action;
  const ActionParts sp = model_->decode(act);
  d.search_accel_mps2 = sp.accel_mps2;
  d.search_turn = sp.turn;
  return act;
}

// 5a. Comfort hysteresis: of the root actions as good as the best within accel_hysteresis (same
// turn flag), the one whose acceleration, as the ego will carry it out, is nearest the last one.
pomdp::Action Planner::hysteresis(pomdp::Action act, const pomdp::Decision& sd) const {
  if (!(params_.accel_hysteresis > 0.0) || last_action_ == pomdp::kNoAction) return act;
  const ActionParts best = model_->decode(act);
  const double last_accel = model_->decode(last_action_).accel_mps2;
  double q_best = 0.0;
  for (const auto& av : sd.stats.root_actions) {
    if (av.action == act) q_best = av.q;
  }
  // Braking at a standstill is holding, a command above a speed cap is the cap (canonical_action).
  const State now = shield_.base_state();
  auto carried_out = [&](pomdp::Action x) { return model_->decode(model_->canonical_action(now, x)).accel_mps2; };
  double nearest = std::abs(carried_out(act) - last_accel);
  pomdp::Action chosen = act;
  for (const auto& av : sd.stats.root_actions) {
    if (av.visits == 0 || av.q < q_best - params_.accel_hysteresis) continue;
    if (model_->decode(av.action).turn != best.turn) continue;
    const double gap = std::abs(carried_out(av.action) - last_accel);
    if (gap < nearest - 1e-9) {
      nearest = gap;
      chosen = av.action;
    }
  }
  return chosen;
}

// 5b. Delayed commitment: a turn becomes the same acceleration without turning while an intention
// is unresolved (unless the way is clear whatever every vehicle intends), or when waiting
// uncommitted is worth within commit_tolerance; waiting keeps every later CTP open.
pomdp::Action Planner::delay_commitment(pomdp::Action act, const pomdp::Decision& sd) const {
  if (!model_->decode(act).turn) return act;
  const pomdp::Action straight_on = act - static_cast<pomdp::Action>(params_.model.num_accels());
  double q_turn = 0.0;
  const pomdp::ActionValue* keep = nullptr;
  for (const auto& av : sd.stats.root_actions) {
    if (av.action == act) q_turn = av.q;
    if (av.action == straight_on && av.visits > 0) keep = &av;
  }
  bool unresolved = false;
  for (int i = 0; i < filter_.size(); ++i) {
    const auto& p = filter_.track(i).p;
    unresolved = unresolved || std::max({p[0], p[1], p[2]}) < params_.commit.min_belief;
  }
  if (unresolved && !shield_.clear_whatever_intended(act)) act = straight_on;
  if (keep != nullptr && keep->q >= q_turn - params_.commit.tolerance) act = straight_on;
  return act;
}

// 5c. Path choice at the road-geometry CTP (path_choice.h): an uncommitted ego about to run past
// it turns onto it instead when waiting there is expected to be no slower than at a later CTP.
pomdp::Action Planner::keep_road_geometry(pomdp::Action act) const {
  const auto& margin = params_.commit.road_geometry_margin_s;
  if (!margin || scene_->num_paths() < 2 || scene_->ego_path(0).turn_s_m > 1e-9) return act;
  const State base = shield_.base_state();
  if (base.path >= 0 || model_->decode(act).turn || base.ego_s_m > 0.0) return act;
  if (base.ego_s_m + model_->ego_motion(base, act).ds_m <= 0.0) return act;  // not past it this step: decided later
  const RoadGeometryChoice c = road_geometry_choice(*model_, filter_, base, params_.shield.min_prob, params_.shield.hypotheses,
                                                    2 * params_.model.heuristic_steps);
  if (c.road_geometry_s > c.later_s + *margin) return act;
  return act + static_cast<pomdp::Action>(params_.model.num_accels());
}

// 7. The command as the ego carries it out, the committed path and the beliefs; the tree follows
// the action actually taken.
void Planner::record(pomdp::Action act, const scene::Perception& in, Clock::time_point t0, PlannerDecision& d) {
  // Of the commands that move the ego alike (braking at a standstill, more than a speed cap
  // allows), the one the tree knows: the report says what the vehicle will do.
  act = model_->canonical_action(shield_.base_state(), act);
  shield_.executed(act, d.no_safe_action);
  const ActionParts parts = model_->decode(act);
  d.accel_mps2 = parts.accel_mps2;
  d.emergency_brake = parts.emergency;
  d.turn = parts.turn && in.ego_path < 0 && scene_->num_paths() > 1;
  d.path = scene_->num_paths() == 1 ? 0 : (in.ego_path >= 0 ? in.ego_path : (d.turn ? model_->commit_path(in.ego_s_m) : -1));
  for (int i = 0; i < filter_.size(); ++i) {
    d.vehicle_ids.push_back(ids_[static_cast<std::size_t>(i)]);
    d.beliefs.push_back(filter_.track(i).p);
  }
  last_action_ = parts.emergency ? act : model_->encode(model_->accel_index(d.accel_mps2), d.turn);
  ++step_;
  d.iterations = d.stats.iterations;
  d.planning_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

PlannerDecision Planner::step(const scene::Perception& in, const pomdp::Budget& budget) {
  budget.validate();
  const auto t0 = Clock::now();
  PlannerDecision d;
  // A stop owed at a line limits what the model lets the ego do (its envelope), in the search, the
  // policies and the shield alike.
  scene_->set_stop_at(in.stop_at_s_m);
  const std::vector<int> fresh = observe(in, d);
  hold_for_unheld(in, d);
  move_root(in, d);
  repair(fresh, d);
  const pomdp::Decision sd = search(budget, t0, d);
  pomdp::Action act = recommendation(sd, d);
  if (!d.fallback) act = keep_road_geometry(delay_commitment(hysteresis(act, sd), sd));
  std::optional<Clock::time_point> deadline;
  if (budget.time_ms > 0.0) deadline = t0 + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double, std::milli>(budget.time_ms));
  // 6. The safety shield.
  const ShieldVerdict v = shield_.enforce(act, sd.stats.root_actions, last_action_, deadline);
  d.shielded = v.shielded();
  d.override_rule = v.rule;
  d.no_safe_action = v.no_safe_action;
  d.safe_share = v.safe_share;
  record(v.action, in, t0, d);
  return d;
}

}  // namespace ctp::leftturn
