#pragma once
/// The closed-loop world, separate from the planner's model: the ego follows its path with the
/// chosen acceleration; every other vehicle follows its true route with a behaviour of its own
/// (which need not be the planner's constant-speed assumption). Footprints are rectangles; a
/// collision is an overlap, reported apart from merely coming closer than the safe distance.

#include <optional>
#include <string>
#include <vector>

#include "ctp/common/enum_names.h"
#include "ctp/common/params.h"
#include "ctp/geometry/footprint.h"
#include "ctp/intersection/intersection.h"
#include "ctp/pomdp/rng.h"
#include "ctp/scene/perception.h"
#include "ctp/scene/scene.h"
#include "ctp/scene/stop_line.h"
#include "ctp/sim/comfort.h"

namespace ctp::sim {

enum class Behaviour {
  constant_speed,  ///< the paper's assumption
  slow_to_turn,    ///< brakes before its turn to a comfortable curve speed, then speeds up again
  noisy,           ///< random acceleration around its cruise speed, by driving style
};
enum class DrivingStyle { aggressive, neutral, conservative };
inline constexpr NamedValue<Behaviour> kBehaviourNames[] = {
    {Behaviour::constant_speed, "constant_speed"}, {Behaviour::slow_to_turn, "slow_to_turn"}, {Behaviour::noisy, "noisy"}};
constexpr std::span<const NamedValue<Behaviour>> enum_names(Behaviour) { return kBehaviourNames; }
inline constexpr NamedValue<DrivingStyle> kDrivingStyleNames[] = {
    {DrivingStyle::aggressive, "aggressive"}, {DrivingStyle::neutral, "neutral"}, {DrivingStyle::conservative, "conservative"}};
constexpr std::span<const NamedValue<DrivingStyle>> enum_names(DrivingStyle) { return kDrivingStyleNames; }

/// A vehicle's size as scenario files give it.
struct SizeFields {
  template <typename V>
  static void describe(V& v, scene::VehicleSize& size) {
    v.field(size.length_m, {.name = "length_m", .unit = "m", .doc = "length of the footprint", .range = params::above_to(1.0, 20.0)});
    v.field(size.width_m, {.name = "width_m", .unit = "m", .doc = "width of the footprint", .range = params::above_to(0.5, 4.0)});
  }
};

struct EgoStart {
  double distance_m = 20.0;  ///< before the stop line (positive)
  double speed_mps = 6.0;
  scene::VehicleSize size{};
  /// A stop sign on the ego's approach: it must come to a full stop with its front at the stop line
  /// (scene::StopLine; WorldParams::stop_speed_mps, stop_zone_m) before it may go on.
  bool stop_required = false;

  template <typename V>
  void describe(V& v) {
    v.field(distance_m, {.name = "distance_m", .unit = "m", .doc = "the ego's start, before its stop line", .range = params::between(0.0, 1000.0)});
    v.field(speed_mps, {.name = "speed_mps", .unit = "m/s", .doc = "the ego's start speed", .range = params::between(0.0, 20.0)});
    SizeFields::describe(v, size);
    v.field(stop_required, {.name = "stop_required", .doc = "a stop sign: the ego comes to a full stop with its front at the stop line before it goes on"});
  }
  void validate(const std::string& where = "ego") const { params::validate(*this, where); }
};

struct OncomingSpec {
  intersection::Arm approach = intersection::Arm::north;
  int lane = 0;
  intersection::Intention intention = intersection::Intention::straight;
  double distance_m = 30.0;   ///< before its stop line when it appears (positive)
  double speed_mps = 8.0;
  Behaviour behaviour = Behaviour::constant_speed;
  DrivingStyle style = DrivingStyle::neutral;
  double appear_s = 0.0;      ///< time it appears (exists and is seen), seconds from the start
  /// Optional change of mind: while still before its stop line, at this time it switches to `change_to`.
  std::optional<double> change_at_s;
  intersection::Intention change_to = intersection::Intention::straight;
  /// Creeping or stopped: it starts at this speed (0: standing) and holds it until `move_off_s`
  /// (if set), then drives on towards its cruise speed at the world's comfortable acceleration.
  std::optional<double> start_speed_mps;
  std::optional<double> move_off_s;
  /// A driver who speeds up or slows down mid-way: from this time its cruise speed is
  /// `speed_change_to_mps`, reached at the world's comfortable acceleration or deceleration.
  std::optional<double> speed_change_at_s;
  std::optional<double> speed_change_to_mps;
  scene::VehicleSize size{};

