#pragma once
/// Sweep files (YAML, docs/evaluation.md): which planners to compare and the space of scenarios
/// they are compared on, as a grid or as random draws. Every episode is (scenario k, planner p)
/// with index k * planners + p; its seed derives from the sweep's seed and k alone, so every
/// planner meets the same world (a paired comparison) and any episode can be rerun by itself.

#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "ctp/baselines/rules.h"
#include "ctp/common/enum_names.h"
#include "ctp/common/params.h"
#include "ctp/eval/scenario.h"
#include "ctp/intersection/intersection.h"
#include "ctp/leftturn/profile.h"

namespace ctp::eval {

enum class AgentKind { pomdp, gap_acceptance, cautious };
inline constexpr NamedValue<AgentKind> kAgentKindNames[] = {
    {AgentKind::pomdp, "pomdp"}, {AgentKind::gap_acceptance, "gap_acceptance"}, {AgentKind::cautious, "cautious"}};
constexpr std::span<const NamedValue<AgentKind>> enum_names(AgentKind) { return kAgentKindNames; }
inline std::string_view to_string(AgentKind k) { return name_of(k); }

struct PlannerSpec {
  std::string name;
  AgentKind kind = AgentKind::pomdp;
  scene::PathFamily paths = scene::PathFamily::ctp;
  leftturn::SolverKind solver = leftturn::SolverKind::abt;
  bool oracle = false;
  /// kind pomdp: told each vehicle's true intention once it is within this distance of its stop
  /// line (leftturn::PlannerParams::told_within_m); not the regret reference.
  std::optional<double> told_within_m{};
  /// A profile (leftturn/profile.h) applied over the base planner: the POMDP planner's, and for
  /// every kind the ego's controller and paths.
  std::optional<leftturn::Profile> profile{};
  baselines::RuleParams rule{};

  template <typename V>
  void describe(V& v) {
    v.field(name, {.name = "name", .doc = "the planner's name in the tables (no spaces or commas)"});
    v.field(kind, {.name = "kind", .doc = "the POMDP planner, or a rule-based one"});
    v.field(paths, {.name = "paths", .doc = "pomdp: the candidate paths"});
    v.field(solver, {.name = "solver", .doc = "pomdp: the online solver"});
    v.field(oracle, {.name = "oracle", .doc = "pomdp: told every intention (the regret reference; at most one per sweep)"});
    v.field(told_within_m, {.name = "told_within_m", .unit = "m", .doc = "pomdp: told each intention within this distance of the stop line",
                            .range = params::between(0.0, 1000.0), .unset = "never told"});
    v.field(profile, {.name = "profile", .doc = "a profile applied over the base planner: the POMDP planner's values and, for every kind, the ego's controller and paths (docs/planner.md)",
                      .unset = "the base planner's (the defaults: comfort)"});
    v.flatten(rule);
  }
  /// A name fit for a CSV column; rule-based kinds without POMDP fields and the reverse.
  void check_relations(const std::string& where) const;
  void validate(const std::string& where) const { params::validate(*this, where); }
};

/// How a scenario's vehicles behave (one per scenario, applied as documented in docs/evaluation.md).
enum class Variant { constant_speed, slow_to_turn, noisy, late_appearance, change_of_mind, creeping, stopped, speed_change, mixed };
inline constexpr NamedValue<Variant> kVariantNames[] = {{Variant::constant_speed, "constant_speed"},
                                                        {Variant::slow_to_turn, "slow_to_turn"},
                                                        {Variant::noisy, "noisy"},
                                                        {Variant::late_appearance, "late_appearance"},
                                                        {Variant::change_of_mind, "change_of_mind"},
                                                        {Variant::creeping, "creeping"},
                                                        {Variant::stopped, "stopped"},
                                                        {Variant::speed_change, "speed_change"},
                                                        {Variant::mixed, "mixed"}};
constexpr std::span<const NamedValue<Variant>> enum_names(Variant) { return kVariantNames; }
inline std::string_view to_string(Variant v) { return name_of(v); }

struct ScenarioSpace {
  std::vector<std::string> intersection_names;
  std::vector<intersection::IntersectionSpec> intersections;
  std::vector<int> counts{1};                       ///< oncoming vehicles, 1..8
  std::vector<intersection::Intention> intentions{intersection::Intention::left, intersection::Intention::straight, intersection::Intention::right};
  std::vector<double> speeds_mps{8.0};              ///< oncoming cruise speed
  std::vector<double> gaps_m{30.0};                 ///< first vehicle's distance before its stop line
  std::vector<double> headways_m{20.0};             ///< distance between successive vehicles
  std::vector<Variant> behaviours{Variant::constant_speed};
  std::vector<sim::DrivingStyle> styles{sim::DrivingStyle::neutral};
  std::vector<double> ego_speeds_mps{6.0};
  std::vector<double> ego_distances_m{20.0};
  double appear_s = 2.0;     ///< late_appearance: when the last vehicle appears
  double change_at_s = 1.0;  ///< change_of_mind: when the first vehicle changes its intention
  // Drawn per vehicle (from a stream of their own: a sweep without these variants draws as before).
  std::vector<int> lanes{0};                    ///< inbound lanes (beyond an arm's lanes: its outermost)
  std::vector<double> creep_speeds_mps{1.0};    ///< creeping: the speed held until moving off
  std::vector<double> move_off_s{2.0};          ///< creeping, stopped: when it moves off
  std::vector<double> speed_change_at_s{1.5};   ///< speed_change: when the cruise speed changes
  std::vector<double> speed_change_to_mps{3.0, 12.0};  ///< speed_change: the new cruise speed
  std::vector<double> late_times_s;             ///< late_appearance: when it appears (empty: appear_s)
  std::vector<double> late_distances_m;         ///< late_appearance: where it appears (empty: its place in the queue)
  /// The arm the oncoming vehicles arrive on; nullopt ("opposite", the default): the arm opposite
  /// each intersection's ego approach.
  std::optional<intersection::Arm> approach;

