#pragma once
/// The order of an all-way stop, as a rule the ego obeys: after its own full stop the ego goes in
/// turn, by arrival order. It yields to every vehicle that reached its stop line (stopped or nearly)
/// before the ego made its stop (a tie is theirs), until that vehicle has gone and is past the ego's
/// paths; of the vehicles without precedence (in the intersection without having stopped before the
/// ego) it yields only to one that reaches a conflict region with the ego's path within
/// `crossing_horizon_s` (0: only one in such a region now). The others in the intersection are the
/// planner's (its POMDP, shield and the guard for vehicles beyond its capacity). The hold is bounded:
/// `max_hold_s` after its stop the order no longer holds the ego (the planner still decides when it
/// is safe to go). Vehicles that reach their line after the ego wait for it (the rule gives the ego
/// its turn; what the other drivers do is theirs). The world that drives the ego
/// keeps one, feeds it the vehicles at every step, and holds the ego at its stop point while the
/// rule says wait (Perception::stop_at_s_m, Scene::set_stop_at), so that every planner obeys it.

#include <limits>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "ctp/common/params.h"

namespace ctp::scene {

struct AllWayStopParams {
  /// A vehicle has reached its stop line when its front is within `arrive_zone_m` of the line
  /// (before or past it) at less than `arrive_speed_mps`: stopped, or nearly (a rolling stop).
  double arrive_speed_mps = 1.0;
  double arrive_zone_m = 3.0;
  /// The rule holds the ego only while its centre is at most this far past its stop point: once
  /// it has gone into the intersection it clears it (holding it there would stop it in the way).
  double release_m = 0.5;
  /// A vehicle without precedence holds the ego only while it reaches a conflict region with the
  /// ego's path within this time (at its speed, at least 0.5 m/s; 0: only while it is in one). The
  /// default, the range's top, holds the ego for every vehicle in the intersection still to cross
  /// its way: measured on MA (docs/replay.md), shorter horizons and shorter holds cut the waits and
  /// timeouts but let in more at-fault collisions.
  double crossing_horizon_s = 60.0;
  /// The order holds the ego at most this long after its stop.
  double max_hold_s = 40.0;

  template <typename V>
  void describe(V& v) {
    using params::between;
    v.field(arrive_speed_mps, {.name = "arrive_speed_mps", .unit = "m/s",
                               .doc = "all-way stop: a vehicle has reached its stop line (its turn is counted from then) when slower than this with its front within arrive_zone_m of the line",
                               .range = params::above_to(0.0, 10.0)});
    v.field(arrive_zone_m, {.name = "arrive_zone_m", .unit = "m", .doc = "...its front within this of its stop line",
                            .range = params::above_to(0.0, 20.0)});
    v.field(release_m, {.name = "release_m", .unit = "m",
                        .doc = "all-way stop: the ego is held for its turn only while its centre is at most this far past its stop point",
                        .range = between(0.0, 10.0)});
    v.field(crossing_horizon_s, {.name = "crossing_horizon_s", .unit = "s",
                                 .doc = "all-way stop: a vehicle in the intersection that did not stop at its line before the ego holds it only while it reaches a conflict region with the ego's path within this time (0: only while in one); one that did holds it until past the ego's paths",
                                 .range = between(0.0, 60.0)});
    v.field(max_hold_s, {.name = "max_hold_s", .unit = "s",
                         .doc = "all-way stop: the order holds the ego at most this long after its stop (then the planner alone decides when to go)",
                         .range = between(0.0, 600.0)});
  }
  void validate(const std::string& where = "all_way_stop") const { params::validate(*this, where); }
};

/// One other vehicle of an all-way stop as the rule sees it at a step.
struct AllWayStopVehicle {
  int id = 0;               ///< stable
  double front_s_m = 0.0;   ///< its front's distance past its own stop line (< 0: before it)
  double speed_mps = 0.0;
  /// Past its line: the time until it reaches a conflict region with one of the ego's paths that
  /// neither has yet left (its position lies on a route of its arm that has one), at its speed;
  /// 0 while in one; infinity when it will not cross the ego's way.
  double crossing_in_s = std::numeric_limits<double>::infinity();
};

class AllWayStop {
 public:
  explicit AllWayStop(AllWayStopParams p = {}) : p_(p) {}

  /// The vehicles at time `t_s`; `ego_stopped`: the ego's full stop at its line is made (the ego's
  /// turn is counted from the first step it is).
  void update(double t_s, bool ego_stopped, std::span<const AllWayStopVehicle> others);
  /// The vehicle the ego must let go first (one in the intersection that holds it, else the earliest
  /// to have arrived among those with precedence), or nullopt when it is the ego's turn. Before the
  /// ego has made its stop, and from max_hold_s after it: nullopt.
  std::optional<int> yield_to() const { return yield_to_; }
  std::optional<double> ego_arrival_s() const { return ego_arrival_s_; }
  const AllWayStopParams& params() const { return p_; }

 private:
  struct Arrival {
    int id = 0;
    double t_s = 0.0;
  };
  const Arrival* arrival(int id) const;

  AllWayStopParams p_;
  std::vector<Arrival> arrivals_;  ///< first time each vehicle reached its line
  std::optional<double> ego_arrival_s_;
  std::optional<int> yield_to_;
};

}  // namespace ctp::scene
