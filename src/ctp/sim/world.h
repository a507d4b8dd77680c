#pragma once
/// The closed-loop world, separate from the planner's model: the ego follows its path with the
/// chosen acceleration; every other vehicle follows its true route with a behaviour of its own
/// (which need not be the planner's constant-speed assumption). Footprints are rectangles; a
/// collision is an overlap, reported apart from merely coming closer than the safe distance.

#include <optional>
#include <string>
#include <vector>

#include "ctp/geometry/footprint.h"
#include "ctp/intersection/intersection.h"
#include "ctp/leftturn/planner.h"
#include "ctp/pomdp/rng.h"

namespace ctp::sim {

enum class Behaviour {
  constant_speed,  ///< the paper's assumption
  slow_to_turn,    ///< brakes before its turn to a comfortable curve speed, then speeds up again
  noisy,           ///< random acceleration around its cruise speed, by driving style
};
enum class DrivingStyle { aggressive, neutral, conservative };

std::string_view to_string(Behaviour b);
std::string_view to_string(DrivingStyle s);
Behaviour parse_behaviour(std::string_view text, const std::string& field);
DrivingStyle parse_style(std::string_view text, const std::string& field);

struct EgoStart {
  double distance_m = 20.0;  ///< before the stop line (positive)
  double speed_mps = 6.0;
  lt::VehicleSize size{};
};

struct OncomingSpec {
  ix::Arm approach = ix::Arm::north;
  int lane = 0;
  ix::Intention intention = ix::Intention::straight;
  double distance_m = 30.0;   ///< before its stop line when it appears (positive)
  double speed_mps = 8.0;
  Behaviour behaviour = Behaviour::constant_speed;
  DrivingStyle style = DrivingStyle::neutral;
  double appear_s = 0.0;      ///< time it appears (exists and is seen), seconds from the start
  /// Optional change of mind: while still before its stop line, at this time it switches to `change_to`.
  std::optional<double> change_at_s;
  ix::Intention change_to = ix::Intention::straight;
  lt::VehicleSize size{};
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
  void validate() const;
};

enum class Outcome { running, goal, collision, timeout };
std::string_view to_string(Outcome o);

/// One other vehicle's true state.
struct WorldVehicle {
  int id = 0;
  OncomingSpec spec;
  ix::Intention intention = ix::Intention::straight;  ///< true, current
  geom::Path route;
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
  World(const ix::Intersection& x, lt::PathFamily paths, EgoStart ego, std::vector<OncomingSpec> others,
        WorldParams params, std::uint64_t seed, lt::SpeedLimits limits = {});

  /// What the planner perceives now: the ego's own state and the vehicles that have appeared.
  lt::PlannerInput perceive() const;
  /// Applies a decision for `duration_s`, integrating at physics_step_s; stops early at the end of
  /// the episode (goal, collision).
  void advance(double accel_mps2, bool turn, int committed_path, double duration_s);

  Outcome outcome() const { return outcome_; }
  double time_s() const { return t_s_; }
  double ego_s_m() const { return ego_s_; }
  double ego_v_mps() const { return ego_v_; }
  int ego_path() const { return path_; }
  geom::Vec2 ego_position() const;
  double ego_heading_rad() const;
  const std::vector<WorldVehicle>& vehicles() const { return vehicles_; }
  geom::Vec2 vehicle_position(const WorldVehicle& v) const { return v.route.point_at(v.s_m); }

  const ix::TurnPaths& turn() const { return turn_; }
  const std::vector<geom::Path>& ego_paths() const { return paths_; }
  /// Arc length of path p where it passes E (leaves the intersection).
  double exit_s_m(int p) const;

  // Metrics accumulated at every physics step.
  double min_distance_m() const { return min_distance_m_; }
  double min_ttc_s() const { return min_ttc_s_; }
  bool came_too_close() const { return min_distance_m_ < params_.safe_distance_m; }
  std::optional<double> time_to_pass_s() const { return pass_time_s_; }
  double max_lateral_accel_mps2() const { return max_lat_; }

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
  geom::Footprint ego_footprint() const;
  geom::Footprint vehicle_footprint(const WorldVehicle& v) const;

  const ix::Intersection* x_;
  lt::Scene scene_;  // the ego's paths and speed envelope
  ix::TurnPaths turn_;
  lt::PathFamily family_;
  std::vector<geom::Path> paths_;
  std::vector<double> turn_s_;
  EgoStart ego_start_;
  WorldParams params_;
  pomdp::Rng rng_;
  std::vector<WorldVehicle> vehicles_;
  std::vector<double> accel_;  // per vehicle, within a physics step
  double t_s_ = 0.0;
  double ego_s_ = 0.0;
  double ego_v_ = 0.0;
  int path_ = -1;
  Outcome outcome_ = Outcome::running;
  double min_distance_m_ = 1e9;
  double min_ttc_s_ = 1e9;
  std::optional<double> pass_time_s_;
  double max_lat_ = 0.0;
};

}  // namespace ctp::sim
