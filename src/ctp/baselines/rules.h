#pragma once
/// Rule-based planners to compare the POMDP planner with, behind the one planner interface
/// (scene::Agent); they need no POMDP code. Both drive one candidate path (RuleParams::path, the first CTP by
/// default), approach a stop point before the first threatened conflict region, and go when their
/// rule says the way is clear. Neither knows intentions: every intention still consistent with a
/// vehicle's position (within lateral_gate_m of its route) is a threat.

#include <string>
#include <vector>

#include "ctp/common/params.h"
#include "ctp/scene/agent.h"
#include "ctp/scene/scene.h"

namespace ctp::baselines {

/// Parameters of the rule-based agents (gap acceptance and cautious).
struct RuleParams {
  /// Gap acceptance: go when every conflicting vehicle is at least this far in time from the
  /// conflict region (measured as if the ego were at its stop point). Drivers accept gaps of about
  /// 4 to 5 s and more (critical gaps of left turns from the major road, HCM 2010 Ch. 19: 4.1 s
  /// base; field studies 4-5 s).
  double gap_s = 4.5;
  /// The one candidate path the agent drives, numbered from 1 (1: the first CTP).
  int path = 1;
  double go_accel_mps2 = 2.0;    ///< acceleration when going (up to v_ref and the speed envelope)
  double brake_mps2 = 3.0;       ///< comfortable braking towards the stop point
  double stop_margin_m = 1.0;    ///< stop this far before the first threatened conflict region
  double creep_mps = 2.0;        ///< speed towards the stop point while waiting
  double lateral_gate_m = 1.75;  ///< an intention is ruled out once the vehicle is this far off its route
  /// Cautious: an oncoming vehicle can reach a region if it could, accelerating at other_accel_mps2
  /// up to other_max_mps, before the ego (going now) has cleared the region plus margin_s.
  double other_accel_mps2 = 2.0;
  double other_max_mps = 14.0;
  double margin_s = 1.0;

  template <typename V>
  void describe(V& v) {
    using params::between;
    v.field(gap_s, {.name = "gap_s", .unit = "s", .doc = "gap acceptance: the smallest gap in time accepted", .range = between(0.0, 30.0)});
    v.field(path, {.name = "path", .doc = "the one candidate path driven (1: the first CTP)", .range = between(1, 16)});
    v.field(go_accel_mps2, {.name = "go_accel_mps2", .unit = "m/s^2", .doc = "acceleration when going", .range = params::above_to(0.0, 6.0)});
    v.field(brake_mps2, {.name = "brake_mps2", .unit = "m/s^2", .doc = "comfortable braking towards the stop point", .range = params::above_to(0.0, 8.0)});
    v.field(stop_margin_m, {.name = "stop_margin_m", .unit = "m", .doc = "stop this far before the first threatened conflict region", .range = between(0.0, 10.0)});
    v.field(creep_mps, {.name = "creep_mps", .unit = "m/s", .doc = "speed towards the stop point while waiting", .range = between(0.0, 10.0)});
    v.field(lateral_gate_m, {.name = "lateral_gate_m", .unit = "m", .doc = "an intention is ruled out once the vehicle is this far off its route", .range = params::above_to(0.0, 10.0)});
    v.field(other_accel_mps2, {.name = "other_accel_mps2", .unit = "m/s^2", .doc = "cautious: the acceleration an oncoming vehicle could have", .range = between(0.0, 8.0)});
    v.field(other_max_mps, {.name = "other_max_mps", .unit = "m/s", .doc = "cautious: ...up to this speed", .range = params::above_to(0.0, 40.0)});
    v.field(margin_s, {.name = "margin_s", .unit = "s", .doc = "cautious: margin after the ego has cleared a region", .range = between(0.0, 30.0)});
  }
  /// Throws FieldError naming the field.
  void validate(const std::string& where) const { params::validate(*this, where); }
};

/// What a rule-based agent knows of the ego: its size, its speed envelope, the clearance that
/// defines conflict regions, the speed it aims for and how often it decides.
struct RuleEgo {
  scene::VehicleSize size{};
  scene::EgoLimits limits{};
  double conflict_clearance_m = 1.3;
  double v_ref_mps = 7.0;
  double step_s = 0.5;
};

/// One conflict region of the driven path with one plausible route of a perceived vehicle that
/// neither the ego nor the vehicle has passed yet.
struct Threat {
  int vehicle = 0;  ///< the caller's id of the vehicle (PerceivedVehicle::id)
  int intention = 0;
  double other_s_m = 0.0;  ///< the vehicle's arc length on that route
  double other_v_mps = 0.0;
  intersection::ConflictRegion region;
};

/// The ego's "go now" profile: times at which it reaches arc lengths when accelerating at
/// go_accel up to min(v_ref, the speed envelope).
class GoProfile {
 public:
  GoProfile(const scene::Scene& scene, int path, double s_m, double v_mps, double v_ref_mps, double accel_mps2,
            double horizon_s = 40.0);
  /// Time to reach arc length s (0 if already there; +inf past the horizon).
  double time_to(double s_m) const;

 private:
  std::vector<double> t_, s_;
};

class RuleAgent : public scene::Agent {
 public:
  /// Throws InvalidInputError for a path the intersection does not have.
  RuleAgent(const intersection::Intersection& x, const RuleEgo& ego, RuleParams rule, std::string name);
  scene::Decision decide(const scene::Perception& input) override;
  std::string name() const override { return name_; }
  int path() const { return path_; }
  /// The threats of the last decision.
  const std::vector<Threat>& threats() const { return threats_; }
  const scene::Scene& scene() const { return scene_; }

 protected:
  /// True if the agent may go now, given the unresolved threats, the arc length of its stop point
  /// and the go-now profile.
  virtual bool clear(const std::vector<Threat>& threats, double stop_s_m, const GoProfile& go) const = 0;
  const RuleParams& rule() const { return rule_; }

 private:
  /// threats_: the conflict regions ahead of the ego (at s_m) of every plausible route of every
  /// perceived vehicle.
  void collect_threats(const scene::Perception& in, double s_m);

  scene::Scene scene_;
  RuleParams rule_;
  RuleEgo ego_;
  std::string name_;
  int path_ = 0;
  std::vector<Threat> threats_;
};

/// Gap acceptance (production stacks, human critical gaps): go when every threatened region is at
/// least gap_s away in time for its vehicle at its current speed, counted from when the ego would
/// be at its stop point.
class GapAcceptanceAgent : public RuleAgent {
 public:
  using RuleAgent::RuleAgent;

 protected:
  bool clear(const std::vector<Threat>& threats, double stop_s_m, const GoProfile& go) const override;
};

/// Cautious: go only when no vehicle could reach a threatened region, even accelerating
/// (other_accel_mps2 up to other_max_mps), before the ego going now has cleared it plus margin_s.
class CautiousAgent : public RuleAgent {
 public:
  using RuleAgent::RuleAgent;

 protected:
  bool clear(const std::vector<Threat>& threats, double stop_s_m, const GoProfile& go) const override;
};

/// Earliest time to cover `distance_m` from speed v, accelerating at `accel` up to `vmax`.
double earliest_arrival_s(double distance_m, double v_mps, double accel_mps2, double vmax_mps);

}  // namespace ctp::baselines