  /// The fields of a scenario file's vehicle but its approach (an arm, or on a map the map's name
  /// of one: the scenario reader resolves it).
  template <typename V>
  void describe(V& v) {
    using params::between;
    v.field(lane, {.name = "lane", .doc = "inbound lane it arrives in (0: next to the centreline)", .range = between(0, 15)});
    v.field(intention, {.name = "intention", .doc = "where it goes"});
    v.field(distance_m, {.name = "distance_m", .unit = "m", .doc = "before its stop line when it appears", .range = between(0.0, 1000.0)});
    v.field(speed_mps, {.name = "speed_mps", .unit = "m/s", .doc = "its cruise speed", .range = between(0.0, 25.0)});
    v.field(behaviour, {.name = "behaviour", .doc = "how it drives"});
    v.field(style, {.name = "style", .doc = "driving style (the noise of `noisy`)"});
    v.field(appear_s, {.name = "appear_s", .unit = "s", .doc = "when it appears (exists and is seen)", .range = between(0.0, 3600.0)});
    v.field(change_at_s, {.name = "change_at_s", .unit = "s", .doc = "a change of mind: while still before its stop line, at this time it switches to change_to",
                          .range = between(0.0, 3600.0), .unset = "no change of mind"});
    v.field(change_to, {.name = "change_to", .doc = "the intention of a change of mind"});
    v.field(start_speed_mps, {.name = "start_speed_mps", .unit = "m/s", .doc = "creeping or stopped: its speed at the start, held until move_off_s",
                              .range = between(0.0, 25.0), .unset = "its cruise speed"});
    v.field(move_off_s, {.name = "move_off_s", .unit = "s", .doc = "creeping or stopped: when it moves off towards its cruise speed (needs start_speed_mps)",
                         .range = between(0.0, 3600.0), .unset = "at once"});
    v.field(speed_change_at_s, {.name = "speed_change_at_s", .unit = "s", .doc = "speeds up or slows down: when its cruise speed becomes speed_change_to_mps",
                                .range = between(0.0, 3600.0), .unset = "no change of speed"});
    v.field(speed_change_to_mps, {.name = "speed_change_to_mps", .unit = "m/s", .doc = "the cruise speed after speed_change_at_s",
                                  .range = between(0.0, 25.0), .unset = "no change of speed"});
    SizeFields::describe(v, size);
  }
  void check_relations(const std::string& where) const;
  void validate(const std::string& where = "oncoming") const { params::validate(*this, where); }
};

struct WorldParams {
  double physics_step_s = 0.05;     ///< integration step of the world (the decision period is the planner's)
  double time_limit_s = 40.0;
  double safe_distance_m = 0.5;     ///< footprint clearance reported as "too close"
  double turn_lateral_accel_mps2 = 2.5;  ///< slow_to_turn: curve speed sqrt(a R)
  double comfort_decel_mps2 = 2.0;  ///< slow_to_turn braking
  double comfort_accel_mps2 = 1.5;
  double ego_max_brake_mps2 = 4.0;  ///< the ego's controller may brake this hard to respect its speed envelope
  /// Car following among the other vehicles: a vehicle behind another in its lane, on its route,
  /// keeps to the speed from which it could stop behind it were the leader to brake
  /// (`follow_brake_mps2` both, after `follow_reaction_s`, leaving `follow_min_gap_m` bumper to
  /// bumper): v_safe = sqrt(2 b (gap - min_gap - v t_r) + v_leader^2), braking at up to
  /// `follow_max_brake_mps2`. Off: vehicles ignore each other (and may overlap).
  bool car_following = true;
  double follow_min_gap_m = 1.0;
  double follow_reaction_s = 0.3;
  double follow_brake_mps2 = 3.0;
  double follow_max_brake_mps2 = 6.0;
  /// A full stop at a stop line (a stop sign, an all-way stop; scene::StopLine): slower than
  /// `stop_speed_mps` with the centre within `stop_zone_m` of where the front is on the line.
  double stop_speed_mps = 0.2;
  double stop_zone_m = 3.0;