  /// The lists and values of a sweep file's `scenarios:` section but `intersections` and
  /// `approach` (the sweep reader resolves those).
  template <typename V>
  void describe(V& v) {
    using params::between;
    v.field(counts, {.name = "oncoming", .doc = "numbers of oncoming vehicles", .range = between(1, scene::kMaxOthers), .min_items = 1, .max_items = 64});
    v.field(intentions, {.name = "intentions", .doc = "the first vehicle's intentions (the others draw theirs from this list)", .min_items = 1, .max_items = 3});
    v.field(speeds_mps, {.name = "speeds_mps", .unit = "m/s", .doc = "oncoming cruise speeds", .range = between(0.0, 25.0), .min_items = 1, .max_items = 1000});
    v.field(gaps_m, {.name = "gaps_m", .unit = "m", .doc = "the first vehicle's start before its stop line", .range = between(0.0, 200.0), .min_items = 1, .max_items = 1000});
    v.field(headways_m, {.name = "headways_m", .unit = "m", .doc = "distance between successive vehicles", .range = between(6.0, 200.0), .min_items = 1, .max_items = 1000});
    v.field(behaviours, {.name = "behaviours", .doc = "how the vehicles behave (one per scenario)", .min_items = 1, .max_items = 16});
    v.field(styles, {.name = "styles", .doc = "driving styles, drawn per vehicle", .min_items = 1, .max_items = 16});
    v.field(ego_speeds_mps, {.name = "ego_speeds_mps", .unit = "m/s", .doc = "the ego's start speeds", .range = between(0.0, 20.0), .min_items = 1, .max_items = 1000});
    v.field(ego_distances_m, {.name = "ego_distances_m", .unit = "m", .doc = "the ego's start before its stop line", .range = between(0.0, 200.0), .min_items = 1, .max_items = 1000});
    v.field(appear_s, {.name = "appear_s", .unit = "s", .doc = "late_appearance: when the last vehicle appears", .range = between(0.0, 3600.0)});
    v.field(change_at_s, {.name = "change_at_s", .unit = "s", .doc = "change_of_mind: when the first vehicle changes its intention", .range = between(0.0, 3600.0)});
    v.field(lanes, {.name = "lanes", .doc = "inbound lanes, drawn per vehicle (beyond an arm's lanes: its outermost)", .range = between(0, 15), .min_items = 1, .max_items = 16});
    v.field(creep_speeds_mps, {.name = "creep_speeds_mps", .unit = "m/s", .doc = "creeping: the speed held until it moves off, drawn per vehicle", .range = between(0.0, 5.0), .min_items = 1, .max_items = 1000});
    v.field(move_off_s, {.name = "move_off_s", .unit = "s", .doc = "creeping and stopped: when it moves off, drawn per vehicle", .range = between(0.0, 3600.0), .min_items = 1, .max_items = 1000});
    v.field(speed_change_at_s, {.name = "speed_change_at_s", .unit = "s", .doc = "speed_change: when its cruise speed changes, drawn per vehicle", .range = between(0.0, 3600.0), .min_items = 1, .max_items = 1000});
    v.field(speed_change_to_mps, {.name = "speed_change_to_mps", .unit = "m/s", .doc = "speed_change: the new cruise speed, drawn per vehicle", .range = between(0.0, 25.0), .min_items = 1, .max_items = 1000});
    v.field(late_times_s, {.name = "late_times_s", .unit = "s", .doc = "late_appearance: when it appears, drawn (empty: appear_s)", .range = between(0.0, 3600.0), .max_items = 1000});
    v.field(late_distances_m, {.name = "late_distances_m", .unit = "m", .doc = "late_appearance: how far before its stop line it appears, drawn (empty: its place in the queue)", .range = between(0.0, 200.0), .max_items = 1000});
  }
};

/// The most episodes one sweep may hold (docs/evaluation.md, "Limits"): scenarios (the grid's
/// product, or draws) times planners, counted without wrapping.
inline constexpr std::size_t kMaxEpisodes = 10000000;

enum class SweepMode { grid, random };
inline constexpr NamedValue<SweepMode> kSweepModeNames[] = {{SweepMode::grid, "grid"}, {SweepMode::random, "random"}};
constexpr std::span<const NamedValue<SweepMode>> enum_names(SweepMode) { return kSweepModeNames; }

struct SweepSpec {
  std::string name = "sweep";
  std::uint64_t seed = 1;
  SweepMode mode = SweepMode::grid;
  std::size_t draws = 0;    ///< random mode: number of scenarios
  std::size_t repeats = 1;  ///< grid mode: seeds per grid point
  ScenarioSpace space;
  std::vector<PlannerSpec> planners;
  Scenario base;            ///< planner parameters, budget, world parameters shared by every episode

