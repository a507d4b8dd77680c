#pragma once
/// The closed loop on recorded traffic: the ego (driven by any scene::Agent, on the planner's own
/// paths and speed envelope, as in sim::World) among the vehicles of one recording. Each recorded
/// vehicle is replayed from the log (`log`: exactly, ignoring the ego) or keeps its recorded path
/// and lowers its speed along it only when and as much as it must not to run into the ego or a
/// vehicle that was itself held back (`reactive`). Collisions are classified as nuPlan classifies
/// them (docs/replay.md).

#include <optional>
#include <span>
#include <string>
#include <vector>

#include "ctp/common/enum_names.h"
#include "ctp/replay/catalogue.h"
#include "ctp/scene/all_way_stop.h"
#include "ctp/scene/perception.h"
#include "ctp/scene/scene.h"
#include "ctp/scene/stop_line.h"
#include "ctp/sim/comfort.h"
#include "ctp/sim/world.h"

namespace ctp::replay {

enum class AgentMode { log, reactive };
inline constexpr NamedValue<AgentMode> kAgentModeNames[] = {{AgentMode::log, "log"}, {AgentMode::reactive, "reactive"}};
constexpr std::span<const NamedValue<AgentMode>> enum_names(AgentMode) { return kAgentModeNames; }

/// How a collision is classified (nuPlan's at-fault rule, adapted): the ego is at fault unless it
/// was stopped, was hit from behind, or was still in its own lane and hit from the side.
enum class CollisionKind { none, at_fault, ego_stopped, hit_from_behind, entered_from_side };
inline constexpr NamedValue<CollisionKind> kCollisionKindNames[] = {{CollisionKind::none, "none"},
                                                                    {CollisionKind::at_fault, "at_fault"},
                                                                    {CollisionKind::ego_stopped, "ego_stopped"},
                                                                    {CollisionKind::hit_from_behind, "hit_from_behind"},
                                                                    {CollisionKind::entered_from_side, "entered_from_side"}};
constexpr std::span<const NamedValue<CollisionKind>> enum_names(CollisionKind) { return kCollisionKindNames; }

/// The classification of one collision from the two footprints' poses and the ego's state.
/// `ego_in_lane`: the ego is still on its approach lane (before its stop line).
CollisionKind classify_collision(geometry::Vec2 ego_centre, double ego_heading_rad, double ego_speed_mps, bool ego_in_lane,
                                 geometry::Vec2 other_centre, double other_heading_rad, double stopped_speed_mps);

/// One recorded vehicle in an episode.
struct ReplayVehicle {
  int id = 0;                               ///< its track id (stable, as the planner sees it)
  const RecordedVehicle* rec = nullptr;
  std::optional<intersection::Arm> arm;     ///< the site's arm it arrives on (nullopt: not on an arm the planner models)
  std::optional<intersection::Intention> intention;  ///< where it went (from the log)
  double exit_time_s = 0.0;                 ///< file clock: when it left the junction
  bool present = false;
  RecordedState state;
  double tau_s = 0.0;                       ///< reactive: the log's clock of where it is (< now: held back)
  bool perceived = false;
  bool held = false;  ///< in the planner's state at its last decision (its capacity: Planner)
};

/// Per-episode measures of a replay.
struct ReplayMetrics {
  sim::Outcome outcome = sim::Outcome::running;
  CollisionKind collision = CollisionKind::none;
  std::optional<double> time_to_pass_s;
  std::optional<double> min_distance_m;
  std::optional<double> min_ttc_s;
  bool too_close = false;
  double progress = 0.0;            ///< of the ego's path from its start to its goal, in [0, 1]
  double duration_s = 0.0;
  int offroad_samples = 0;          ///< 10 Hz samples with a footprint corner off the map's lanes
  double max_lateral_accel_mps2 = 0.0;
  /// On an approach whose rule requires a stop (docs/replay.md, "The map's rules"): whether the ego
  /// made its full stop at the line, how long it was stopped there, and where (its centre's arc
  /// length minus the stop point; > 0: past the line). nullopt: no stop required.
  std::optional<bool> stopped;
  double stop_s = 0.0;
  std::optional<double> stop_offset_m;
  /// On an all-way stop: how long the ego, its stop made, was held for others' turns
  /// (scene::AllWayStop), and for how many vehicles.
  double turn_wait_s = 0.0;
  int turns_given = 0;
};

class ReplayWorld {
 public:
  ReplayWorld(const Catalogue& c, const ReplayEpisode& e, AgentMode mode, scene::PathFamily paths, scene::VehicleSize ego_size,
              scene::EgoLimits limits, const ReplayParams& params);