  template <typename V>
  void describe(V& v) {
    using params::between;
    v.field(time_limit_s, {.name = "time_limit_s", .unit = "s", .doc = "an episode that has not ended by then is a timeout", .range = params::above_to(0.0, 3600.0)});
    v.field(physics_step_s, {.name = "physics_step_s", .unit = "s", .doc = "integration step of the world", .range = between(1e-3, 0.5)});
    v.field(safe_distance_m, {.name = "safe_distance_m", .unit = "m", .doc = "footprint clearance reported as too close", .range = between(0.0, 20.0)});
    v.field(car_following, {.name = "car_following", .doc = "the other vehicles keep a safe distance behind the one ahead on their route"});
    v.field(turn_lateral_accel_mps2, {.name = "turn_lateral_accel_mps2", .unit = "m/s^2", .doc = "slow_to_turn: curve speed sqrt(a R)", .range = params::above_to(0.0, 15.0)});
    v.field(comfort_decel_mps2, {.name = "comfort_decel_mps2", .unit = "m/s^2", .doc = "the other vehicles' comfortable braking", .range = params::above_to(0.0, 15.0)});
    v.field(comfort_accel_mps2, {.name = "comfort_accel_mps2", .unit = "m/s^2", .doc = "the other vehicles' comfortable acceleration", .range = params::above_to(0.0, 15.0)});
    v.field(ego_max_brake_mps2, {.name = "ego_max_brake_mps2", .unit = "m/s^2", .doc = "the ego's controller brakes at most this hard to respect its speed envelope", .range = params::above_to(0.0, 15.0)});
    v.field(follow_min_gap_m, {.name = "follow_min_gap_m", .unit = "m", .doc = "car following: gap kept bumper to bumper", .range = between(0.0, 50.0)});
    v.field(follow_reaction_s, {.name = "follow_reaction_s", .unit = "s", .doc = "car following: reaction time", .range = between(0.0, 5.0)});
    v.field(follow_brake_mps2, {.name = "follow_brake_mps2", .unit = "m/s^2", .doc = "car following: braking both are assumed capable of", .range = params::above_to(0.0, 15.0)});
    v.field(follow_max_brake_mps2, {.name = "follow_max_brake_mps2", .unit = "m/s^2", .doc = "car following: hardest braking applied", .range = params::above_to(0.0, 15.0)});
    v.field(stop_speed_mps, {.name = "stop_speed_mps", .unit = "m/s", .doc = "a full stop at a stop line: slower than this", .range = params::above_to(0.0, 3.0)});
    v.field(stop_zone_m, {.name = "stop_zone_m", .unit = "m", .doc = "a full stop at a stop line: the front within this of the line", .range = params::above_to(0.0, 20.0)});
  }
  void validate(const std::string& where = "run") const { params::validate(*this, where); }
};

/// The car-following rule (WorldParams' follow_* values; the replay's vehicles and ego use it too):
/// the speed from which a vehicle could still stop within `room_m` (its free distance less what it
/// travels in its reaction time), braking at `brake_mps2`, behind an obstacle moving away at
/// `lead_v_mps`: sqrt(max(0, 2 b room + v_leader^2)).
double follow_safe_speed_mps(double room_m, double lead_v_mps, double brake_mps2);
/// How far ahead the car-following rule looks from speed `v_mps`: the reaction and braking
/// distance, follow_min_gap_m and `margin_m`, at least 10 m.
double follow_look_ahead_m(double v_mps, const WorldParams& p, double margin_m = 0.0);

/// The path the ego commits to (World::advance, as the replay's): `committed_path` when it is one
/// (>= 0), else the first whose turn lies ahead of it (`turn_s_m[i]` >= `ego_s_m`), else the last
/// of `paths`.
int path_to_commit(const std::vector<double>& turn_s_m, double ego_s_m, int committed_path, int paths);
/// Time to collision of two bodies at constant velocity, by their centres: `rel_m` from the ego's
/// to the other's, `vrel_mps` the other's velocity less the ego's, colliding at `radius_m` (the
/// sum of half-widths): 0 when already within it, infinity when they do not close to it.
double time_to_collision_s(geometry::Vec2 rel_m, geometry::Vec2 vrel_mps, double radius_m);

enum class Outcome { running, goal, collision, timeout };
inline constexpr NamedValue<Outcome> kOutcomeNames[] = {
    {Outcome::running, "running"}, {Outcome::goal, "goal"}, {Outcome::collision, "collision"}, {Outcome::timeout, "timeout"}};
constexpr std::span<const NamedValue<Outcome>> enum_names(Outcome) { return kOutcomeNames; }
inline std::string_view to_string(Outcome o) { return name_of(o); }
inline std::string_view to_string(Behaviour b) { return name_of(b); }
inline std::string_view to_string(DrivingStyle s) { return name_of(s); }

/// Where the world's record has a vehicle at one of its steps (its true motion).
struct VehiclePose {
  double x_m = 0.0, y_m = 0.0, heading_rad = 0.0;
  bool present = false;
};
/// The ego's state at one of the world's steps.
struct EgoRecord {
  double t_s = 0.0, s_m = 0.0, v_mps = 0.0, a_mps2 = 0.0;
  int path = -1;  ///< committed path (-1: not yet; the paths coincide before their turns)
};

/// One other vehicle's true state.
struct WorldVehicle {
  int id = 0;
  OncomingSpec spec;
  intersection::Intention intention = intersection::Intention::straight;  ///< true, current
  geometry::Path route;
  double s_m = 0.0;
  double v_mps = 0.0;
  double cruise_mps = 0.0;
  bool present = false;
  bool changed = false;
  double noise_accel_mps2 = 0.0;
};

class World {
 public:
  /// `paths` is the ego's path family (its own plan geometry); `seed` drives the behaviours' noise.
  World(const intersection::Intersection& x, scene::PathFamily paths, EgoStart ego, std::vector<OncomingSpec> others,
        WorldParams params, std::uint64_t seed, scene::EgoLimits limits = {});

