#pragma once
/// The left-turn planner: the POMDP of model.h solved online by ABT (default) or POMCP, with the
/// intention filter, tree reuse between steps, ABT's repair when a vehicle appears, delayed
/// commitment, the safety shield (shield.h), and a safe fallback (stop before the first threatened
/// conflict region) when the search has nothing to go on. A decision runs its stages in order:
/// observe, move the root, repair, search, decision rules, shield, record.
///
/// Capacity: the planner holds at most scene::kMaxOthers vehicles. A new vehicle takes a free
/// slot; with none, the slot of the least relevant held vehicle (one not perceived this decision,
/// or one past every conflict region of its routes with the ego's paths, first; else the one
/// latest to reach such a region), unless the new vehicle is less relevant still (it is then not
/// held this decision, and asked again at the next). Taking a slot rebuilds the tree.

#include <array>
#include <chrono>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "ctp/common/enum_names.h"
#include "ctp/common/params.h"
#include "ctp/leftturn/intention_filter.h"
#include "ctp/leftturn/model.h"
#include "ctp/leftturn/shield.h"
#include "ctp/leftturn/unheld_guard.h"
#include "ctp/pomdp/abt.h"
#include "ctp/pomdp/search_types.h"
#include "ctp/scene/agent.h"
#include "ctp/scene/scene.h"

namespace ctp::leftturn {

enum class SolverKind { abt, pomcp };
inline constexpr NamedValue<SolverKind> kSolverKindNames[] = {{SolverKind::abt, "abt"}, {SolverKind::pomcp, "pomcp"}};
constexpr std::span<const NamedValue<SolverKind>> enum_names(SolverKind) { return kSolverKindNames; }

/// The planner's rules on when to commit to a turn: the search's short horizon undervalues the
/// option of a later CTP that committing early forfeits.
struct CommitParams {
  double tolerance = 5.0e4;
  double min_belief = 0.9;
  /// Before an uncommitted ego runs past the road-geometry path's CTP (s = 0; the candidates must
  /// include it: paths.road_geometry_path or a ratio of 0), commit to that path when its expected
  /// time to pass is no later than the best later CTP's plus this margin (path_choice.h). Unset
  /// (profile paper): no such rule.
  std::optional<double> road_geometry_margin_s = 0.0;

  template <typename V>
  void describe(V& v) {
    v.field(tolerance, {.name = "commit_tolerance", .unit = "reward",
                        .doc = "a turn is not taken now if the same acceleration without turning is worth within this much by the search",
                        .range = params::at_least(0.0)});
    v.field(min_belief, {.name = "commit_min_belief",
                         .doc = "no turn while some vehicle's most likely intention is below this probability, unless the way is clear whatever it intends",
                         .range = params::between(0.0, 1.0)});
    v.field(road_geometry_margin_s,
            {.name = "commit_road_geometry_margin_s", .unit = "s",
             .doc = "before running past the road-geometry CTP uncommitted, commit to it when its expected time to pass (yielding rollouts over the belief) is no later than the best later CTP's plus this",
             .range = params::between(-10.0, 10.0), .unset = "no such rule"});
  }
};

struct PlannerParams {
  scene::PathFamily paths = scene::PathFamily::ctp;
  SolverKind solver = SolverKind::abt;
  ModelParams model{};
  FilterParams filter{};
  pomdp::AbtParams abt = default_abt();
  pomdp::PomcpParams pomcp = default_pomcp();
  /// The ego's size (a scenario sets it from its ego).
  scene::VehicleSize ego_size{};
  /// Seeds the search (a scenario sets it from its seed).
  std::uint64_t seed = 1;
  /// Tree reuse between steps (ABT's defining feature; off: a fresh tree every step).
  bool reuse_tree = true;
  /// A new vehicle is a model change repaired in the kept tree (ABT); off: the tree is rebuilt.
  bool repair_on_new_vehicle = true;
  /// Oracle: the planner is told every vehicle's true intention (PerceivedVehicle::true_intention);
  /// the bound on what knowing intentions is worth.
  bool oracle = false;
  /// An oracle of limited foresight: told a vehicle's true intention once the vehicle is within
  /// this distance of its stop line (or past it); before that it knows only what the intention
  /// filter reads from its motion. What an intention predictor that reads cues this far ahead
  /// would be worth (docs/evaluation.md).
  std::optional<double> told_within_m{};
  /// Comfort hysteresis: root actions (same turn flag) whose value is within this much of the
  /// best are taken as equally good, and the one whose acceleration is nearest the last executed
  /// one is chosen. 0 (the default) turns it off: it trades time to pass for steadiness.
  double accel_hysteresis = 0.0;
  CommitParams commit{};
  ShieldParams shield{};
  /// The vehicles perceived beyond the capacity (unheld_guard.h).
  UnheldParams unheld{};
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

