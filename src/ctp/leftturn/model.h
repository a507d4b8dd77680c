#pragma once
/// The left-turn POMDP of the paper's Section III over a Scene: the ego's (s, v, committed path)
/// and each other vehicle's (s, v, intention), the intention hidden. Satisfies pomdp::Model with
/// the optional heuristic, particle generator and split step (for ABT's repair after a change).
/// Parameter defaults and their reasons: docs/planner.md.

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "ctp/common/params.h"
#include "ctp/scene/kinematics.h"
#include "ctp/scene/scene.h"
#include "ctp/scene/vehicle.h"
#include "ctp/pomdp/model.h"
#include "ctp/pomdp/rng.h"

namespace ctp::leftturn {

/// Reward weights (paper, Section III.C): R = R_c + R_g + R_v + R_m + R_r, plus a comfort term.
/// Up to 1e12 in size: returns summed over a tree stay far from overflow and precision loss.
struct RewardParams {
  double collision = -4.0e6;       ///< R_c, when the footprints come closer than safe_distance_m
  double goal = 4.0e6;             ///< R_g, when s passes the goal
  double speed_weight = 1.0;       ///< R_v = -speed_weight (v - v_ref)^2
  double march_y = 300.0;          ///< R_m = march_y y + march_x x in the marching frame
  double march_x = -10.0;
  double backwards = -3.0e4;       ///< R_r, when an action would take the speed below zero
  double lateral_weight = 1.0e3;   ///< comfort: -lateral_weight (v^2 kappa - lateral_accel_max)^2 above the limit

  template <typename V>
  void describe(V& v) {
    using params::between;
    v.field(collision, {.name = "collision", .unit = "reward", .doc = "R_c: footprints closer than safe_distance_m", .range = between(-1e12, 0.0)});
    v.field(goal, {.name = "goal", .unit = "reward", .doc = "R_g: the ego reaches its goal", .range = between(0.0, 1e12)});
    v.field(speed_weight, {.name = "speed_weight", .unit = "reward", .doc = "R_v = -speed_weight (v - v_ref)^2", .range = between(0.0, 1e12)});
    v.field(march_y, {.name = "march_y", .unit = "reward", .doc = "R_m = march_y y + march_x x in the marching frame", .range = between(-1e12, 1e12)});
    v.field(march_x, {.name = "march_x", .unit = "reward", .doc = "see march_y", .range = between(-1e12, 1e12)});
    v.field(backwards, {.name = "backwards", .unit = "reward", .doc = "R_r: an action that would take the speed below zero", .range = between(-1e12, 0.0)});
    v.field(lateral_weight, {.name = "lateral_weight", .unit = "reward",
                             .doc = "comfort: -lateral_weight (v^2 kappa - lateral_accel_max)^2 above the limit", .range = between(0.0, 1e12)});
  }
};

/// Each bound is what a road vehicle and its sensors can mean: beyond it a value is a mistake (a
/// decision step of 1e6 s, a top speed of 1e-9 m/s, a sensor cell of 1e-300 m).
struct ModelParams {
  double step_s = 0.5;                    ///< decision period (2 Hz, as in the authors' later work)
  double discount = 0.98;                 ///< per step
  /// -4 to 2 m/s^2: +3 and +4 break nuPlan's 2.40 m/s^2 bound (profile paper: the paper's -4 to 4).
  std::vector<double> accelerations_mps2{-4, -3, -2, -1, 0, 1, 2};
  double v_ref_mps = 7.0;                 ///< desired speed through the turn
  double max_speed_mps = 14.0;
  double lateral_accel_max_mps2 = 3.5;    ///< comfortable lateral acceleration on the arcs
  double safe_distance_m = 1.0;           ///< footprint clearance below which R_c applies (0.5 m over the world's 0.5 m)
  int collision_substeps = 5;             ///< clearance checked this many times per step
  double obs_cell_m = 1.0;                ///< observation discretisation for branching
  double obs_cell_mps = 1.0;
  double obs_noise_m = 0.0;               ///< optional observation noise (robustness runs)
  double obs_noise_mps = 0.0;
  int heuristic_steps = 24;               ///< look-ahead of the leaf heuristic (steps)
  double stop_margin_m = 1.0;             ///< the yielding policy stops this far before a conflict region
  // The car's comfortable and physical limits are scene::EgoLimits' (nuPlan's bounds, with margins);
  // profile paper (leftturn/profile.h) sets 0 (off) for each but emergency_jerk_mps3.
  double jerk_mps3 = scene::EgoLimits{}.jerk_mps3;  ///< the ego's controller moves its acceleration at this jerk (0: at once)
  double emergency_brake_mps2 = scene::EgoLimits{}.emergency_brake_mps2;  ///< when no comfortable action is safe (0: none)
  double emergency_jerk_mps3 = scene::EgoLimits{}.emergency_jerk_mps3;
  double yaw_rate_max_rps = scene::EgoLimits{}.yaw_rate_max_rps;  ///< the speed envelope keeps these in the turns (0: not)
  double yaw_accel_max_rps2 = scene::EgoLimits{}.yaw_accel_max_rps2;
  double lateral_jerk_max_mps3 = scene::EgoLimits{}.lateral_jerk_max_mps3;
  RewardParams reward{};

