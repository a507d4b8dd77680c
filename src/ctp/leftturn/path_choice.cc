#include "ctp/leftturn/path_choice.h"

#include <algorithm>
#include <limits>

#include "ctp/leftturn/policies.h"

namespace ctp::leftturn {

double yielding_pass_time_s(const Model& m, State s, int horizon_steps) {
  const ModelParams& mp = m.params();
  const scene::EgoPath& p = m.scene().ego_path(s.path);
  constexpr double kCollision_s = 10.0;
  for (int k = 0; k < horizon_steps; ++k) {
    if (s.ego_s_m >= p.exit_s_m) return k * mp.step_s;
    s = m.move(s, yield_action(m, s), nullptr);
    if (s.status == Status::collision) return horizon_steps * mp.step_s + kCollision_s;
  }
  if (s.ego_s_m >= p.exit_s_m) return horizon_steps * mp.step_s;
  return horizon_steps * mp.step_s + (p.exit_s_m - s.ego_s_m) / mp.v_ref_mps;
}

namespace {

struct Hypothesis {
  State state;
  double p = 1.0;
};

/// The most probable joint hypotheses (a beam grown vehicle by vehicle, as the shield's).
std::vector<Hypothesis> hypotheses(const IntentionFilter& filter, const State& base, double min_prob, int cap) {
  std::vector<Hypothesis> hs{{base, 1.0}};
  for (int i = 0; i < filter.size(); ++i) {
    const VehicleTrack& t = filter.track(i);
    double total = 0.0;
    for (double pk : t.p) total += pk >= min_prob ? pk : 0.0;
    std::vector<Hypothesis> next;
    for (const Hypothesis& h : hs) {
      for (int k = 0; k < scene::kNumIntentions; ++k) {
        const auto ku = static_cast<std::size_t>(k);
        if (t.p[ku] < min_prob) continue;
        Hypothesis g = h;
        g.state.others[static_cast<std::size_t>(i)] = {static_cast<float>(t.s_m[ku]), static_cast<float>(t.v_mps), static_cast<std::uint8_t>(k)};
        g.p = h.p * t.p[ku] / total;
        next.push_back(g);
      }
    }
    std::stable_sort(next.begin(), next.end(), [](const Hypothesis& x, const Hypothesis& y) { return x.p > y.p; });
    if (next.size() > static_cast<std::size_t>(cap)) next.resize(static_cast<std::size_t>(cap));
    hs = std::move(next);
  }
  return hs;
}

}  // namespace

RoadGeometryChoice road_geometry_choice(const Model& m, const IntentionFilter& filter, const State& base, double min_prob,
                                        int max_hypotheses, int horizon_steps) {
  const std::vector<Hypothesis> hs = hypotheses(filter, base, min_prob, std::max(max_hypotheses, 1));
  RoadGeometryChoice c;
  double total = 0.0;
  for (const Hypothesis& h : hs) {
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
