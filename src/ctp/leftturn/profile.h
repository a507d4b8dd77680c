#pragma once
/// Planner profiles: named sets of parameter values applied together. `comfort` (the default: the
/// declarations' values) drives within nuPlan's comfort bounds: the ego's acceleration moves at a
/// bounded jerk (braking to a stop fades out), accelerations -4 to 2 m/s^2, clothoid transitions
/// into and out of the arcs, a speed envelope that bounds yaw rate and yaw acceleration, emergency
/// braking kept for when no comfortable action is safe, a shield that also checks observed
/// accelerations and vehicles moving off, keeps the option to yield and clears a region it is
/// inside, the road-geometry quarter circle among the candidate paths, and path choice at its CTP.
/// `paper` is the paper's planner, for reproducing the paper: accelerations -4 to 4 m/s^2 applied
/// at once, line-arc-line paths at the ratios alone, the paper's shield (docs/planner.md; the
/// figures of each and what they still miss: docs/results.md).
/// Fields given beside a profile override it.

#include "ctp/common/enum_names.h"
#include "ctp/intersection/turn.h"
#include "ctp/leftturn/planner.h"

namespace ctp::leftturn {

enum class Profile { comfort, paper };
inline constexpr NamedValue<Profile> kProfileNames[] = {{Profile::comfort, "comfort"}, {Profile::paper, "paper"}};
constexpr std::span<const NamedValue<Profile>> enum_names(Profile) { return kProfileNames; }

/// `m` with the paper's ego: the actions -4 to 4 m/s^2 applied at once, no emergency braking, no
/// yaw bounds on the speed envelope.
ModelParams paper_model(ModelParams m = {});
/// `m` with the comfort profile's ego (the declarations' defaults): scene::EgoLimits' jerk,
/// emergency braking and yaw bounds, accelerations -4 to 2 m/s^2.
ModelParams comfort_model(ModelParams m = {});

/// Sets the fields `profile` fixes in the planner's parameters and the ego's path parameters.
void apply_profile(Profile profile, PlannerParams& planner, intersection::PathParams& paths);

}  // namespace ctp::leftturn
