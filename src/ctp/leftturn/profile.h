#pragma once
/// Planner profiles: named sets of parameter values applied together. `comfort` (the default) is
/// the planner as it ships: the ego's acceleration moves at a bounded jerk, its paths have clothoid
/// transitions, the speed envelope bounds yaw rate and yaw acceleration, emergency braking is kept
/// for when no comfortable action is safe, and the shield also checks observed accelerations,
/// vehicles moving off, keeps the option to yield and clears a region it is inside. `paper` is the
/// paper's planner: accelerations -4 to 4 m/s^2 applied at once, line-arc-line paths, none of the
/// above. Fields given beside a profile override it.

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

/// Sets the fields `profile` fixes in the planner's parameters and the ego's path parameters.
void apply_profile(Profile profile, PlannerParams& planner, intersection::PathParams& paths);

}  // namespace ctp::leftturn
