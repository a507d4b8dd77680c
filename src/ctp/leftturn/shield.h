#pragma once
/// The planner's safety shield: an action is taken only if, for every plausible intention of every
/// vehicle (belief >= min_prob), a yielding continuation still avoids every vehicle after it, under
/// every motion the shield predicts (constant speed; slowing; optionally speeding up); else the
/// best safe action by the search's values is. When no action is safe for every plausible
/// intention, the one safe under the largest share of the belief is taken. The checks are free
/// functions of the model, usable on their own.

#include <array>
#include <chrono>
#include <optional>
#include <span>
#include <vector>

#include "ctp/common/params.h"
#include "ctp/leftturn/intention_filter.h"
#include "ctp/leftturn/model.h"
#include "ctp/pomdp/search_types.h"
#include "ctp/scene/agent.h"

namespace ctp::leftturn {

struct ShieldParams {
  bool enabled = true;
  double min_prob = 0.02;
  int hypotheses = 27;
  double slowing_mps2 = 2.0;
  double slowing_floor_mps = 4.0;
  double speeding_mps2 = 0.0;
  double speeding_gain_mps = 3.0;
  // The rules beyond the paper's shield: on by default; profile paper (leftturn/profile.h) turns them off.
  double observed_accel_max_mps2 = 3.0;
  double observed_accel_min_mps2 = 0.3;
  double move_off_below_mps = 2.5;
  double move_off_mps2 = 1.5;
  double move_off_to_mps = 6.0;
  double keep_options_brake_mps2 = 2.0;
  bool clear_region = true;