  /// The fields a scenario or sweep file sets (ego_size and seed come from the scenario's ego and
  /// seed; precompute_lanes and reserve_history_steps from the program that runs it).
  template <typename V>
  void describe(V& v) {
    v.field(paths, {.name = "paths", .doc = "the ego's candidate paths: the CTP paths, or the road-geometry baseline"});
    v.field(solver, {.name = "solver", .doc = "the online POMDP solver"});
    v.field(reuse_tree, {.name = "reuse_tree", .doc = "keep the search tree between decisions (ABT's defining feature)"});
    v.field(repair_on_new_vehicle,
            {.name = "repair_on_new_vehicle", .doc = "a new vehicle is repaired in the kept tree (ABT); off: the tree is rebuilt"});
    v.field(oracle, {.name = "oracle", .doc = "told every vehicle's true intention: the bound on what knowing intentions is worth"});
    v.field(told_within_m, {.name = "told_within_m", .unit = "m",
                            .doc = "told each vehicle's true intention once it is within this distance of its stop line",
                            .range = params::between(0.0, 1000.0), .unset = "never told"});
    v.field(accel_hysteresis,
            {.name = "accel_hysteresis", .unit = "reward",
             .doc = "root actions within this value of the best count as equal; the one nearest the last acceleration is taken (0: off)",
             .range = params::at_least(0.0)});
    v.flatten(commit);
    v.flatten(shield);
    v.flatten(unheld);
    v.group(model, {.name = "model", .doc = "the POMDP model"});
    v.group(filter, {.name = "filter", .doc = "the intention filter"});
    v.group(abt, {.name = "abt", .doc = "ABT's search"});
    v.group(pomcp, {.name = "pomcp", .doc = "POMCP's search"});
  }
  /// Constraints between fields (after the declared ranges).
  void check_relations(const std::string& where) const;
  /// Throws FieldError naming the field.
  void validate(const std::string& where = "planner") const { params::validate(*this, where); }
};

using RootActionValue = scene::RootActionValue;

/// A decision with the search's diagnostics: the record every planner returns (scene::Decision,
/// root_actions included) and what only a POMDP planner has.
struct PlannerDecision : scene::Decision {
  std::string fallback_reason;
  pomdp::SearchStats stats;
  pomdp::UpdateStats update;
  std::optional<pomdp::RepairStats> repair;  ///< when a vehicle appeared this step
  double repair_ms = 0.0;
  /// A vehicle perceived but not held made the ego stop before a conflict region (unheld_guard.h).
  bool held_for_unheld = false;
};

/// The ego's speed envelope implied by the model parameters (shared with the simulated ego).
scene::EgoLimits ego_limits(const ModelParams& m);

class Planner {
 public:
  /// Throws InvalidInputError / GeometryError for bad parameters or geometry.
  Planner(const intersection::Intersection& intersection, PlannerParams params);
  ~Planner();
  Planner(const Planner&) = delete;
  Planner& operator=(const Planner&) = delete;

  /// One decision: folds the observation in (new vehicles included), then searches within `budget`.
  PlannerDecision step(const scene::Perception& input, const pomdp::Budget& budget);

  /// Tells the planner which action was actually executed after its last decision (when another
  /// planner drove), so that its tree follows the real branch.
  void set_executed(double accel_mps2, bool turn);

  /// The safety shield, for the current belief (after the last step): is_safe(a), safe_share(a),
  /// trapped_plan().
  const Shield& shield() const { return shield_; }

  const scene::Scene& scene() const { return *scene_; }
  const Model& model() const { return *model_; }
  const PlannerParams& params() const { return params_; }
  const IntentionFilter& filter() const { return filter_; }
  int steps() const { return step_; }
  /// Over the planner's life: vehicles that took the slot of a still relevant one, and perceived
  /// vehicles not held at a decision (PlannerDecision::vehicles_replaced, vehicles_not_held).
  int vehicles_replaced() const { return replaced_; }
  int vehicles_not_held() const { return not_held_; }

 private:
  struct Solver;
  using Clock = std::chrono::steady_clock;
  // The stages of a decision, in order.
  std::vector<int> observe(const scene::Perception& in, PlannerDecision& d);
  void hold_for_unheld(const scene::Perception& in, PlannerDecision& d);
  int admit(const scene::Perception& in, const scene::PerceivedVehicle& pv, PlannerDecision& d);
  double held_relevance_s(int i, const scene::Perception& in) const;
  void move_root(const scene::Perception& in, PlannerDecision& d);
  void repair(const std::vector<int>& fresh, PlannerDecision& d);
  pomdp::Decision search(const pomdp::Budget& budget, Clock::time_point t0, PlannerDecision& d);
  pomdp::Action recommendation(const pomdp::Decision& sd, PlannerDecision& d) const;
  pomdp::Action hysteresis(pomdp::Action act, const pomdp::Decision& sd) const;
  pomdp::Action delay_commitment(pomdp::Action act, const pomdp::Decision& sd) const;
  pomdp::Action keep_road_geometry(pomdp::Action act) const;
  void record(pomdp::Action act, const scene::Perception& in, Clock::time_point t0, PlannerDecision& d);

  void sync_belief(const scene::Perception& in);
  Observation make_observation(const scene::Perception& in) const;
  void reset_tree();

  PlannerParams params_;
  std::unique_ptr<scene::Scene> scene_;
  RootBelief belief_;
  std::unique_ptr<Model> model_;
  IntentionFilter filter_;
  Shield shield_;
  std::unique_ptr<Solver> solver_;
  std::vector<int> ids_;  ///< scene vehicle index -> caller's id
  int step_ = 0;
  int replaced_ = 0;
  int not_held_ = 0;
  bool slot_reused_ = false;  ///< a slot changed vehicle this decision: the tree is rebuilt
  pomdp::Action last_action_ = pomdp::kNoAction;
};

}  // namespace ctp::leftturn