  int num_accels() const { return static_cast<int>(accelerations_mps2.size()); }

  template <typename V>
  void describe(V& v) {
    using params::between;
    v.field(step_s, {.name = "step_s", .unit = "s", .doc = "decision period (2 Hz, as in the authors' later work)", .range = between(0.01, 5.0)});
    v.field(discount, {.name = "discount", .doc = "per step", .range = params::above_to(0.0, 1.0)});
    v.field(accelerations_mps2, {.name = "accelerations_mps2", .unit = "m/s^2",
                                 .doc = "the ego's commands, increasing, the first a braking one (action id = index + count x turn flag)",
                                 .range = between(-20.0, 20.0), .min_items = 1, .max_items = 32});
    v.field(v_ref_mps, {.name = "v_ref_mps", .unit = "m/s", .doc = "desired speed through the turn", .range = between(0.1, 40.0)});
    v.field(max_speed_mps, {.name = "max_speed_mps", .unit = "m/s", .doc = "the ego's top speed", .range = between(0.5, 40.0)});
    v.field(lateral_accel_max_mps2, {.name = "lateral_accel_max_mps2", .unit = "m/s^2",
                                     .doc = "comfortable lateral acceleration on the arcs (the curve-speed limit)", .range = between(0.1, 15.0)});
    v.field(safe_distance_m, {.name = "safe_distance_m", .unit = "m",
                              .doc = "footprint clearance below which R_c applies (0.5 m over the world's 0.5 m)", .range = between(0.0, 20.0)});
    v.field(collision_substeps, {.name = "collision_substeps", .doc = "clearance checked this many times per step", .range = between(1, 50)});
    v.field(obs_cell_m, {.name = "obs_cell_m", .unit = "m", .doc = "observation cell for branching: position", .range = between(0.001, 100.0)});
    v.field(obs_cell_mps, {.name = "obs_cell_mps", .unit = "m/s", .doc = "observation cell for branching: speed", .range = between(0.001, 100.0)});
    v.field(obs_noise_m, {.name = "obs_noise_m", .unit = "m", .doc = "observation noise of the model: position (robustness runs)", .range = between(0.0, 10.0)});
    v.field(obs_noise_mps, {.name = "obs_noise_mps", .unit = "m/s", .doc = "observation noise of the model: speed", .range = between(0.0, 10.0)});
    v.field(heuristic_steps, {.name = "heuristic_steps", .doc = "look-ahead of the leaf heuristic and the shield's checks (steps)", .range = between(0, 400)});
    v.field(stop_margin_m, {.name = "stop_margin_m", .unit = "m", .doc = "the yielding policy stops this far before a conflict region", .range = between(0.0, 20.0)});
    v.field(jerk_mps3, {.name = "jerk_mps3", .unit = "m/s^3",
                        .doc = "the ego's controller moves its acceleration towards the command at this jerk (0: at once, the paper's); nuPlan's comfort bound is 4.13",
                        .range = between(0.0, 1000.0)});
    v.field(emergency_brake_mps2, {.name = "emergency_brake_mps2", .unit = "m/s^2",
                                   .doc = "braking at the physical limit, taken only when no comfortable action is safe (0: none)",
                                   .range = between(0.0, 12.0)});
    v.field(emergency_jerk_mps3, {.name = "emergency_jerk_mps3", .unit = "m/s^3", .doc = "how fast emergency braking builds up",
                                  .range = params::above_to(0.0, 1000.0)});
    v.field(yaw_rate_max_rps, {.name = "yaw_rate_max_rps", .unit = "rad/s",
                               .doc = "the speed envelope keeps the yaw rate within this (0: not); nuPlan's bound is 0.95", .range = between(0.0, 10.0)});
    v.field(yaw_accel_max_rps2, {.name = "yaw_accel_max_rps2", .unit = "rad/s^2",
                                 .doc = "...the yaw acceleration in a curvature transition (0: not); nuPlan's bound is 1.93", .range = between(0.0, 50.0)});
    v.field(lateral_jerk_max_mps3, {.name = "lateral_jerk_max_mps3", .unit = "m/s^3",
                                    .doc = "...and the lateral jerk there (0: not); nuPlan's bound on the jerk is 8.37", .range = between(0.0, 100.0)});
    v.group(reward, {.name = "reward", .doc = "reward weights"});
  }
  /// The accelerations increasing, the first a braking one.
  void check_relations(const std::string& where) const;
  /// Throws FieldError naming the field (prefixed by `where`).
  void validate(const std::string& where = "planner.model") const { params::validate(*this, where); }
};

enum class Status : std::uint8_t { running = 0, goal = 1, collision = 2 };

struct OtherState {
  float s_m = 0.0F;    ///< single precision keeps states small (the tree stores one per history step)
  float v_mps = 0.0F;
  std::uint8_t intention = 1;  ///< index into intersection::kIntentions
  bool operator==(const OtherState&) const = default;
};

/// A state. Vehicles 0 .. n_others-1 are stored; a vehicle the scene gained after the state was
/// made (it appeared mid-run) is *implicit*: it keeps the speed it was first seen with, from where
/// it was first seen, and its intention is drawn from its prior by a hash of the state's particle
/// id. Adding a vehicle thus changes no stored state and no transition, only rewards, observations
/// and leaf values, which is what ABT's repair revises without re-simulating.
struct State {
  double ego_s_m = 0.0;
  double ego_v_mps = 0.0;
  std::int8_t path = -1;        ///< committed ego path, -1 while still on the approach
  std::uint8_t n_others = 0;
  Status status = Status::running;
  std::uint16_t step = 0;       ///< decision step of the episode this state is at
  std::uint32_t id = 0;         ///< particle id, kept along a history
  float ego_a_mps2 = 0.0F;      ///< the ego's acceleration (its controller moves it at a bounded jerk)
  std::array<OtherState, scene::kMaxOthers> others{};
  bool operator==(const State&) const = default;
};

// docs/planner.md gives a state's size (the tree stores one per history step).
static_assert(sizeof(State) == 128, "a planner state is 128 bytes (docs/planner.md)");

struct ObservedVehicle {
  double x_m = 0.0;
  double y_m = 0.0;
  double v_mps = 0.0;
  bool informative = false;  ///< past its stop line: its position tells the routes apart
  bool operator==(const ObservedVehicle&) const = default;
};

struct Observation {
  std::int8_t ego_path = -1;
  std::uint8_t n_others = 0;
  std::array<ObservedVehicle, scene::kMaxOthers> others{};
  bool operator==(const Observation&) const = default;
};

/// The belief a particle generator draws from after a real step: per vehicle, the probability of
/// each intention and its (s, v) on each route. Maintained by the planner's intention filter.
struct RootBelief {
  int step = 0;
  double ego_s_m = 0.0;
  double ego_v_mps = 0.0;
  double ego_a_mps2 = 0.0;
  std::int8_t path = -1;
  std::uint8_t n_others = 0;
  struct Vehicle {
    std::array<double, scene::kNumIntentions> p{};
    std::array<double, scene::kNumIntentions> s_m{};
    double v_mps = 0.0;
  };
  std::array<Vehicle, scene::kMaxOthers> others{};
};

/// Per vehicle, a bit mask of the intentions to consider (bit k: intersection::scene::kNumIntentions[k]).
using IntentionMask = std::array<std::uint8_t, scene::kMaxOthers>;

/// How the planner's safety checks may move the other vehicles besides the model's constant
/// speed: changing speed at `accel_mps2` until each vehicle reaches its limit, then keeping it.
/// Slowing (`accel_mps2` < 0, limits at or below the speeds), as a driver does before a turn or to
/// yield; speeding up (> 0, limits at or above the speeds), as an aggressive driver or one whose
/// speed drifts does. The planner's checks pass only if they pass under every motion it uses.
struct OtherMotion {
  std::array<double, scene::kMaxOthers> accel_mps2{};  ///< per vehicle (0: it holds its speed)
  std::array<double, scene::kMaxOthers> limit_mps{};   ///< per vehicle: the floor (slowing) or ceiling (speeding up)

