#pragma once
/// Path choice at the road-geometry path's CTP. With the road-geometry quarter circle among the
/// candidates (paths.road_geometry_path: its CTP at the start of the turn, s = 0), an uncommitted
/// ego that runs past s = 0 while an intention is unresolved (delayed commitment) gives that path
/// up for good, and then turns at a later, tighter CTP even where waiting on the wide arc would
/// have been quicker. Before it passes s = 0 the planner weighs the two: the expected time to pass
/// on the road-geometry path against that of the best later CTP, each by the yielding policy over
/// the belief's most probable joint intention hypotheses (the later CTPs chosen per hypothesis:
/// the most the delay could gain), and commits to the road-geometry path when it is no later.

#include <array>
#include <vector>

#include "ctp/leftturn/intention_filter.h"
#include "ctp/leftturn/model.h"

namespace ctp::leftturn {

/// Expected times to pass (s from now) of the two choices at the road-geometry CTP.
struct RoadGeometryChoice {
  double road_geometry_s = 0.0;  ///< committed to the road-geometry path now
  double later_s = 0.0;          ///< the best later CTP, chosen per hypothesis
};

/// The time (s from the state's time) until the ego on `s.path` (committed), following the
/// yielding policy against the state's intentions, passes its path's exit; `horizon_steps`
/// decision steps at most (then the rest at v_ref); a collision counts as the horizon and 10 s.
double yielding_pass_time_s(const Model& m, State s, int horizon_steps);

/// RoadGeometryChoice for the ego in `base` (its vehicles set per hypothesis from `filter`:
/// the `max_hypotheses` most probable joint hypotheses of the intentions with belief >= min_prob,
/// weighted by their probability). Path 0 must be the road-geometry path (turn_s_m 0).
RoadGeometryChoice road_geometry_choice(const Model& m, const IntentionFilter& filter, const State& base, double min_prob,
                                        int max_hypotheses, int horizon_steps);

}  // namespace ctp::leftturn
