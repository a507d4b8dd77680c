#include "ctp/leftturn/shield.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "ctp/leftturn/policies.h"
#include "ctp/scene/kinematics.h"

namespace ctp::leftturn {

bool avoidable(const Model& m, const State& s, pomdp::Action a, const IntentionMask& mask, int steps,
               const OtherMotion* motion) {
  Model::Proximity near;  // one chain of steps: its clearance checks remembered (the same results)
  State x = m.move(s, a, &mask, motion, near);
  for (int k = 0; k < steps && x.status == Status::running; ++k) x = m.move(x, yield_action(m, x, &mask), &mask, motion, near);
  return x.status != Status::collision;
}

int continuation(const Model& m, const State& s, pomdp::Action a, const IntentionMask& mask, int steps, bool go,
                 pomdp::Action* plan, const OtherMotion* motion) {
  int n = 0;
  plan[n++] = a;
  Model::Proximity near;
  State x = m.move(s, a, &mask, motion, near);
  for (int k = 0; k < steps && x.status == Status::running; ++k) {
    const pomdp::Action next = go ? go_action(m, x) : yield_action(m, x, &mask);
    plan[n++] = next;
    x = m.move(x, next, &mask, motion, near);
  }
  return n;
}

bool survives(const Model& m, const State& s, const pomdp::Action* plan, int n, const IntentionMask& mask,
              const OtherMotion* motion) {
  Model::Proximity near;
  State x = s;
  for (int k = 0; k < n && x.status == Status::running; ++k) x = m.move(x, plan[k], &mask, motion, near);
  return x.status != Status::collision;
}

bool clear_to_go(const Model& m, const State& s, pomdp::Action a, const IntentionMask& mask, int steps,
                 const OtherMotion* motion) {
  Model::Proximity near;
  State x = m.move(s, a, &mask, motion, near);
  for (int k = 0; k < steps && x.status == Status::running; ++k) x = m.move(x, go_action(m, x), &mask, motion, near);
  return x.status != Status::collision;
}

Shield::Shield(const Model& model, const IntentionFilter& filter, ShieldParams params)
    : model_(&model), filter_(&filter), params_(params) {}

void Shield::observe() {
  const State now = base_state();
  slowing_ = OtherMotion::slowing(now, params_.slowing_mps2, params_.slowing_floor_mps);
  speeding_ = speeding_motion(now);
}

OtherMotion Shield::speeding_motion(const State& now) const {
  const ShieldParams& p = params_;
  OtherMotion m;
  for (int i = 0; i < filter_->size(); ++i) {
    const auto u = static_cast<std::size_t>(i);
    const double v = now.others[u].v_mps;
    const double seen = filter_->track(i).a_mps2;
    double accel = 0.0;
    double limit = v;
    if (p.speeding_mps2 > 0.0 && p.speeding_gain_mps > 0.0) {
      accel = p.speeding_mps2;
      limit = v + p.speeding_gain_mps;
    }
    if (p.observed_accel_max_mps2 > 0.0 && seen >= std::max(p.observed_accel_min_mps2, 1e-9) && p.speeding_gain_mps > 0.0) {
      accel = std::max(accel, std::min(seen, p.observed_accel_max_mps2));
      limit = std::max(limit, v + p.speeding_gain_mps);
    }
    if (p.move_off_below_mps > 0.0 && p.move_off_mps2 > 0.0 && v < p.move_off_below_mps && p.move_off_to_mps > v) {
      accel = std::max(accel, p.move_off_mps2);
      limit = std::max(limit, p.move_off_to_mps);
    }
    m.accel_mps2[u] = accel;
    m.limit_mps[u] = limit;
  }
  return m;
}

State Shield::base_state() const {
  pomdp::Rng rng(0);
  State s = model_->sample_initial(rng);
  const int path = model_->wait_path(s);
  for (int i = 0; i < filter_->size(); ++i) {
    const VehicleTrack& t = filter_->track(i);
    auto worst = static_cast<std::size_t>(std::max_element(t.p.begin(), t.p.end()) - t.p.begin());
    double earliest = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < static_cast<std::size_t>(scene::kNumIntentions); ++k) {
      if (t.p[k] < params_.min_prob) continue;
      for (const auto& c : model_->scene().other(i).conflicts[static_cast<std::size_t>(path)][k]) {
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

IntentionMask Shield::plausible() const {
  IntentionMask m{};
  for (int i = 0; i < filter_->size(); ++i) {
    const VehicleTrack& t = filter_->track(i);
    for (int k = 0; k < scene::kNumIntentions; ++k) {
      if (t.p[static_cast<std::size_t>(k)] >= params_.min_prob) m[static_cast<std::size_t>(i)] |= static_cast<std::uint8_t>(1U << k);
    }
  }
  return m;
}

pomdp::Action Shield::fallback_action() const {
  const IntentionMask m = plausible();
  return yield_action(*model_, base_state(), &m);
}

Shield::Motions Shield::motions() const {
  Motions out;
  out.m[out.n++] = nullptr;  // constant speed
  if (params_.slowing_mps2 > 0.0) out.m[out.n++] = &slowing_;
  if (speeding_.moves_any(filter_->size())) out.m[out.n++] = &speeding_;
  return out;
}

bool Shield::holds(Check check, pomdp::Action a) const {
  const State base = base_state();
  const IntentionMask mask = plausible();
  for (const OtherMotion* m : motions()) {
    if (!check(*model_, base, a, mask, model_->params().heuristic_steps, m)) return false;
  }
  return true;
}

std::vector<JointHypothesis> joint_hypotheses(const IntentionFilter& filter, const State& base, double min_prob, int cap_in) {
  const auto cap = static_cast<std::size_t>(std::max(cap_in, 1));
  std::vector<JointHypothesis> hs(1);
  hs[0].state = base;
  hs[0].p = 1.0;
  for (int i = 0; i < filter.size(); ++i) {
    const VehicleTrack& t = filter.track(i);
    double total = 0.0;
    for (double pk : t.p) {
      if (pk >= min_prob) total += pk;
    }
    std::vector<JointHypothesis> next;
    for (const JointHypothesis& h : hs) {
      for (int k = 0; k < scene::kNumIntentions; ++k) {
        const double pk = t.p[static_cast<std::size_t>(k)];
        if (pk < min_prob) continue;
        JointHypothesis g = h;
        g.mask[static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(1U << k);
        g.state.others[static_cast<std::size_t>(i)] = {static_cast<float>(t.s_m[static_cast<std::size_t>(k)]),
                                                      static_cast<float>(t.v_mps), static_cast<std::uint8_t>(k)};
        g.p = h.p * pk / total;
        next.push_back(g);
      }
    }
    std::stable_sort(next.begin(), next.end(), [](const JointHypothesis& x, const JointHypothesis& y) { return x.p > y.p; });
    if (next.size() > cap) next.resize(cap);
    hs = std::move(next);
  }
  return hs;
}

std::vector<Shield::Hypothesis> Shield::hypotheses() const {
  return joint_hypotheses(*filter_, base_state(), params_.min_prob, params_.hypotheses);
}

double Shield::safe_share(pomdp::Action a) const {
  std::vector<pomdp::Action> plan;
  if (model_->emergency_action() != pomdp::kNoAction) return exact_share(a, plan, nullptr);
  return safe_share(a, hypotheses(), plan, nullptr);
}

double Shield::safe_share(pomdp::Action a, const std::vector<Hypothesis>& hs, std::vector<pomdp::Action>& plan,
                          std::vector<pomdp::Action>* best_plan) const {
  // The ego's plan may depend neither on which hypothesis is true nor on how the other vehicles
  // move: after `a`, the yielding policy against every plausible intention at once, or the going
  // policy, each as computed under each motion. A plan counts a hypothesis as safe only if it
  // survives it under every motion: a vehicle that holds its speed now may still slow later, so
  // the ego cannot count on learning the motion and switching plans. The best plan's share counts.
  const int steps = model_->params().heuristic_steps;
  plan.resize(static_cast<std::size_t>(steps) + 1);
  const IntentionMask all = plausible();
  const State base = base_state();
  const Motions m = motions();
  double total = 0.0;
  for (const Hypothesis& h : hs) total += h.p;
  if (!(total > 0.0)) return 0.0;
  double best = 0.0;
  for (bool go : {false, true}) {
    for (std::size_t jp = 0; jp < m.n; ++jp) {
      const int n = continuation(*model_, base, a, all, steps, go, plan.data(), m[jp]);
      double safe = 0.0;
      for (const Hypothesis& h : hs) {
        bool ok = true;
        for (std::size_t j = 0; j < m.n && ok; ++j) ok = survives(*model_, h.state, plan.data(), n, h.mask, m[j]);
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

namespace {
/// Calls f(c) for every conflict region of the ego's waiting path in `s` with a route `mask` allows
/// whose vehicle has still to cross it.
template <typename F>
void for_each_threat(const Model& m, const State& s, const IntentionMask& mask, F&& f) {
  const auto path = static_cast<std::size_t>(m.wait_path(s));
  for (int i = 0; i < m.scene().num_others(); ++i) {
    const OtherState o = m.vehicle(s, i);
    for (std::size_t k = 0; k < static_cast<std::size_t>(scene::kNumIntentions); ++k) {
      if ((mask[static_cast<std::size_t>(i)] & (1U << k)) == 0) continue;
      for (const intersection::ConflictRegion& c : m.scene().other(i).conflicts[path][k]) {
        if (o.s_m < c.other_s.end_m) f(c);
      }
    }
  }
}
}  // namespace

bool Shield::keeps_options(pomdp::Action a) const {
  const double brake = params_.keep_options_brake_mps2;
  if (!params_.enabled || !(brake > 0.0) || filter_->size() == 0) return true;
  const State base = base_state();
  const IntentionMask mask = plausible();
  const State x = model_->move(base, a, &mask, nullptr);
  if (x.status != Status::running) return true;  // a collision is the safety check's to judge
  double first = std::numeric_limits<double>::infinity();
  for_each_threat(*model_, base, mask, [&](const intersection::ConflictRegion& c) {
    if (c.ego_s.begin_m > base.ego_s_m) first = std::min(first, c.ego_s.begin_m);
  });
  if (!std::isfinite(first)) return true;
  const double stop_m = scene::stopping_distance({x.ego_v_mps, x.ego_a_mps2}, brake, model_->params().jerk_mps3);
  if (x.ego_s_m + stop_m <= first - model_->params().stop_margin_m + 1e-6) return true;
  return clear_whatever_intended(a);
}

namespace {
/// True if the ego in `s` is inside a conflict region of a route `mask` allows whose vehicle has
/// still to cross it.
bool inside_threat(const Model& m, const State& s, const IntentionMask& mask) {
  bool inside = false;
  for_each_threat(m, s, mask, [&](const intersection::ConflictRegion& c) {
    inside = inside || (s.ego_s_m > c.ego_s.begin_m && s.ego_s_m < c.ego_s.end_m);
  });
  return inside;
}
}  // namespace

bool Shield::inside_threatened_region() const { return inside_threat(*model_, base_state(), plausible()); }

bool Shield::emergency_stop_safe() const {
  const pomdp::Action e = model_->emergency_action();
  if (e == pomdp::kNoAction) return false;
  const std::vector<pomdp::Action> plan(static_cast<std::size_t>(model_->params().heuristic_steps) + 1, e);
  const State base = base_state();
  const IntentionMask mask = plausible();
  for (const OtherMotion* m : motions()) {
    if (!survives(*model_, base, plan.data(), static_cast<int>(plan.size()), mask, m)) return false;
  }
  return true;
}

ShieldVerdict Shield::enforce(pomdp::Action act, std::span<const pomdp::ActionValue> root, pomdp::Action last_action,
                              std::optional<Clock::time_point> deadline) {
  if (!params_.enabled) return {act, false, 1.0};
  if (is_safe(act) && keeps_options(act)) return {act, false, 1.0};
  return replace(act, root, last_action, deadline);
}

ShieldVerdict Shield::replace(pomdp::Action act, std::span<const pomdp::ActionValue> root, pomdp::Action last_action,
                              std::optional<Clock::time_point> deadline) {
  using scene::Override;
  const bool act_safe = is_safe(act);
  // Inside another vehicle's path: clear it if that is safe whatever every vehicle intends.
  if (params_.clear_region && inside_threatened_region()) {
    const pomdp::Action go = go_action(*model_, base_state());
    if (go != act && is_safe(go) && clear_whatever_intended(go)) return {go, false, 1.0, Override::clear_region};
  }
  // The safe actions by the search's estimates, those that keep the option to yield first.
  std::vector<std::pair<double, pomdp::Action>> ranked;
  for (const auto& av : root) {
    if (av.visits > 0 && av.action != act) ranked.emplace_back(av.q, av.action);
  }
  std::sort(ranked.begin(), ranked.end(), [](const auto& x, const auto& y) { return x.first > y.first; });
  std::vector<char> safe(ranked.size());
  for (std::size_t j = 0; j < ranked.size(); ++j) safe[j] = is_safe(ranked[j].second) ? 1 : 0;
  for (std::size_t j = 0; j < ranked.size(); ++j) {
    if (safe[j] != 0 && keeps_options(ranked[j].second)) {
      return {ranked[j].second, false, 1.0, act_safe ? Override::keep_options : Override::unsafe};
    }
  }
  if (act_safe) return {act, false, 1.0};  // no safe action keeps the option: the rule cannot hold
  for (std::size_t j = 0; j < ranked.size(); ++j) {
    if (safe[j] != 0) return {ranked[j].second, false, 1.0, Override::unsafe};
  }
  // No comfortable action is safe with a yielding continuation: braking at the physical limit,
  // or going on to clear the way, whichever is safe; with both, clearing when the stop would leave
  // the ego in another vehicle's path.
  if (const std::optional<ShieldVerdict> v = physical_limit(ranked, act)) {
    trapped_plan_.clear();
    return *v;
  }
  ShieldVerdict v{pomdp::kNoAction, true, 0.0, Override::best_share};
  if (params_.hypotheses > 0) v = best_share(std::move(ranked), act, last_action, deadline);
  // Failing that, the yielding policy against all of them (it keeps going to clear a region it
  // can no longer stop before).
  if (v.action == pomdp::kNoAction) {
    v.action = fallback_action();
    v.rule = Override::fallback;
  }
  return v;
}

std::optional<ShieldVerdict> Shield::physical_limit(const std::vector<std::pair<double, pomdp::Action>>& ranked,
                                                    pomdp::Action act) const {
  using scene::Override;
  const pomdp::Action e = model_->emergency_action();
  if (e == pomdp::kNoAction) return std::nullopt;  // the paper's car: no braking beyond the comfortable
  const bool stop_safe = emergency_stop_safe();
  // Where the stop would leave the ego: in the path of a vehicle that has still to pass?
  const State base = base_state();
  const IntentionMask mask = plausible();
  State stop = base;
  for (int k = 0; k <= model_->params().heuristic_steps && stop.status == Status::running && stop.ego_v_mps > 0.0; ++k) {
    stop = model_->move(stop, e, &mask, nullptr);
  }
  const bool stop_in_path = stop.status != Status::running || inside_threat(*model_, stop, mask);
  if (stop_safe && !stop_in_path) return ShieldVerdict{e, false, 1.0, Override::emergency};
  // Clearing: an action after which the going policy keeps clear of every vehicle whatever it
  // intends, under every motion; the going policy's own action first, then the search's order.
  std::vector<pomdp::Action> order{go_action(*model_, base)};
  for (const auto& qa : ranked) order.push_back(qa.second);
  order.push_back(act);
  for (const pomdp::Action a : order) {
    if (clear_whatever_intended(a)) return ShieldVerdict{a, false, 1.0, Override::clear_region};
  }
  if (stop_safe) return ShieldVerdict{e, false, 1.0, Override::emergency};
  return std::nullopt;
}

double Shield::factored_share(const State& base, const pomdp::Action* plan, int n) const {
  const Motions ms = motions();
  double share = 1.0;
  for (int i = 0; i < filter_->size() && share > 0.0; ++i) {
    const VehicleTrack& t = filter_->track(i);
    const auto u = static_cast<std::size_t>(i);
    double total = 0.0;
    double safe = 0.0;
    for (int k = 0; k < scene::kNumIntentions; ++k) {
      const double pk = t.p[static_cast<std::size_t>(k)];
      if (pk < params_.min_prob) continue;
      total += pk;
      IntentionMask one{};
      one[u] = static_cast<std::uint8_t>(1U << k);
      State x = base;
      x.others[u] = {static_cast<float>(t.s_m[static_cast<std::size_t>(k)]), static_cast<float>(t.v_mps), static_cast<std::uint8_t>(k)};
      bool ok = true;
      for (std::size_t j = 0; j < ms.n && ok; ++j) ok = survives(*model_, x, plan, n, one, ms[j]);
      if (ok) safe += pk;
    }
    if (total > 0.0) share *= safe / total;
  }
  return share;
}

double Shield::exact_share(pomdp::Action a, std::vector<pomdp::Action>& plan, std::vector<pomdp::Action>* best_plan) const {
  const int steps = model_->params().heuristic_steps;
  plan.resize(static_cast<std::size_t>(steps) + 1);
  const IntentionMask all = plausible();
  const State base = base_state();
  const Motions m = motions();
  double best = 0.0;
  auto weigh = [&](int n) {
    const double share = factored_share(base, plan.data(), n);
    if (share > best || (best_plan != nullptr && best_plan->empty())) {
      best = share;
      if (best_plan != nullptr) best_plan->assign(plan.begin(), plan.begin() + n);
    }
  };
  // The plan as continuation() builds it, but not cut short where some route would collide: every
  // vehicle is weighed over the whole plan.
  const IntentionMask none{};
  auto build = [&](bool go, const OtherMotion* motion) {
    int n = 0;
    plan[static_cast<std::size_t>(n++)] = a;
    State x = model_->move(base, a, &none, motion);
    for (int k = 0; k < steps && x.status == Status::running; ++k) {
      const pomdp::Action next = go ? go_action(*model_, x) : yield_action(*model_, x, &all);
      plan[static_cast<std::size_t>(n++)] = next;
      x = model_->move(x, next, &none, motion);
    }
    return n;
  };
  if (a == model_->emergency_action()) {  // braking at the limit to a stop, and holding, first
    std::fill(plan.begin(), plan.end(), a);
    weigh(static_cast<int>(plan.size()));
  }
  for (bool go : {false, true}) {
    for (std::size_t jp = 0; jp < m.n && best < 1.0; ++jp) weigh(build(go, m[jp]));
  }
  return best;
}

ShieldVerdict Shield::best_share(std::vector<std::pair<double, pomdp::Action>> ranked, pomdp::Action act,
                                 pomdp::Action last_action, std::optional<Clock::time_point> deadline) {
  const std::vector<Hypothesis> hs = hypotheses();
  // The next action of the plan chosen at the last decision comes first: a plan is given up only
  // for one with a larger share, not for another of the same share (alternating between a
  // yielding and a going plan of equal share leaves the ego in the way of both). Then the
  // search's order, then the fallback and the action given.
  std::vector<pomdp::Action> order;
  order.reserve(ranked.size() + 3);
  if (trapped_plan_.size() > 1 && trapped_plan_[0] == last_action) order.push_back(trapped_plan_[1]);
  for (const auto& qa : ranked) order.push_back(qa.second);
  order.push_back(fallback_action());
  order.push_back(act);
  // With emergency braking, braking at the limit is weighed too (last: a tie keeps the comfortable
  // plan), and each plan's share is exact: the plan is fixed, so whether it avoids a vehicle
  // depends on that vehicle's route alone, and the share is the product over the vehicles of the
  // plausible belief it survives (the beam of joint hypotheses, cut at `hypotheses`, is a biased
  // sample when many vehicles are unresolved).
  const bool exact = model_->emergency_action() != pomdp::kNoAction;
  if (exact) order.push_back(model_->emergency_action());
  ShieldVerdict v{pomdp::kNoAction, true, 0.0, scene::Override::best_share};
  std::vector<pomdp::Action> plan, cand_plan, best_plan;
  // In the search's order, so that a deadline reached part way keeps the likeliest good one.
  for (const pomdp::Action cand : order) {
    if (deadline && v.action != pomdp::kNoAction && Clock::now() >= *deadline) break;
    cand_plan.clear();
    const double share = exact ? exact_share(cand, plan, &cand_plan) : safe_share(cand, hs, plan, &cand_plan);
    if (share > v.safe_share + 1e-12) {
      v.safe_share = share;
      v.action = cand;
      best_plan.swap(cand_plan);
    }
  }
  trapped_plan_.swap(best_plan);
  return v;
}

void Shield::executed(pomdp::Action act, bool no_safe_action) {
  if (!no_safe_action) trapped_plan_.clear();
  if (!trapped_plan_.empty()) trapped_plan_[0] = act;  // the plan's first action, as executed
}

}  // namespace ctp::leftturn
