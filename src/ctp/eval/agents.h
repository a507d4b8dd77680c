#pragma once
/// Rule-based planners to compare the POMDP planner with, behind the simulator's one agent
/// interface (sim::Agent). Both drive one candidate path (RuleParams::path, the first CTP by
/// default), approach a stop point before the first threatened conflict region, and go when their
/// rule says the way is clear. Neither knows intentions: every intention still consistent with a
/// vehicle's position (within lateral_gate_m of its route) is a threat.

#include <map>
#include <string>
#include <vector>

#include "ctp/eval/sweep.h"
#include "ctp/leftturn/scene.h"
#include "ctp/sim/agent.h"

namespace ctp::eval {

/// One conflict region of the driven path with one plausible route of a perceived vehicle that
/// neither the ego nor the vehicle has passed yet.
struct Threat {
  int vehicle = 0;
  int intention = 0;
  double other_s_m = 0.0;  ///< the vehicle's arc length on that route
  double other_v_mps = 0.0;
  ix::ConflictRegion region;
};

/// The ego's "go now" profile: times at which it reaches arc lengths when accelerating at
/// go_accel up to min(v_ref, the speed envelope).
class GoProfile {
 public:
  GoProfile(const lt::Scene& scene, int path, double s_m, double v_mps, double v_ref_mps, double accel_mps2,
            double horizon_s = 40.0);
  /// Time to reach arc length s (0 if already there; +inf past the horizon).
  double time_to(double s_m) const;

 private:
  std::vector<double> t_, s_;
};

class RuleAgent : public sim::Agent {
 public:
  RuleAgent(const ix::Intersection& x, const lt::PlannerParams& pp, RuleParams rule, std::string name);
  sim::AgentDecision decide(const lt::PlannerInput& input) override;
  std::string name() const override { return name_; }
  int path() const { return path_; }
  /// The threats of the last decision.
  const std::vector<Threat>& threats() const { return threats_; }
  const lt::Scene& scene() const { return scene_; }

 protected:
  /// True if the agent may go now, given the unresolved threats, the arc length of its stop point
  /// and the go-now profile.
  virtual bool clear(const std::vector<Threat>& threats, double stop_s_m, const GoProfile& go) const = 0;
  const RuleParams& rule() const { return rule_; }

 private:
  lt::Scene scene_;
  RuleParams rule_;
  lt::ModelParams model_;
  std::string name_;
  int path_ = 0;
  std::map<int, int> index_;  ///< caller's vehicle id -> scene index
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

}  // namespace ctp::eval