  template <typename V>
  void describe(V& v) {
    using params::between;
    v.field(enabled, {.name = "safety_shield",
                      .doc = "take an action only if a yielding continuation still avoids every vehicle on every plausible route after it"});
    v.field(min_prob, {.name = "shield_min_prob", .doc = "an intention is plausible (checked by the shield) from this belief on",
                       .range = params::from_below(0.0, 1.0)});
    v.field(hypotheses, {.name = "shield_hypotheses",
                         .doc = "when no action is safe for every plausible intention: the most probable joint hypotheses weighed to find the action safe under the largest share of the belief (0: off)",
                         .range = between(0, 729)});
    v.field(slowing_mps2, {.name = "shield_slowing_mps2", .unit = "m/s^2",
                           .doc = "the checks also hold with the other vehicles slowing at this rate (a driver slowing to turn or to yield; 0: off)",
                           .range = between(0.0, 10.0)});
    v.field(slowing_floor_mps, {.name = "shield_slowing_floor_mps", .unit = "m/s",
                                .doc = "...down to this speed", .range = between(0.0, 40.0)});
    v.field(speeding_mps2, {.name = "shield_speeding_mps2", .unit = "m/s^2",
                            .doc = "the checks also hold with the other vehicles speeding up at this rate (0, the default: off; it costs time to pass, docs/planner.md)",
                            .range = between(0.0, 10.0)});
    v.field(speeding_gain_mps, {.name = "shield_speeding_gain_mps", .unit = "m/s",
                                .doc = "...by at most this much above their current speed (also the bound of an observed speeding up)",
                                .range = between(0.0, 40.0)});
    v.field(observed_accel_max_mps2, {.name = "shield_observed_accel_max_mps2", .unit = "m/s^2",
                                      .doc = "a vehicle seen speeding up is checked as going on at its observed acceleration, bounded by this (0: off)",
                                      .range = between(0.0, 10.0)});
    v.field(observed_accel_min_mps2, {.name = "shield_observed_accel_min_mps2", .unit = "m/s^2",
                                      .doc = "...from this observed acceleration on", .range = between(0.0, 10.0)});
    v.field(move_off_below_mps, {.name = "shield_move_off_below_mps", .unit = "m/s",
                                 .doc = "a vehicle stopped or creeping below this speed is checked as moving off (0: off)",
                                 .range = between(0.0, 20.0)});
    v.field(move_off_mps2, {.name = "shield_move_off_mps2", .unit = "m/s^2", .doc = "...at this acceleration",
                            .range = between(0.0, 10.0)});
    v.field(move_off_to_mps, {.name = "shield_move_off_to_mps", .unit = "m/s", .doc = "...up to this speed",
                              .range = between(0.0, 40.0)});
    v.field(keep_options_brake_mps2, {.name = "shield_keep_options_brake_mps2", .unit = "m/s^2",
                                      .doc = "keep the option to yield: unless the way is clear whatever every vehicle intends, no action after which the ego cannot stop at this braking before the first region it may have to yield at (0: off)",
                                      .range = between(0.0, 10.0)});
    v.field(clear_region, {.name = "shield_clear_region",
                           .doc = "inside another vehicle's path, clear it (when that is safe whatever every vehicle intends) rather than stop there"});
  }
};

/// True if, after `a`, the yielding policy against every route `mask` allows avoids every vehicle
/// on those routes over `steps` steps (with `motion`, the vehicles change speed as it says).
bool avoidable(const Model& m, const State& s, pomdp::Action a, const IntentionMask& mask, int steps,
               const OtherMotion* motion = nullptr);
/// True if, after `a`, the going policy keeps the safe distance from every vehicle on every route
/// `mask` allows, over `steps` steps: the way is clear whatever they intend.
bool clear_to_go(const Model& m, const State& s, pomdp::Action a, const IntentionMask& mask, int steps,
                 const OtherMotion* motion = nullptr);
/// The ego's actions over `steps` steps after `a` (into `plan`, which holds `steps` + 1 actions):
/// `a`, then the yielding policy against every intention `mask` allows (`go` false) or the going
/// policy (`go` true). The plan depends on the mask, not on which intention is true; returns the
/// number of actions written (fewer if the episode ends).
int continuation(const Model& m, const State& s, pomdp::Action a, const IntentionMask& mask, int steps, bool go,
                 pomdp::Action* plan, const OtherMotion* motion = nullptr);
/// True if the ego executing `plan` (n actions) from `s` avoids every vehicle on every route `mask` allows.
bool survives(const Model& m, const State& s, const pomdp::Action* plan, int n, const IntentionMask& mask,
              const OtherMotion* motion = nullptr);

/// What the shield made of an action.
struct ShieldVerdict {
  pomdp::Action action = pomdp::kNoAction;
  bool no_safe_action = false;  ///< none was safe for every plausible intention
  double safe_share = 1.0;      ///< the belief share under which the action taken is safe
  scene::Override rule = scene::Override::none;  ///< the rule that replaced the action given
  /// Another action replaced the one given.
  bool shielded() const { return rule != scene::Override::none; }
};

/// A joint intention hypothesis: one plausible intention per vehicle (its mask bit), with its
/// probability, and `base` with each vehicle placed on that intention's route.
struct JointHypothesis {
  IntentionMask mask{};
  State state;
  double p = 0.0;
};
/// The `cap` (at least 1) most probable joint hypotheses over the intentions of belief >= min_prob
/// (renormalised per vehicle), grown vehicle by vehicle as a beam so that the work stays bounded
/// with many unresolved vehicles; most probable first.
std::vector<JointHypothesis> joint_hypotheses(const IntentionFilter& filter, const State& base, double min_prob, int cap);

class Shield {
 public:
  using Clock = std::chrono::steady_clock;

  /// `model` and `filter` must outlive the shield; it reads the filter's current beliefs.
  Shield(const Model& model, const IntentionFilter& filter, ShieldParams params);

  const ShieldParams& params() const { return params_; }
  /// After the filter has folded in this step's observation: the limits of the predicted motions
  /// from the vehicles' current speeds.
  void observe();

  /// Each vehicle at its plausible intention whose conflict with the ego comes first (the worst case).
  State base_state() const;
  /// Per vehicle, the intentions whose belief is at least min_prob.
  IntentionMask plausible() const;
  /// True if after `a` one yielding continuation avoids every vehicle on every plausible route,
  /// under every motion the shield predicts.
  bool is_safe(pomdp::Action a) const { return holds(&avoidable, a); }
  /// True if the way is clear after `a` whatever every vehicle intends, under every motion.
  bool clear_whatever_intended(pomdp::Action a) const { return holds(&leftturn::clear_to_go, a); }
  /// The share of the belief (over the `hypotheses` most probable joint intention hypotheses;
  /// with emergency braking, exactly over every plausible one: exact_share) under which `a` leaves
  /// a plan that avoids every vehicle.
  double safe_share(pomdp::Action a) const;
  /// The yielding policy against every plausible intention at once.
  pomdp::Action fallback_action() const;
  /// True if after `a` the ego can still stop at keep_options_brake_mps2 before the first conflict
  /// region of a plausible route that its vehicle has still to cross, or the way is clear after `a`
  /// whatever every vehicle intends (always true with the rule off).
  bool keeps_options(pomdp::Action a) const;
  /// True if braking at the physical limit from now on avoids every vehicle on every plausible
  /// route, under every motion (false without emergency braking).
  bool emergency_stop_safe() const;

