#include "ctp/leftturn/planner.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "ctp/common/error.h"
#include "ctp/pomdp/abt.h"
#include "ctp/pomdp/pomcp.h"

namespace ctp::lt {

pomdp::AbtParams PlannerParams::default_abt() {
  pomdp::AbtParams p;
  p.ucb_c = 1.0e6;        // rewards span +-4e6: exploration in the same units
  p.max_depth = 12;       // 6 s of tree; the heuristic looks further
  p.min_particles = 300;
  // The visit-weighted mean: the max over actions of sampled Q is biased upwards at thinly visited
  // nodes of a mixed belief (a lucky pair of samples of the benign intentions looks like a safe plan).
  p.estimator = pomdp::ValueEstimator::kMean;
  p.max_replenish_attempts = 20000;
  // The solver's incremental reclaim: each update moves a bounded share of the kept histories.
  // With the whole-tree compaction (kAmortised, the planner's mode until then) bench_planner's
  // one-vehicle decisions at 500 and 1000 ms still overran by up to 100 and 57 ms late in the
  // episode, when every history stays under the new root; with this mode every p99 was below the budget
  // (docs/planner.md, `abt.prune`).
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

void PlannerParams::validate() const {
  model.validate();
  filter.validate();
  abt.validate();
  pomcp.validate();
  if (!(ego_size.length_m > 0.0 && ego_size.width_m > 0.0)) throw InvalidInputError("planner.ego_size: expected > 0");
  if (!(accel_hysteresis >= 0.0)) throw InvalidInputError("planner.accel_hysteresis: expected >= 0 (reward units)");
  if (!(commit_tolerance >= 0.0)) throw InvalidInputError("planner.commit_tolerance: expected >= 0 (reward units)");
  if (!(commit_min_belief >= 0.0 && commit_min_belief <= 1.0))
    throw InvalidInputError("planner.commit_min_belief: expected a probability in [0, 1]");
  if (!(shield_min_prob >= 0.0 && shield_min_prob < 1.0))
    throw InvalidInputError("planner.shield_min_prob: expected a probability in [0, 1)");
  if (!(shield_slowing_mps2 >= 0.0 && shield_slowing_mps2 <= 10.0))
    throw InvalidInputError("planner.shield_slowing_mps2: expected 0 (off) to 10 m/s^2");
  if (!(shield_slowing_floor_mps >= 0.0 && shield_slowing_floor_mps <= 40.0)) {
    throw InvalidInputError("planner.shield_slowing_floor_mps: expected 0 to 40 m/s");
  }
  if (told_within_m) {
    if (!(*told_within_m >= 0.0 && *told_within_m <= 1000.0)) throw InvalidInputError("planner.told_within_m: expected 0 to 1000 m");
    if (oracle) throw InvalidInputError("planner.told_within_m: an oracle is told every intention already (oracle: true)");
  }
  if (!(shield_speeding_mps2 >= 0.0 && shield_speeding_mps2 <= 10.0))
    throw InvalidInputError("planner.shield_speeding_mps2: expected 0 (off) to 10 m/s^2");
  if (!(shield_speeding_gain_mps >= 0.0 && shield_speeding_gain_mps <= 40.0))
    throw InvalidInputError("planner.shield_speeding_gain_mps: expected 0 to 40 m/s");
  if (shield_hypotheses < 0 || shield_hypotheses > 729)
    throw InvalidInputError("planner.shield_hypotheses: expected 0 to 729 (joint intention hypotheses)");
}

SpeedLimits speed_limits(const ModelParams& m) { return {m.lateral_accel_max_mps2, 3.0, m.max_speed_mps}; }

struct Planner::Solver {
  std::unique_ptr<pomdp::Abt<Model>> abt;
  std::unique_ptr<pomdp::Pomcp<Model>> pomcp;
};

Planner::Planner(const ix::Intersection& intersection, PlannerParams params)
    : params_(std::move(params)), filter_(params_.filter), solver_(std::make_unique<Solver>()) {
  params_.validate();
  scene_ = std::make_unique<Scene>(intersection, params_.paths, params_.ego_size, speed_limits(params_.model),
                                   params_.model.safe_distance_m + 0.3);
  if (params_.precompute_lanes) scene_->precompute_lanes();
  model_ = std::make_unique<Model>(*scene_, params_.model, &belief_);
  if (params_.solver == SolverKind::abt) {
    solver_->abt = std::make_unique<pomdp::Abt<Model>>(*model_, params_.abt, params_.seed);
    solver_->abt->reserve(params_.reserve_history_steps);
  } else {
    solver_->pomcp = std::make_unique<pomdp::Pomcp<Model>>(*model_, params_.pomcp, params_.seed);
  }
}

Planner::~Planner() = default;

void Planner::sync_belief(const PlannerInput& in) {
  belief_.step = step_;
  belief_.ego_s_m = in.ego_s_m;
  belief_.ego_v_mps = in.ego_v_mps;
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

Observation Planner::make_observation(const PlannerInput& in) const {
  Observation o;
  o.ego_path = static_cast<std::int8_t>(scene_->num_paths() == 1 ? 0 : in.ego_path);
  o.n_others = static_cast<std::uint8_t>(scene_->num_others());
  for (const PerceivedVehicle& pv : in.others) {
    const auto it = std::find(ids_.begin(), ids_.end(), pv.id);
    const auto i = static_cast<std::size_t>(it - ids_.begin());
    o.others[i] = {pv.position.x, pv.position.y, pv.speed_mps, filter_.approach_s_m(static_cast<int>(i)) >= 0.0};
  }
  return o;
}

pomdp::Action Planner::fallback_action() const {
  const IntentionMask m = plausible();
  return model_->yield_action(base_state(), &m);
}

State Planner::base_state() const {
  // Each vehicle at its plausible intention whose conflict with the ego comes first (the worst case).
  pomdp::Rng rng(0);
  State s = model_->sample_initial(rng);
  const int path = model_->wait_path(s);
  for (int i = 0; i < filter_.size(); ++i) {
    const VehicleTrack& t = filter_.track(i);
    auto worst = static_cast<std::size_t>(std::max_element(t.p.begin(), t.p.end()) - t.p.begin());
    double earliest = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < static_cast<std::size_t>(kIntentions); ++k) {
      if (t.p[k] < params_.shield_min_prob) continue;
      for (const auto& c : scene_->other(i).conflicts[static_cast<std::size_t>(path)][k]) {
        if (c.ego_s.begin_m < earliest) {
          earliest = c.ego_s.begin_m;
          worst = k;
        }
      }
    }
    s.others[static_cast<std::size_t>(i)] = {static_cast<float>(t.s_m[worst]), static_cast<float>(t.v_mps),
                                             static_cast<std::uint8_t>(worst)};
  }
  return s;
}

IntentionMask Planner::plausible() const {
  IntentionMask m{};
  for (int i = 0; i < filter_.size(); ++i) {
    const VehicleTrack& t = filter_.track(i);
    for (int k = 0; k < kIntentions; ++k) {
      if (t.p[static_cast<std::size_t>(k)] >= params_.shield_min_prob) m[static_cast<std::size_t>(i)] |= static_cast<std::uint8_t>(1U << k);
    }
  }
  return m;
}

std::vector<Planner::Hypothesis> Planner::hypotheses() const {
  // Grown vehicle by vehicle, keeping the most probable partial hypotheses (a beam), so that the
  // work stays bounded with many unresolved vehicles.
  const auto cap = static_cast<std::size_t>(std::max(params_.shield_hypotheses, 1));
  const State base = base_state();
  std::vector<Hypothesis> hs(1);
  hs[0].state = base;
  hs[0].p = 1.0;
  for (int i = 0; i < filter_.size(); ++i) {
    const VehicleTrack& t = filter_.track(i);
    double total = 0.0;
    for (int k = 0; k < kIntentions; ++k) {
      if (t.p[static_cast<std::size_t>(k)] >= params_.shield_min_prob) total += t.p[static_cast<std::size_t>(k)];
    }
    std::vector<Hypothesis> next;
    for (const Hypothesis& h : hs) {
      for (int k = 0; k < kIntentions; ++k) {
        const double pk = t.p[static_cast<std::size_t>(k)];
        if (pk < params_.shield_min_prob) continue;
        Hypothesis g = h;
        g.mask[static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(1U << k);
        g.state.others[static_cast<std::size_t>(i)] = {static_cast<float>(t.s_m[static_cast<std::size_t>(k)]),
                                                      static_cast<float>(t.v_mps), static_cast<std::uint8_t>(k)};
        g.p = h.p * pk / total;
        next.push_back(g);
      }
    }
    std::stable_sort(next.begin(), next.end(), [](const Hypothesis& x, const Hypothesis& y) { return x.p > y.p; });
    if (next.size() > cap) next.resize(cap);
    hs = std::move(next);
  }
  return hs;
}

double Planner::safe_share(pomdp::Action a, const std::vector<Hypothesis>& hs, std::vector<pomdp::Action>& plan,
                           std::vector<pomdp::Action>* best_plan) const {
  // The ego's plan may depend neither on which hypothesis is true nor on how the other vehicles
  // move: after `a`, the yielding policy against every plausible intention at once, or the going
  // policy, each as computed under each motion (constant speed; slowing, speeding up, if on). A plan counts a
  // hypothesis as safe only if it survives it under every motion: a vehicle that holds its speed
  // now may still slow later, so the ego cannot count on learning the motion and switching plans.
  // The best plan's share counts.
  const int steps = params_.model.heuristic_steps;
  plan.resize(static_cast<std::size_t>(steps) + 1);
  const IntentionMask all = plausible();
  const State base = base_state();
  const Motions m = motions();
  const std::size_t nm = m.n;
  double total = 0.0;
  for (const Hypothesis& h : hs) total += h.p;
  if (!(total > 0.0)) return 0.0;
  double best = 0.0;
  for (bool go : {false, true}) {
    for (std::size_t jp = 0; jp < nm; ++jp) {
      const int n = model_->continuation(base, a, all, steps, go, plan.data(), m[jp]);
      double safe = 0.0;
      for (const Hypothesis& h : hs) {
        bool ok = true;
        for (std::size_t j = 0; j < nm && ok; ++j) ok = model_->survives(h.state, plan.data(), n, h.mask, m[j]);
        if (ok) safe += h.p;
      }
      if (safe / total > best || (best_plan != nullptr && best_plan->empty())) {
        best = safe / total;
        if (best_plan != nullptr) best_plan->assign(plan.begin(), plan.begin() + n);
      }
      if (best >= 1.0) return 1.0;
    }
  }
  return best;
}

Planner::Motions Planner::motions() const {
  Motions out;
  out.m[out.n++] = nullptr;  // constant speed
  if (params_.shield_slowing_mps2 > 0.0) out.m[out.n++] = &slowing_;
  if (params_.shield_speeding_mps2 > 0.0 && params_.shield_speeding_gain_mps > 0.0) out.m[out.n++] = &speeding_;
  return out;
}

bool Planner::holds(MotionCheck check, pomdp::Action a) const {
  const State base = base_state();
  const IntentionMask mask = plausible();
  for (const OtherMotion* m : motions()) {
    if (!(model_.get()->*check)(base, a, mask, params_.model.heuristic_steps, m)) return false;
  }
  return true;
}

void Planner::set_executed(double accel_mps2, bool turn) {
  last_action_ = model_->canonical_action(base_state(), model_->encode(model_->accel_index(accel_mps2), turn));
}

PlannerDecision Planner::step(const PlannerInput& in, const pomdp::Budget& budget) {
  budget.validate();
  const auto t0 = std::chrono::steady_clock::now();
  PlannerDecision d;
  const double dt = params_.model.step_s;
  // 1. Fold the observation into the intention filter; register new vehicles.
  std::vector<int> fresh;
  for (const PerceivedVehicle& pv : in.others) {
    const auto it = std::find(ids_.begin(), ids_.end(), pv.id);
    if (it == ids_.end()) {
      const int i = scene_->add_vehicle(pv.approach, pv.lane, pv.size);
      ids_.push_back(pv.id);
      filter_.add(*scene_, i, pv.position, pv.speed_mps, scene_->other(i).prior);
      scene_->set_appearance(i, step_, filter_.approach_s_m(i), pv.speed_mps, filter_.track(i).p);
      fresh.push_back(i);
    } else {
      filter_.update(*scene_, static_cast<int>(it - ids_.begin()), pv.position, pv.speed_mps, dt);
    }
    if (params_.oracle || params_.told_within_m) {
      if (!pv.true_intention) throw InvalidInputError("oracle planner: the input lacks the vehicles' true intentions");
      const auto i = static_cast<int>(std::find(ids_.begin(), ids_.end(), pv.id) - ids_.begin());
      // Limited foresight: told once within the distance of its stop line (s = 0 on every route).
      if (params_.oracle || filter_.approach_s_m(i) >= -*params_.told_within_m) {
        filter_.set_certain(i, static_cast<int>(*pv.true_intention));
      }
    }
  }
  sync_belief(in);
  {
    const State now = base_state();
    slowing_ = OtherMotion::slowing(now, params_.shield_slowing_mps2, params_.shield_slowing_floor_mps);
    speeding_ = OtherMotion::speeding(now, params_.shield_speeding_mps2, params_.shield_speeding_gain_mps);
  }
  // 2. Move the tree's root to the child of the real action and observation.
  const bool first = last_action_ == pomdp::kNoAction;
  if (!first && params_.reuse_tree) {
    const Observation obs = make_observation(in);
    d.update = solver_->abt ? solver_->abt->update(last_action_, obs) : solver_->pomcp->update(last_action_, obs);
  } else if (!first) {
    if (solver_->abt) solver_->abt->reset();
    if (solver_->pomcp) solver_->pomcp->reset();
  }
  // 3. A vehicle that appeared is a model change: repair the kept tree (ABT) or start afresh.
  if (!fresh.empty() && !first && params_.reuse_tree) {
    if (solver_->abt && params_.repair_on_new_vehicle) {
      const auto r0 = std::chrono::steady_clock::now();
      d.repair = solver_->abt->repair([&](const State& s) {
        pomdp::ChangeMask m = pomdp::kChangeNone;
        for (int i : fresh) m |= model_->change_for_new_vehicle(s, i);
        return m;
      });
      d.repair_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - r0).count();
    } else {
      if (solver_->abt) solver_->abt->reset();
      if (solver_->pomcp) solver_->pomcp->reset();
    }
  }
  // 4. Search within what is left of the budget.
  pomdp::Budget b = budget;
  if (b.time_ms > 0.0) {
    const double used = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    b.time_ms = std::max(0.05, b.time_ms - used - 1.5);  // kept for the safety shield and the answer
  }
  const pomdp::Decision sd = solver_->abt ? solver_->abt->search(b) : solver_->pomcp->search(b);
  d.stats = sd.stats;
  pomdp::Action act = sd.action;
  std::uint64_t best_visits = 0;
  for (const auto& av : sd.stats.root_actions) {
    const ActionParts p = model_->decode(av.action);
    d.root_actions.push_back({p.accel_mps2, p.turn, av.visits, av.q});
    if (av.action == act) best_visits = av.visits;
  }
  if (sd.status != pomdp::SearchStatus::kOk || act == pomdp::kNoAction) {
    d.fallback = true;
    d.fallback_reason = std::string("search: ") + std::string(pomdp::to_string(sd.status));
  } else if (best_visits == 0) {
    d.fallback = true;
    d.fallback_reason = "search: no iteration reached the root's actions";
  }
  if (d.fallback) act = fallback_action();
  {
    const ActionParts sp = model_->decode(act);
    d.search_accel_mps2 = sp.accel_mps2;
    d.search_turn = sp.turn;
  }
  if (!d.fallback && params_.accel_hysteresis > 0.0 && last_action_ != pomdp::kNoAction) {
    const ActionParts best = model_->decode(act);
    const double last_accel = model_->decode(last_action_).accel_mps2;
    double q_best = 0.0;
    for (const auto& av : sd.stats.root_actions) {
      if (av.action == act) q_best = av.q;
    }
    // Accelerations as the ego will carry them out (canonical_action): braking at a standstill is
    // holding, a command above a speed cap is the cap.
    const State now = base_state();
    auto carried_out = [&](pomdp::Action x) { return model_->decode(model_->canonical_action(now, x)).accel_mps2; };
    double nearest = std::abs(carried_out(act) - last_accel);
    for (const auto& av : sd.stats.root_actions) {
      if (av.visits == 0 || av.q < q_best - params_.accel_hysteresis) continue;
      const ActionParts p = model_->decode(av.action);
      if (p.turn != best.turn) continue;
      const double gap = std::abs(carried_out(av.action) - last_accel);
      if (gap < nearest - 1e-9) {
        nearest = gap;
        act = av.action;
      }
    }
  }
  if (!d.fallback && model_->decode(act).turn) {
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
      unresolved = unresolved || std::max({p[0], p[1], p[2]}) < params_.commit_min_belief;
    }
    // While an intention is unresolved, commit only if the way is clear whatever every vehicle
    // intends (going first); otherwise wait uncommitted, which keeps every later CTP open.
    if (unresolved && !holds(&Model::clear_to_go, act)) act = straight_on;
    if (keep != nullptr && keep->q >= q_turn - params_.commit_tolerance) act = straight_on;
  }
  if (params_.safety_shield && !is_safe(act)) {
    // The best safe action by the search's estimates; else the fallback; else the hardest braking.
    std::vector<std::pair<double, pomdp::Action>> ranked;
    for (const auto& av : sd.stats.root_actions) {
      if (av.visits > 0 && av.action != act) ranked.emplace_back(av.q, av.action);
    }
    std::sort(ranked.begin(), ranked.end(), [](const auto& x, const auto& y) { return x.first > y.first; });
    pomdp::Action chosen = pomdp::kNoAction;
    for (const auto& [q, cand] : ranked) {
      if (is_safe(cand)) {
        chosen = cand;
        break;
      }
    }
    // Nothing safe for every plausible intention: the action safe under the largest share of the
    // belief (ties: the search's order); failing that, the yielding policy against all of them
    // (it keeps going to clear a region it can no longer stop before).
    if (chosen == pomdp::kNoAction) {
      d.no_safe_action = true;
      d.safe_share = 0.0;
      if (params_.shield_hypotheses > 0) {
        const std::vector<Hypothesis> hs = hypotheses();
        const pomdp::Action rule = fallback_action();
        ranked.emplace_back(-std::numeric_limits<double>::infinity(), rule);  // considered last
        ranked.emplace_back(-std::numeric_limits<double>::infinity(), act);
        // In the search's order, so that a deadline reached part way keeps the likeliest good one.
        const auto deadline = t0 + std::chrono::duration<double, std::milli>(budget.time_ms);
        // The next action of the plan chosen at the last decision comes first: a plan is given up
        // only for one with a larger share, not for another of the same share (alternating
        // between a yielding and a going plan of equal share leaves the ego in the way of both).
        if (trapped_plan_.size() > 1 && trapped_plan_[0] == last_action_) {
          ranked.emplace(ranked.begin(), std::numeric_limits<double>::infinity(), trapped_plan_[1]);
        }
        double best = 0.0;
        std::vector<pomdp::Action> plan, cand_plan, best_plan;
        for (const auto& [q, cand] : ranked) {
          if (budget.time_ms > 0.0 && chosen != pomdp::kNoAction && std::chrono::steady_clock::now() >= deadline) break;
          cand_plan.clear();
          const double share = safe_share(cand, hs, plan, &cand_plan);
          if (share > best + 1e-12) {
            best = share;
            chosen = cand;
            best_plan.swap(cand_plan);
          }
        }
        d.safe_share = best;
        trapped_plan_.swap(best_plan);
      }
    }
    if (chosen == pomdp::kNoAction) chosen = fallback_action();
    act = chosen;
    d.shielded = true;
  }
  if (!d.no_safe_action) trapped_plan_.clear();
  // Of the commands that move the ego alike (braking at a standstill, more than a speed cap
  // allows), the one the tree knows: the report says what the vehicle will do.
  act = model_->canonical_action(base_state(), act);
  if (!trapped_plan_.empty()) trapped_plan_[0] = act;  // the plan's first action, as executed
  const ActionParts parts = model_->decode(act);
  d.accel_mps2 = parts.accel_mps2;
  d.turn = parts.turn && in.ego_path < 0 && scene_->num_paths() > 1;
  d.path = scene_->num_paths() == 1 ? 0 : (in.ego_path >= 0 ? in.ego_path : (d.turn ? model_->commit_path(in.ego_s_m) : -1));
  for (int i = 0; i < filter_.size(); ++i) {
    d.vehicle_ids.push_back(ids_[static_cast<std::size_t>(i)]);
    d.beliefs.push_back(filter_.track(i).p);
  }
  // The tree must follow the action actually taken (the fallback's, if it decided).
  last_action_ = model_->encode(model_->accel_index(d.accel_mps2), d.turn);
  ++step_;
  d.total_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return d;
}

}  // namespace ctp::lt