  /// Slowing at `decel_mps2` down to `floor_mps`, never below a vehicle's speed in `s`.
  static OtherMotion slowing(const State& s, double decel_mps2, double floor_mps);
  /// Speeding up at `accel_mps2` by at most `gain_mps` above each vehicle's speed in `s`.
  static OtherMotion speeding(const State& s, double accel_mps2, double gain_mps);
  /// True if some vehicle changes speed under this motion.
  bool moves_any(int n_others) const;
};

/// Action ids: accel index + num_accels * turn_flag; 2 num_accels is emergency braking (never
/// offered to the search: the shield takes it when no comfortable action is safe).
struct ActionParts {
  double accel_mps2 = 0.0;
  bool turn = false;
  bool emergency = false;
};

class Model {
 public:
  using State = leftturn::State;
  using Observation = leftturn::Observation;

  /// `scene` and `belief` must outlive the model; the belief is read by sample_initial and
  /// generate_particles (the planner updates it before each real step).
  Model(const scene::Scene& scene, ModelParams params, const RootBelief* belief);

  const ModelParams& params() const { return params_; }
  const scene::Scene& scene() const { return *scene_; }
  ActionParts decode(pomdp::Action a) const;
  pomdp::Action encode(int accel_index, bool turn) const;
  /// The accel index whose value is nearest `accel_mps2`.
  int accel_index(double accel_mps2) const;
  /// Braking at the physical limit (ModelParams::emergency_brake_mps2), or kNoAction without one.
  pomdp::Action emergency_action() const;