  /// The shield's stage of a decision: `act` if it is safe; else the safe root action the search
  /// values most (`root`: its values); else the action safe under the largest share of the belief,
  /// weighed until `deadline` once one is found. `last_action`: the action executed last step.
  ShieldVerdict enforce(pomdp::Action act, std::span<const pomdp::ActionValue> root, pomdp::Action last_action,
                        std::optional<Clock::time_point> deadline);
  /// Records the action executed, as the ego carries it out (the plan chosen when no action was
  /// safe starts with it).
  void executed(pomdp::Action act, bool no_safe_action);
  /// The plan by which the last decision's safe share was reached, when no action was safe for
  /// every intention; else empty.
  const std::vector<pomdp::Action>& trapped_plan() const { return trapped_plan_; }

 private:
  /// The motions the checks must hold under, those that are on: constant speed (null, first),
  /// then slowing and speeding up.
  struct Motions {
    std::array<const OtherMotion*, 3> m{};
    std::size_t n = 0;
    const OtherMotion* operator[](std::size_t j) const { return m[j]; }
    const OtherMotion* const* begin() const { return m.data(); }
    const OtherMotion* const* end() const { return m.data() + n; }
  };
  Motions motions() const;
  /// The speeding motion from the current observations: every vehicle at speeding_mps2 (if on),
  /// those seen speeding up at their observed rate, those stopped or creeping moving off.
  OtherMotion speeding_motion(const State& now) const;
  /// True if the ego, now, is inside a conflict region of a plausible route whose vehicle has still to cross it.
  bool inside_threatened_region() const;
  /// The shield's rules for an action the search recommends that is not acceptable.
  ShieldVerdict replace(pomdp::Action act, std::span<const pomdp::ActionValue> root, pomdp::Action last_action,
                        std::optional<Clock::time_point> deadline);
  using Check = bool (*)(const Model&, const State&, pomdp::Action, const IntentionMask&, int, const OtherMotion*);
  bool holds(Check check, pomdp::Action a) const;
  using Hypothesis = JointHypothesis;
  std::vector<Hypothesis> hypotheses() const;
  double safe_share(pomdp::Action a, const std::vector<Hypothesis>& hs, std::vector<pomdp::Action>& plan,
                    std::vector<pomdp::Action>* best_plan) const;
  /// No comfortable action is safe with a yielding continuation: braking at the physical limit if
  /// that is safe and stops the ego outside every threatened region; else an action (the going
  /// policy's, then `ranked`'s, then `act`) after which the going policy clears the way whatever
  /// every vehicle intends; else braking at the limit if that is safe; else none.
  std::optional<ShieldVerdict> physical_limit(const std::vector<std::pair<double, pomdp::Action>>& ranked,
                                              pomdp::Action act) const;
  /// The share of the belief under which the ego executing `plan` (n actions) from `base` avoids
  /// every vehicle under every motion, exactly: the product over the vehicles of the belief of the
  /// plausible routes it avoids them on.
  double factored_share(const State& base, const pomdp::Action* plan, int n) const;
  /// As safe_share, with factored_share over every plausible intention (no beam); for emergency
  /// braking, also the plan that brakes at the limit to a stop and holds.
  double exact_share(pomdp::Action a, std::vector<pomdp::Action>& plan, std::vector<pomdp::Action>* best_plan) const;
  /// No action is safe for every intention: the candidate safe under the largest share.
  ShieldVerdict best_share(std::vector<std::pair<double, pomdp::Action>> ranked, pomdp::Action act,
                           pomdp::Action last_action, std::optional<Clock::time_point> deadline);

  const Model* model_;
  const IntentionFilter* filter_;
  ShieldParams params_;
  OtherMotion slowing_;
  OtherMotion speeding_;
  /// The plan the best-share branch chose at the last decision (empty if it did not decide): its
  /// next action is tried first, so that among plans of equal share it keeps its own.
  std::vector<pomdp::Action> trapped_plan_;
};

}  // namespace ctp::leftturn
