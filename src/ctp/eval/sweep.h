#pragma once
/// Sweep files (YAML, docs/evaluation.md): which planners to compare and the space of scenarios
/// they are compared on, as a grid or as random draws. Every episode is (scenario k, planner p)
/// with index k * planners + p; its seed derives from the sweep's seed and k alone, so every
/// planner meets the same world (a paired comparison) and any episode can be rerun by itself.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "ctp/intersection/intersection.h"
#include "ctp/io/yaml_reader.h"
#include "ctp/sim/episode.h"

namespace ctp::eval {

enum class AgentKind { pomdp, gap_acceptance, cautious };
std::string_view to_string(AgentKind k);

/// Parameters of the rule-based agents (gap acceptance and cautious).
struct RuleParams {
  /// Gap acceptance: go when every conflicting vehicle is at least this far in time from the
  /// conflict region (measured as if the ego were at its stop point). Drivers accept gaps of about
  /// 4 to 5 s and more (critical gaps of left turns from the major road, HCM 2010 Ch. 19: 4.1 s
  /// base; field studies 4-5 s).
  double gap_s = 4.5;
  /// The one candidate path the agent drives (0: the first CTP).
  int path = 0;
  double go_accel_mps2 = 2.0;    ///< acceleration when going (up to the model's v_ref and the speed envelope)
  double brake_mps2 = 3.0;       ///< comfortable braking towards the stop point
  double stop_margin_m = 1.0;    ///< stop this far before the first threatened conflict region
  double creep_mps = 2.0;        ///< speed towards the stop point while waiting
  double lateral_gate_m = 1.75;  ///< an intention is ruled out once the vehicle is this far off its route
  /// Cautious: an oncoming vehicle can reach a region if it could, accelerating at other_accel_mps2
  /// up to other_max_mps, before the ego (going now) has cleared the region plus margin_s.
  double other_accel_mps2 = 2.0;
  double other_max_mps = 14.0;
  double margin_s = 1.0;
  /// Throws InvalidInputError naming `field`.
  void validate(const std::string& field) const;
};

struct PlannerSpec {
  std::string name;
  AgentKind kind = AgentKind::pomdp;
  lt::PathFamily paths = lt::PathFamily::ctp;
  lt::SolverKind solver = lt::SolverKind::abt;
  bool oracle = false;
  /// kind pomdp: told each vehicle's true intention once it is within this distance of its stop
  /// line (lt::PlannerParams::told_within_m); not the regret reference.
  std::optional<double> told_within_m{};
  RuleParams rule{};
};

/// How a scenario's vehicles behave (one per scenario, applied as documented in docs/evaluation.md).
enum class Variant { constant_speed, slow_to_turn, noisy, late_appearance, change_of_mind };
std::string_view to_string(Variant v);

struct ScenarioSpace {
  std::vector<std::string> intersection_names;
  std::vector<ix::IntersectionSpec> intersections;
  std::vector<int> counts{1};                       ///< oncoming vehicles, 1..8
  std::vector<ix::Intention> intentions{ix::Intention::left, ix::Intention::straight, ix::Intention::right};
  std::vector<double> speeds_mps{8.0};              ///< oncoming cruise speed
  std::vector<double> gaps_m{30.0};                 ///< first vehicle's distance before its stop line
  std::vector<double> headways_m{20.0};             ///< distance between successive vehicles
  std::vector<Variant> behaviours{Variant::constant_speed};
  std::vector<sim::DrivingStyle> styles{sim::DrivingStyle::neutral};
  std::vector<double> ego_speeds_mps{6.0};
  std::vector<double> ego_distances_m{20.0};
  double appear_s = 2.0;     ///< late_appearance: when the last vehicle appears
  double change_at_s = 1.0;  ///< change_of_mind: when the first vehicle changes its intention
  /// The arm the oncoming vehicles arrive on; nullopt ("opposite", the default): the arm opposite
  /// each intersection's ego approach.
  std::optional<ix::Arm> approach;
};

enum class SweepMode { grid, random };

struct SweepSpec {
  std::string name = "sweep";
  std::uint64_t seed = 1;
  SweepMode mode = SweepMode::grid;
  std::size_t draws = 0;    ///< random mode: number of scenarios
  std::size_t repeats = 1;  ///< grid mode: seeds per grid point
  ScenarioSpace space;
  std::vector<PlannerSpec> planners;
  sim::Scenario base;       ///< planner parameters, budget, world parameters shared by every episode

  std::size_t num_scenarios() const;
  std::size_t num_episodes() const { return num_scenarios() * planners.size(); }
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
  sim::Scenario scenario_def;
};

/// Strict parse (unknown fields and impossible values throw InvalidInputError with file:line:col).
SweepSpec parse_sweep(const io::YamlValue& root, const std::string& base_dir);
SweepSpec load_sweep_file(const std::string& path);

/// The seed of scenario k of a sweep (shared by its planners).
std::uint64_t scenario_seed(std::uint64_t sweep_seed, std::size_t scenario);
/// Resolves episode `index` (< num_episodes()); throws InvalidInputError when out of range.
EpisodeSpec make_episode(const SweepSpec& sweep, std::size_t index);

/// The agent that runs planner `p` in `episode`.
std::unique_ptr<sim::Agent> make_agent(const PlannerSpec& p, const sim::Scenario& scenario);

}  // namespace ctp::eval
