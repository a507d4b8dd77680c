#pragma once
/// The omniscient avoidability check of a collision (or of coming closer than the safe distance):
/// was there, from the moment the other vehicle first became visible, an ego motion within the
/// physical limits that avoided it against every vehicle's true motion (the world's record)?
///
/// The search: from the ego's recorded state when that vehicle appeared, on its committed path or
/// on any path whose turn still lies ahead, every two-phase command (a first acceleration held for
/// a while, then a second one, on a grid of 1 m/s^2 and 0.25 to 5 s), each reached at the
/// controller's jerk (full braking at its own jerk, to the physical limit), the speed kept within
/// [0, 20] m/s and the lateral acceleration v^2 kappa within the physical limit (a motion that would skid is not counted).
/// Each motion is followed until the ego leaves its path or `horizon_after_s` after the event,
/// against every vehicle as it appears. A motion found is proof that the event was avoidable; none
/// found means none of the family of motions avoids it (the family is stated by `motions`).

#include <optional>
#include <string>

#include "ctp/sim/world.h"

namespace ctp::sim {

/// The physical limits of the check: the car's, whatever its planner's profile assumes (the
/// controller's jerk in normal driving is the profile's, World::limits()).
struct AvoidabilityParams {
  double max_accel_mps2 = 4.0;    ///< the strongest acceleration the ego's engine gives
  double brake_mps2 = 8.0;        ///< the hardest braking (a dry road's friction)
  double brake_jerk_mps3 = 40.0;  ///< how fast full braking builds up
  double grip_mps2 = 8.0;         ///< the largest lateral acceleration v^2 kappa the tyres hold
  double horizon_after_s = 4.0;   ///< how long after the event a motion must stay clear
};

/// The check's verdict and its evidence.
struct Avoidability {
  bool avoidable = false;
  int vehicle_id = -1;          ///< the vehicle the event was with
  double visible_s = 0.0;       ///< when that vehicle first became visible: the search starts there
  double event_s = 0.0;         ///< when the clearance first fell below the threshold
  /// The smallest clearance (m, footprint to footprint, against every vehicle) kept by the motion
  /// found, or the largest one any motion kept when none avoids the event.
  double best_margin_m = 0.0;
  /// That motion, "PATH:A1/T/A2" (A1 m/s^2 for T s, then A2): e.g. "ctp2:-8.0/1.50/+0.0".
  std::string motion;
  int motions = 0;              ///< motions tried
};

/// The check of the first moment the ego's footprint came within `clearance_m` of another
/// vehicle's (0: overlapped them, a collision); nullopt when it never did. `world` is the world
/// after its episode, its vehicle record extended at least `horizon_after_s` past the event
/// (World::extend_vehicle_record).
std::optional<Avoidability> check_avoidability(const World& world, double clearance_m, const AvoidabilityParams& params = {});

/// Runs the check on a finished episode's world: for its collision (clearance 0), else for its
/// coming closer than the safe distance; nullopt when neither happened. Extends the world's
/// vehicle record as the check needs.
std::optional<Avoidability> label_episode(World& world, const AvoidabilityParams& params = {});

}  // namespace ctp::sim
