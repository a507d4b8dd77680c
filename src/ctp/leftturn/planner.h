#pragma once
/// The left-turn planner: the POMDP of model.h solved online by ABT (default) or POMCP, with the
/// intention filter, tree reuse between steps, ABT's repair when a vehicle appears, and a safe
/// fallback (stop before the first threatened conflict region) when the search has nothing to go on.

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "ctp/leftturn/intention_filter.h"
#include "ctp/leftturn/model.h"
#include "ctp/leftturn/scene.h"
#include "ctp/pomdp/abt.h"
#include "ctp/pomdp/search_types.h"

namespace ctp::lt {

enum class SolverKind { abt, pomcp };

struct PlannerParams {
  PathFamily paths = PathFamily::ctp;
  SolverKind solver = SolverKind::abt;
  ModelParams model{};
  FilterParams filter{};
  pomdp::AbtParams abt = default_abt();
  pomdp::PomcpParams pomcp = default_pomcp();
  VehicleSize ego_size{};
  std::uint64_t seed = 1;
  /// Tree reuse between steps (ABT's defining feature; off: a fresh tree every step).
  bool reuse_tree = true;
  /// A new vehicle is a model change repaired in the kept tree (ABT); off: the tree is rebuilt.
  bool repair_on_new_vehicle = true;
  /// Safety shield: an action is taken only if, for every plausible intention of every vehicle
  /// (belief >= shield_min_prob), the yielding policy can still avoid a collision after it
  /// (constant-speed prediction over the heuristic's look-ahead); else the best safe action is.
  bool safety_shield = true;
  /// Oracle: the planner is told every vehicle's true intention (PerceivedVehicle::true_intention);
  /// the bound on what knowing intentions is worth.
  bool oracle = false;
  /// An oracle of limited foresight: the planner is told a vehicle's true intention once the
  /// vehicle is within this distance of its stop line (or past it), and before that knows only
  /// what the intention filter reads from its motion. 0: told at the stop line. Unset (the
  /// default): never told, unless `oracle`. What an intention predictor that reads cues this far
  /// ahead (indicator, lane, deceleration) would be worth (docs/evaluation.md).
  std::optional<double> told_within_m{};
  /// Delayed commitment: a turn is not taken now if the same acceleration without turning is
  /// worth within this much (reward units) by the search; committing early forfeits the option of
  /// a later CTP, which the search's short horizon undervalues.
  double commit_tolerance = 5.0e4;
  /// ...and no turn is taken while some vehicle's intention is unresolved (its most likely
  /// intention below this probability) unless the way is clear whatever it intends
  /// (Model::clear_to_go): the ego creeps along the shared approach instead, keeping every later
  /// CTP open (past the last CTP the last path is taken anyway).
  double commit_min_belief = 0.9;
  /// Comfort hysteresis: root actions (same turn flag) whose value is within this much (reward
  /// units) of the best are taken as equally good, and the one whose acceleration is nearest the
  /// last executed one is chosen (less jerk; the exact choice among near-equal values is search
  /// noise). 0 (the default) turns it off. One 0.5 s step of delay costs about 8e4 at the default
  /// goal reward. It trades time to pass for steadiness (docs/planner.md: at 3e4 the paper sweep's
  /// mean time to pass rises from 7.08 to 7.25 s, at 8e4 to 7.93 s).
  double accel_hysteresis = 0.0;
  double shield_min_prob = 0.02;
  /// When no action keeps every plausible intention combination avoidable (the ego is already
  /// where some combination traps it), the shield takes the action that keeps the most probable
  /// combinations avoidable: the belief-weighted share of the `shield_hypotheses` most probable
  /// joint intention hypotheses (each vehicle on one plausible route) after which a yielding
  /// continuation avoids every vehicle. 0 turns this off: the yielding policy against every
  /// combination at once decides (which keeps going to clear a region it cannot stop before).
  int shield_hypotheses = 27;
  /// The shield's and clear_to_go's checks hold both with the other vehicles at constant speed
  /// (the model's assumption) and with them slowing at up to `shield_slowing_mps2` down to
  /// `shield_slowing_floor_mps` (a driver slowing to turn or to yield arrives later than the
  /// constant-speed prediction, and one the ego means to pass behind clears the way later).
  /// 0 turns the second check off.
  double shield_slowing_mps2 = 2.0;
  double shield_slowing_floor_mps = 4.0;
  /// ...and with them speeding up at up to `shield_speeding_mps2` by at most
  /// `shield_speeding_gain_mps` above their current speed (a driver's speed drifts: the world's
  /// driving-style noise has an aggressive driver's acceleration vary by about 1 m/s^2; one who
  /// speeds up reaches the conflict sooner than predicted). 0 (the default) turns this third
  /// check off: at 1 m/s^2 and 3 m/s it cost 1.9 s of mean time to pass over `full`
  /// (docs/planner.md, "The shield against drivers who speed up").
  double shield_speeding_mps2 = 0.0;
  double shield_speeding_gain_mps = 3.0;
  /// Build the conflict regions of a default-size vehicle on every inbound lane when the planner
  /// is constructed, so that a vehicle appearing costs its decision a copy, not a few milliseconds
  /// per new lane. Results are identical either way; batch evaluation turns it off (most lanes
  /// never see a vehicle there, and each episode builds a planner).
  bool precompute_lanes = true;
  /// Arena space reserved when the planner is built (ABT), so that the first searches do not grow
  /// the arenas (growth later moves no history entry: pomdp/arena_allocator.h).
  std::size_t reserve_history_steps = 400000;