  /// What the planner perceives now: the ego's own state and the vehicles that have appeared.
  scene::Perception perceive() const;
  /// Applies a decision for `duration_s`, integrating at physics_step_s; stops early at the end of
  /// the episode (goal, collision). The ego's controller moves its acceleration towards the
  /// command at the jerk of its limits (the emergency jerk and braking for `emergency`).
  void advance(double accel_mps2, bool turn, int committed_path, double duration_s, bool emergency = false);

  Outcome outcome() const { return outcome_; }
  double time_s() const { return t_s_; }
  double ego_s_m() const { return ego_s_; }
  double ego_v_mps() const { return ego_v_; }
  double ego_a_mps2() const { return ego_a_; }
  /// The ego's motion sampled every kSample_s from the start (for comfort, comfort.h).
  const std::vector<MotionSample>& ego_trajectory() const { return trajectory_; }
  static constexpr double kSample_s = 0.1;
  int ego_path() const { return path_; }
  geometry::Vec2 ego_position() const;
  double ego_heading_rad() const;
  const std::vector<WorldVehicle>& vehicles() const { return vehicles_; }
  geometry::Vec2 vehicle_position(const WorldVehicle& v) const { return v.route.point_at(v.s_m); }

  const intersection::TurnPaths& turn() const { return turn_; }
  const std::vector<geometry::Path>& ego_paths() const { return paths_; }
  /// Arc length of path p where it passes E (leaves the intersection).
  double exit_s_m(int p) const;