  // --- pomdp::Model ---
  State sample_initial(pomdp::Rng& rng) const;
  pomdp::StepResult<State, Observation> step(const State& s, pomdp::Action a, pomdp::Rng& rng) const;
  void legal_actions(const State& s, pomdp::ActionList& out) const;
  double discount() const { return params_.discount; }
  std::uint64_t obs_key(const Observation& o) const;
  // --- optional parts ---
  double heuristic(const State& s) const;
  void generate_particles(std::span<const State> parent, pomdp::Action a, const Observation& o, std::size_t count,
                          pomdp::Rng& rng, std::vector<State>& out) const;
  State next_state(const State& s, pomdp::Action a, pomdp::Rng& rng) const;
  Observation observation(const State& s, pomdp::Action a, const State& next, pomdp::Rng& rng) const;
  double reward(const State& s, pomdp::Action a, const State& next) const;
  bool is_terminal(const State& s) const { return s.status != Status::running; }

  /// Vehicle i of a state: stored, or implicit (see State).
  OtherState vehicle(const State& s, int i) const;
  /// What a new vehicle `i` changes at a state (for Abt::repair): rewards and observations once it
  /// can be near the ego or past its stop line within the tree, leaf values where the heuristic's
  /// look-ahead reaches it.
  pomdp::ChangeMask change_for_new_vehicle(const State& s, int i) const;