  static pomdp::AbtParams default_abt();
  static pomdp::PomcpParams default_pomcp();
  /// Throws InvalidInputError naming the field.
  void validate() const;
};

/// One other vehicle as perceived this step.
struct PerceivedVehicle {
  int id = 0;                  ///< a stable track id chosen by the caller
  ix::Arm approach = ix::Arm::north;
  int lane = 0;                ///< inbound lane it arrives in
  geom::Vec2 position;         ///< centre, world frame
  double speed_mps = 0.0;
  VehicleSize size{};
  /// The true intention, known only to a simulator; used only by an oracle planner.
  std::optional<ix::Intention> true_intention;
};

struct PlannerInput {
  double ego_s_m = 0.0;        ///< on the ego's path (s = 0 at its stop line)
  double ego_v_mps = 0.0;
  int ego_path = -1;           ///< committed path (-1: still on the approach)
  std::vector<PerceivedVehicle> others;
};

struct RootActionValue {
  double accel_mps2 = 0.0;
  bool turn = false;
  std::uint64_t visits = 0;
  double q = 0.0;
};

struct PlannerDecision {
  double accel_mps2 = 0.0;
  bool turn = false;
  int path = -1;                         ///< committed path after this decision
  bool fallback = false;                 ///< the safe fallback decided, not the search
  bool shielded = false;                 ///< the safety shield replaced the search's action
  /// No action kept every plausible combination avoidable; the shield took the one safe under the
  /// largest share of the belief (`safe_share`, in [0, 1]).
  bool no_safe_action = false;
  double safe_share = 1.0;
  double search_accel_mps2 = 0.0;        ///< the search's recommendation, before delayed commitment and the shield
  bool search_turn = false;
  std::string fallback_reason;
  std::vector<int> vehicle_ids;          ///< order of `beliefs`
  std::vector<std::array<double, kIntentions>> beliefs;
  std::vector<RootActionValue> root_actions;
  pomdp::SearchStats stats;
  pomdp::UpdateStats update;
  std::optional<pomdp::RepairStats> repair;  ///< when a vehicle appeared this step
  double repair_ms = 0.0;
  double total_ms = 0.0;                 ///< the whole step: filter, tree update, repair, search
};

/// The ego's speed envelope implied by the model parameters (shared with the simulated ego).
SpeedLimits speed_limits(const ModelParams& m);

class Planner {
 public:
  /// Throws InvalidInputError / GeometryError for bad parameters or geometry.
  Planner(const ix::Intersection& intersection, PlannerParams params);
  ~Planner();
  Planner(const Planner&) = delete;
  Planner& operator=(const Planner&) = delete;