  /// The world's record, one entry per physics step from the start: the ego's state, and every
  /// vehicle's pose (vehicle i of step k at k * vehicles().size() + i). The other vehicles never
  /// react to the ego, so their record is their true motion whatever the ego does.
  const std::vector<EgoRecord>& ego_record() const { return ego_record_; }
  const std::vector<double>& record_times_s() const { return record_t_; }
  const VehiclePose& recorded_pose(std::size_t step, std::size_t vehicle) const { return poses_[step * vehicles_.size() + vehicle]; }
  /// After the episode: moves the other vehicles on alone until `until_s`, extending their record
  /// (the ego's record ends where the episode did).
  void extend_vehicle_record(double until_s);
  /// Reserves the record and the ego's samples for an episode of decisions every
  /// `decision_step_s` (each advance() of that duration) up to the time limit, and `after_s` of
  /// extend_vehicle_record, so that the simulation loop does not reallocate them. The constructor
  /// reserves for decisions every physics step.
  void reserve_record(double decision_step_s, double after_s);
  /// Arc length on each ego path where it leaves the straight approach (its CTP; 0 for the baseline).
  const std::vector<double>& turn_s_m() const { return turn_s_; }
  scene::PathFamily path_family() const { return family_; }
  const scene::EgoLimits& limits() const { return limits_; }
  const WorldParams& params() const { return params_; }
  const scene::VehicleSize& ego_size() const { return ego_start_.size; }

  // Metrics accumulated at every physics step.
  double min_distance_m() const { return min_distance_m_; }
  double min_ttc_s() const { return min_ttc_s_; }
  bool came_too_close() const { return min_distance_m_ < params_.safe_distance_m; }
  std::optional<double> time_to_pass_s() const { return pass_time_s_; }
  double max_lateral_accel_mps2() const { return max_lat_; }
  /// The stop the ego owes at its stop line (ego.stop_required), and how it was made.
  const scene::StopLine& stop_line() const { return stop_; }

 private:
  /// The acceleration of v's own behaviour over the next dt (draws its noise).
  double behaviour_accel(WorldVehicle& v, double dt);
  /// The acceleration that car following allows v behind its leader, if it has one.
  std::optional<double> following_accel(const WorldVehicle& v, double dt) const;
  /// How far `v` can move along its route before its footprint comes within follow_min_gap_m of
  /// `other`'s, both driving on at their speeds (infinity if not within v's stopping distance).
  double free_distance_to(const WorldVehicle& v, const WorldVehicle& other) const;
  void step_vehicles(double dt);
  void measure();
  void sample_ego();
  void record();
  /// The cruise speed v drives towards now (creeping, moving off, a change of speed).
  double cruise_now(const WorldVehicle& v) const;
  geometry::Footprint ego_footprint() const;
  geometry::Footprint vehicle_footprint(const WorldVehicle& v) const;

  const intersection::Intersection* x_;
  scene::Scene scene_;  // the ego's paths and speed envelope
  intersection::TurnPaths turn_;
  scene::PathFamily family_;
  std::vector<geometry::Path> paths_;
  std::vector<double> turn_s_;
  EgoStart ego_start_;
  WorldParams params_;
  pomdp::Rng rng_;
  std::vector<WorldVehicle> vehicles_;
  std::vector<double> accel_;  // per vehicle, within a physics step
  double t_s_ = 0.0;
  double ego_s_ = 0.0;
  double ego_v_ = 0.0;
  double ego_a_ = 0.0;
  scene::EgoLimits limits_;
  std::vector<MotionSample> trajectory_;
  std::vector<EgoRecord> ego_record_;
  std::vector<double> record_t_;
  std::vector<VehiclePose> poses_;
  int path_ = -1;
  Outcome outcome_ = Outcome::running;
  double min_distance_m_ = 1e9;
  double min_ttc_s_ = 1e9;
  std::optional<double> pass_time_s_;
  double max_lat_ = 0.0;
  scene::StopLine stop_;
};

}  // namespace ctp::sim