  /// What the planner perceives; registers the vehicles it is told of.
  scene::Perception perceive();
  /// After a decision: which perceived vehicles the planner holds (`ids`: its decision's
  /// vehicle_ids; empty, an agent without a state of vehicles: every perceived one). The ego's
  /// controller follows the vehicles on its path that the planner does not hold.
  void set_held(const std::vector<int>& ids);
  /// As sim::World::advance.
  void advance(double accel_mps2, bool turn, int committed_path, double duration_s, bool emergency = false);

  sim::Outcome outcome() const { return metrics_.outcome; }
  const ReplayMetrics& metrics() const { return metrics_; }
  double time_s() const { return t_s_; }
  double file_time_s() const { return t0_s_ + t_s_; }
  double ego_s_m() const { return ego_s_; }
  double ego_v_mps() const { return ego_v_; }
  int ego_path() const { return path_; }
  geometry::Vec2 ego_position() const;
  double ego_heading_rad() const;
  const std::vector<ReplayVehicle>& vehicles() const { return vehicles_; }
  const std::vector<sim::MotionSample>& ego_trajectory() const { return trajectory_; }
  const std::vector<geometry::Path>& ego_paths() const { return paths_; }

 private:
  const geometry::Path& current_path() const;
  void step_vehicles(double dt);
  void step_reactive(ReplayVehicle& v, double dt);
  /// The speed the ego's controller keeps behind a vehicle the planner does not see on its path.
  std::optional<double> ego_follow_speed() const;
  void measure();
  void sample_ego();
  /// The all-way stop's order after a step (scene::AllWayStop): every vehicle on an arm, where
  /// it is from its stop line and whether it may still cross the ego's paths.
  void update_order(double dt);
  /// Where the ego is held now: its owed stop, else, on an all-way stop, its stop point while
  /// another vehicle's turn comes first (nullopt: free).
  std::optional<double> held_at() const;

  const Catalogue* c_;
  const ReplayMovement* m_;
  AgentMode mode_;
  ReplayParams params_;
  intersection::Intersection x_;
  scene::Scene scene_;
  intersection::TurnPaths turn_;
  std::vector<geometry::Path> paths_;
  std::vector<double> turn_s_;
  scene::VehicleSize ego_size_;
  scene::EgoLimits limits_;
  std::vector<ReplayVehicle> vehicles_;
  double t0_s_ = 0.0;
  double t_s_ = 0.0;
  double ego_s_ = 0.0, ego_v_ = 0.0, ego_a_ = 0.0;
  double ego_s0_ = 0.0;
  int path_ = -1;
  std::vector<sim::MotionSample> trajectory_;
  ReplayMetrics metrics_;
  scene::StopLine stop_;  ///< the stop the map's rule requires of the ego (none: never pending)
  bool stop_owed_ = false;
  std::optional<scene::AllWayStop> order_;     ///< on an all-way stop: its order
  std::vector<scene::AllWayStopVehicle> order_in_;  ///< the order's input, kept (no allocation per step)
  std::optional<int> last_yield_to_;
  double min_distance_m_ = 1e9, min_ttc_s_ = 1e9;
};

}  // namespace ctp::replay