  /// The observation of a state without noise (what the sensors of the paper see).
  Observation observe(const State& s) const;
  /// Smallest footprint clearance between the ego and any other vehicle in `s`.
  double clearance_m(const State& s) const;
  /// The path a turn flag at arc length s commits to: the next CTP ahead, else the last.
  int commit_path(double s_m) const;
  /// The path whose conflict regions bound where the ego may wait: its own once committed; before
  /// that the last one, whose straight part is the approach line an uncommitted ego follows (it can
  /// creep past the earlier CTPs and still turn at a later one).
  int wait_path(const State& s) const { return s.path >= 0 ? s.path : scene_->num_paths() - 1; }
  /// One step of the planner's checks: collisions against every route `mask` allows (null: the
  /// state's intentions, as next_state); with `motion`, the other vehicles change speed as it says
  /// instead of keeping it.
  State move(const State& s, pomdp::Action a, const IntentionMask* mask, const OtherMotion* motion = nullptr) const;
  /// What the clearance checks of consecutive substeps and steps remember, so that a vehicle far
  /// from the ego is not looked up again until the two can have come near (model.cc). Valid for
  /// one mask and one scene: a look-ahead keeps one along its steps.
  struct Proximity {
    struct Seen {
      double distance_m = -1.0;  ///< centre distance when last computed (< 0: never)
      double ego_s_m = 0.0;
      double other_s_m = 0.0;
    };
    int ego_path = -2;  ///< the ego path the distances were computed on
    std::array<Seen, scene::kMaxOthers * scene::kNumIntentions> seen{};
  };
  /// move() remembering the clearance checks in `near` (the same results).
  State move(const State& s, pomdp::Action a, const IntentionMask* mask, const OtherMotion* motion, Proximity& near) const;
  /// The curve speed ahead: sqrt(lateral_accel_max / kappa) for the sharpest curvature within 6 m
  /// past s on `path` (infinity on a straight).
  double lateral_limit_speed(int path, double s_m) const;

  /// The ego's motion over one step of `a` from `s` (as next_state moves it): distance covered
  /// and speed at the end of the step.
  struct EgoMotion {
    double ds_m = 0.0;
    double v_mps = 0.0;
    double a_mps2 = 0.0;
    bool operator==(const EgoMotion&) const = default;
  };
  EgoMotion ego_motion(const State& s, pomdp::Action a) const;
  /// The representative of the actions that move the ego exactly as `a` does from `s` (same turn
  /// flag): the one whose commanded acceleration is nearest the acceleration achieved, so braking
  /// at a standstill is holding (0) and more than a speed cap allows is the smallest command that
  /// reaches the cap. Their next states are identical and the representative's reward is never
  /// lower (only a command below a standstill draws the backwards penalty). The planner reports
  /// and executes representatives; the search still offers every command (legal_actions).
  pomdp::Action canonical_action(const State& s, pomdp::Action a) const;

 private:
  /// The ego's motion over `tau_s` of a step of `act` from `s` on `path` (the envelope's cap and
  /// the controller's jerk applied).
  scene::LonMotion ego_ramp(const State& s, const ActionParts& act, int path, double tau_s) const;
  /// The acceleration the controller commands over a step of `act` from `s` on `path` (ego_ramp's
  /// first part: the same for every `tau_s`).
  double ego_command(const State& s, const ActionParts& act, int path) const;
  /// ego_ramp from the command ego_command gave.
  scene::LonMotion ego_ramp_from(const State& s, const ActionParts& act, double command_mps2, double tau_s) const;
  /// `t_steps`: the time of `s` in decision steps (fractional inside a step), for implicit vehicles.
  bool too_close(const State& s, double t_steps, double margin_m, const IntentionMask* mask, Proximity& near) const;
  /// A look-ahead of the heuristic so far: its state, step, value and discount, and the
  /// clearance checks remembered along it.
  struct Rollout {
    State x;
    int k = 0;
    double value = 0.0;
    double g = 1.0;
    Proximity near;
  };
  /// Whose actions a look-ahead takes: the going or the yielding policy's, or both's while they agree.
  enum class Lookahead { go, yield, shared };
  /// Advances `r` up to heuristic_steps (a `shared` one stops before the first step where the two
  /// policies differ).
  void heuristic_rollout(Lookahead policy, Rollout& r) const;
  OtherState vehicle_at(const State& s, int i, double t_steps) const;
  double march_reward(int path, double s_m) const;

  const scene::Scene* scene_;
  ModelParams params_;
  const RootBelief* belief_;
};

}  // namespace ctp::leftturn
