#include "ctp/leftturn/path_choice.h"

#include <algorithm>
#include <limits>

#include "ctp/leftturn/policies.h"
#include "ctp/leftturn/shield.h"

namespace ctp::leftturn {

double yielding_pass_time_s(const Model& m, State s, int horizon_steps) {
  const ModelParams& mp = m.params();
  const scene::EgoPath& p = m.scene().ego_path(s.path);
  constexpr double kCollision_s = 10.0;
  Model::Proximity near;  // clearance checks remembered along the chain (the same steps)
  for (int k = 0; k < horizon_steps; ++k) {
    if (s.ego_s_m >= p.exit_s_m) return k * mp.step_s;
    s = m.move(s, yield_action(m, s), nullptr, nullptr, near);
    if (s.status == Status::collision) return horizon_steps * mp.step_s + kCollision_s;
  }
  if (s.ego_s_m >= p.exit_s_m) return horizon_steps * mp.step_s;
  return horizon_steps * mp.step_s + (p.exit_s_m - s.ego_s_m) / mp.v_ref_mps;
}

RoadGeometryChoice road_geometry_choice(const Model& m, const IntentionFilter& filter, const State& base, double min_prob,
                                        int max_hypotheses, int horizon_steps) {
  const std::vector<JointHypothesis> hs = joint_hypotheses(filter, base, min_prob, max_hypotheses);
  RoadGeometryChoice c;
  double total = 0.0;
  for (const JointHypothesis& h : hs) {
    State s = h.state;
    s.path = 0;
    const double rg = yielding_pass_time_s(m, s, horizon_steps);
    double later = std::numeric_limits<double>::infinity();
    for (int p = 1; p < m.scene().num_paths(); ++p) {
      if (m.scene().ego_path(p).turn_s_m < h.state.ego_s_m) continue;  // already past its CTP
      s.path = static_cast<std::int8_t>(p);
      later = std::min(later, yielding_pass_time_s(m, s, horizon_steps));
    }
    if (!(later < std::numeric_limits<double>::infinity())) later = rg;
    c.road_geometry_s += h.p * rg;
    c.later_s += h.p * later;
    total += h.p;
  }
  if (total > 0.0) {
    c.road_geometry_s /= total;
    c.later_s /= total;
  }
  return c;
}

}  // namespace ctp::leftturn
