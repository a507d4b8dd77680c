#pragma once
/// Planner profiles: named sets of parameter values applied together. `paper` (the default: the
/// declarations' values) is the paper's planner: accelerations -4 to 4 m/s^2 applied at once,
/// line-arc-line paths. `comfort` drives within nuPlan's comfort bounds: the ego's acceleration
/// moves at a bounded jerk (braking to a stop fades out), accelerations -4 to 2 m/s^2, clothoid
/// transitions into and out of the arcs, a speed envelope that bounds yaw rate and yaw
/// acceleration, emergency braking kept for when no comfortable action is safe, and a shield that
/// also checks observed accelerations and vehicles moving off, keeps the option to yield and clears
/// a region it is inside, and the road-geometry quarter circle among the candidate paths
/// (docs/planner.md; its figures and what it still misses: docs/results.md).
/// Fields given beside a profile override it.

#include "ctp/common/enum_names.h"
#include "ctp/intersection/turn.h"
#include "ctp/leftturn/planner.h"

namespace ctp::leftturn {

enum class Profile { comfort, paper };
inline constexpr NamedValue<Profile> kProfileNames[] = {{Profile::comfort, "comfort"}, {Profile::paper, "paper"}};
constexpr std::span<const NamedValue<Profile>> enum_names(Profile) { return kProfileNames; }

/// `m` with the paper's ego: the actions -4 to 4 m/s^2 applied at once, no emergency braking, no
/// yaw bounds on the speed envelope (the declarations' defaults).
ModelParams paper_model(ModelParams m = {});
/// `m` with the comfort profile's ego: scene::EgoLimits' jerk, emergency braking and yaw bounds,
/// accelerations -4 to 2 m/s^2.
ModelParams comfort_model(ModelParams m = {});

/// Sets the fields `profile` fixes in the planner's parameters and the ego's path parameters.
void apply_profile(Profile profile, PlannerParams& planner, intersection::PathParams& paths);

}  // namespace ctp::leftturn
