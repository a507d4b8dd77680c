#pragma once
/// The two policies of the left-turn model: going (commit and accelerate towards v_ref within the
/// comfort and curve-speed limits) and yielding (stop before the first conflict region still
/// threatened, go when clear). The search's leaf heuristic rolls both out; the safety shield and
/// the fallback use the yielding one against every plausible intention at once.

#include "ctp/leftturn/model.h"

namespace ctp::leftturn {

/// The going policy: commit and accelerate towards v_ref (within the comfort limit), braking early
/// enough for the arc ahead.
pomdp::Action go_action(const Model& m, const State& s);

/// The yielding policy: stop before the first conflict region still threatened (never inside
/// another region still to be crossed), go when clear. With a mask, against every intention the
/// mask allows for each vehicle at once (the planner's safety shield and fallback); without, against
/// each vehicle's intention in `s`.
pomdp::Action yield_action(const Model& m, const State& s, const IntentionMask* mask = nullptr);

}  // namespace ctp::leftturn