  template <typename V>
  void describe(V& v) {
    v.field(name, {.name = "name", .doc = "the sweep's name"});
    v.field(seed, {.name = "seed", .doc = "seeds every scenario (with its index)"});
    v.field(mode, {.name = "mode", .doc = "every combination of the lists (grid), or random draws from them"});
    v.field(draws, {.name = "draws", .doc = "random mode: number of scenarios", .range = params::between(0, 10000000)});
    v.field(repeats, {.name = "repeats", .doc = "grid mode: seeds per grid point", .range = params::between(1, 1000000)});
  }

  /// The number of scenarios (saturates at SIZE_MAX instead of wrapping).
  std::size_t num_scenarios() const;
  /// Scenarios times planners (saturates at SIZE_MAX instead of wrapping).
  std::size_t num_episodes() const {
    const std::size_t n = num_scenarios();
    if (!planners.empty() && n > std::numeric_limits<std::size_t>::max() / planners.size()) return std::numeric_limits<std::size_t>::max();
    return n * planners.size();
  }
  /// Index of the oracle planner (the regret reference), or -1.
  int oracle_index() const;
};

/// One episode, fully resolved.
struct EpisodeSpec {
  std::size_t index = 0;
  std::size_t scenario = 0;
  std::size_t planner = 0;
  std::uint64_t seed = 0;
  std::string intersection;
  Variant behaviour = Variant::constant_speed;
  Scenario scenario_def;
};

/// The seed of scenario k of a sweep (shared by its planners).
std::uint64_t scenario_seed(std::uint64_t sweep_seed, std::size_t scenario);
/// Resolves episode `index` (< num_episodes()); throws InvalidInputError when out of range.
EpisodeSpec make_episode(const SweepSpec& sweep, std::size_t index);

/// The agent that runs planner `p` in `scenario`.
std::unique_ptr<scene::Agent> make_agent(const PlannerSpec& p, const Scenario& scenario);
/// What a rule-based agent knows of the ego, from a scenario's planner parameters.
baselines::RuleEgo rule_ego(const leftturn::PlannerParams& pp);

}  // namespace ctp::eval