  /// One decision: folds the observation in (new vehicles included), then searches within `budget`.
  PlannerDecision step(const PlannerInput& input, const pomdp::Budget& budget);

  /// Tells the planner which action was actually executed after its last decision (when another
  /// planner drove), so that its tree follows the real branch.
  void set_executed(double accel_mps2, bool turn);

  /// The share of the belief (over the `shield_hypotheses` most probable joint intention
  /// hypotheses) under which action `a` leaves a plan that avoids every vehicle; see
  /// PlannerParams::shield_hypotheses. For the current belief (after the last step).
  double safe_share(pomdp::Action a) const {
    std::vector<pomdp::Action> plan;
    return safe_share(a, hypotheses(), plan);
  }

  /// The shield's test of `a` for the current belief (after the last step): true if after `a` one
  /// yielding continuation avoids every vehicle on every plausible route, under every motion the
  /// shield uses (constant speed; slowing and speeding up, if on). See safety_shield.
  bool is_safe(pomdp::Action a) const { return holds(&Model::avoidable, a); }

  /// The plan (this decision's action first, then one action per step) by which the last
  /// decision's safe share was reached, when no action was safe for every intention; else empty.
  const std::vector<pomdp::Action>& trapped_plan() const { return trapped_plan_; }

  const Scene& scene() const { return *scene_; }
  const Model& model() const { return *model_; }
  const PlannerParams& params() const { return params_; }
  const IntentionFilter& filter() const { return filter_; }
  int steps() const { return step_; }

 private:
  struct Solver;
  void sync_belief(const PlannerInput& in);
  Observation make_observation(const PlannerInput& in) const;
  pomdp::Action fallback_action() const;
  IntentionMask plausible() const;
  State base_state() const;
  /// The other-vehicle motions the safety checks must hold under, those that are on: constant
  /// speed (null, always first), then slowing and speeding up, for the vehicles of the last step.
  struct Motions {
    std::array<const OtherMotion*, 3> m{};
    std::size_t n = 0;
    const OtherMotion* operator[](std::size_t j) const { return m[j]; }
    const OtherMotion* const* begin() const { return m.data(); }
    const OtherMotion* const* end() const { return m.data() + n; }
  };
  Motions motions() const;
  /// A check of the model's (Model::avoidable, Model::clear_to_go) after an action.
  using MotionCheck = bool (Model::*)(const State&, pomdp::Action, const IntentionMask&, int, const OtherMotion*) const;
  /// True if `check` holds after `a` from the base state, against every plausible intention,
  /// under every motion of motions().
  bool holds(MotionCheck check, pomdp::Action a) const;
  /// A joint intention hypothesis: one plausible intention per vehicle, with its probability.
  struct Hypothesis {
    IntentionMask mask{};
    State state;
    double p = 0.0;
  };
  /// The `shield_hypotheses` most probable joint hypotheses over the plausible intentions.
  std::vector<Hypothesis> hypotheses() const;
  /// The share of `hs`' probability under which `a`, then one plan fixed across hypotheses and
  /// motions, avoids every vehicle; `plan` is scratch space (kept by the caller between calls).
  /// If `best_plan` is given, the plan with the largest share is written to it.
  double safe_share(pomdp::Action a, const std::vector<Hypothesis>& hs, std::vector<pomdp::Action>& plan,
                    std::vector<pomdp::Action>* best_plan = nullptr) const;

  PlannerParams params_;
  std::unique_ptr<Scene> scene_;
  RootBelief belief_;
  std::unique_ptr<Model> model_;
  IntentionFilter filter_;
  std::unique_ptr<Solver> solver_;
  OtherMotion slowing_;   ///< set each step from the vehicles' speeds
  OtherMotion speeding_;
  std::vector<int> ids_;  ///< scene vehicle index -> caller's id
  int step_ = 0;
  pomdp::Action last_action_ = pomdp::kNoAction;
  /// The plan the shield's best-effort branch chose at the last decision (empty if it did not
  /// decide): its next action is tried first, so that among plans of equal share it keeps its own.
  std::vector<pomdp::Action> trapped_plan_;
};

}  // namespace ctp::lt
