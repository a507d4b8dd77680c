#pragma once
/// The one planner interface: anything that turns what the ego perceives into an acceleration and
/// a turn flag. The POMDP planner (leftturn/agent.h) is one; the rule-based baselines
/// (baselines/) are others. The simulator and the evaluation drive any of them alike.

#include <array>
#include <cstdint>
#include <iterator>
#include <span>
#include <string>
#include <vector>

#include "ctp/common/enum_names.h"
#include "ctp/scene/perception.h"

namespace ctp::scene {

/// A root action of a search and its value: what the planner weighed at a decision.
struct RootActionValue {
  double accel_mps2 = 0.0;
  bool turn = false;
  std::uint64_t visits = 0;
  double q = 0.0;
};

/// Which rule of the planner's safety layer replaced the search's action (none: it stood).
enum class Override : std::uint8_t {
  none,
  unsafe,        ///< the search's action was not safe for every plausible intention: the best safe one
  keep_options,  ///< it left the ego unable to stop comfortably before a region it may have to yield at
  clear_region,  ///< clearing another vehicle's path, which was safe, instead of stopping in it (or, trapped, anywhere unsafe)
  emergency,     ///< no comfortable action was safe: braking at the physical limit
  best_share,    ///< no action was safe for every intention: the one safe under the largest share
  fallback,      ///< nothing better: the yielding policy against every plausible intention
};
inline constexpr NamedValue<Override> kOverrideNames[] = {
    {Override::none, "none"},         {Override::unsafe, "unsafe"},         {Override::keep_options, "keep_options"},
    {Override::clear_region, "clear_region"}, {Override::emergency, "emergency"}, {Override::best_share, "best_share"},
    {Override::fallback, "fallback"}};
constexpr std::span<const NamedValue<Override>> enum_names(Override) { return kOverrideNames; }
inline constexpr std::size_t kNumOverrides = std::size(kOverrideNames);

/// One decision and why it was taken: the record the planner returns, the simulator keeps per
/// step and the outputs print (steps.csv, summary.json).
struct Decision {
  double accel_mps2 = 0.0;
  bool turn = false;
  int path = -1;                   ///< committed path after this decision (-1: none yet)
  bool fallback = false;           ///< the safe fallback decided, not the search
  /// Emergency braking: no comfortable action was safe, and braking at the physical limit was
  /// (accel_mps2 is then that limit, built up at the emergency jerk).
  bool emergency_brake = false;
  bool shielded = false;           ///< the safety shield replaced the search's action
  Override override_rule = Override::none;  ///< which of the safety layer's rules did
  /// No action kept every plausible intention combination avoidable; the shield took the one safe
  /// under the largest share of the belief (`safe_share`, in [0, 1]).
  bool no_safe_action = false;
  double safe_share = 1.0;
  double search_accel_mps2 = 0.0;  ///< the search's own recommendation, before the planner's rules (rule-based agents: the action)
  bool search_turn = false;
  double planning_ms = 0.0;        ///< the whole decision, wall time
  std::uint64_t iterations = 0;    ///< search iterations (0 for rule-based agents)
  /// The planner's fixed capacity (kMaxOthers) at this decision: vehicles that took the slot of a
  /// held vehicle still relevant to the ego, and perceived vehicles not held (less relevant than
  /// every held one). 0 for agents without a capacity; a vehicle that took the slot of one that
  /// had left is not counted.
  int vehicles_replaced = 0;
  int vehicles_not_held = 0;
  std::vector<int> vehicle_ids;    ///< order of `beliefs` (empty for agents without beliefs)
  std::vector<std::array<double, kNumIntentions>> beliefs;
  /// Every root action of the search with its value (empty for agents without a search); kept
  /// per step for the replay viewer.
  std::vector<RootActionValue> root_actions;
};

class Agent {
 public:
  virtual ~Agent() = default;
  virtual Decision decide(const Perception& input) = 0;
  virtual std::string name() const = 0;
};

}  // namespace ctp::scene
