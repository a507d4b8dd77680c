#include "ctp/leftturn/intention_filter.h"

#include <algorithm>
#include <cmath>

#include "ctp/common/error.h"

namespace ctp::leftturn {

IntentionFilter::IntentionFilter(FilterParams params) : params_(params) { params_.validate(); }

namespace {
void normalise(std::array<double, scene::kNumIntentions>& p, const scene::OtherVehicle& v, double floor) {
  double sum = 0.0;
  for (int k = 0; k < scene::kNumIntentions; ++k) {
    if (!v.possible[static_cast<std::size_t>(k)]) p[static_cast<std::size_t>(k)] = 0.0;
    sum += p[static_cast<std::size_t>(k)];
  }
  if (!(sum > 0.0)) {
    for (int k = 0; k < scene::kNumIntentions; ++k) p[static_cast<std::size_t>(k)] = v.possible[static_cast<std::size_t>(k)] ? 1.0 : 0.0;
    sum = 0.0;
    for (double x : p) sum += x;
  }
  for (double& x : p) x /= sum;
  // Floor every possible intention, then renormalise once.
  sum = 0.0;
  for (int k = 0; k < scene::kNumIntentions; ++k) {
    auto& x = p[static_cast<std::size_t>(k)];
    if (v.possible[static_cast<std::size_t>(k)]) x = std::max(x, floor);
    sum += x;
  }
  for (double& x : p) x /= sum;
}
}  // namespace

void IntentionFilter::add(const scene::Scene& scene, int i, geometry::Vec2 xy, double v_mps, std::array<double, scene::kNumIntentions> prior) {
  if (i < 0 || i > size()) throw Error("intention filter: vehicles must be added in scene order");
  const scene::OtherVehicle& v = scene.other(i);
  VehicleTrack t;
  t.p = prior;
  normalise(t.p, v, params_.min_prob);
  t.v_mps = v_mps;
  t.position = xy;
  for (int k = 0; k < scene::kNumIntentions; ++k) {
    if (!v.possible[static_cast<std::size_t>(k)]) continue;
    t.s_m[static_cast<std::size_t>(k)] = v.routes[static_cast<std::size_t>(k)].to_frenet(xy).s_m;
  }
  if (i == size()) {
    tracks_.push_back(t);
  } else {
    tracks_[static_cast<std::size_t>(i)] = t;
  }
}

void IntentionFilter::update(const scene::Scene& scene, int i, geometry::Vec2 xy, double v_mps, double dt_s) {
  VehicleTrack& t = tracks_.at(static_cast<std::size_t>(i));
  const scene::OtherVehicle& v = scene.other(i);
  const double n_possible = static_cast<double>(std::count(v.possible.begin(), v.possible.end(), true));
  std::array<double, scene::kNumIntentions> loglik{};
  double best = -1e300;
  for (int k = 0; k < scene::kNumIntentions; ++k) {
    const auto ku = static_cast<std::size_t>(k);
    if (!v.possible[ku]) continue;
    const double seed = t.s_m[ku] + 0.5 * (t.v_mps + v_mps) * dt_s;
    const geometry::FrenetPoint f = v.routes[ku].to_frenet(xy, seed, 3.0 + 2.0 * v_mps * dt_s);
    t.s_m[ku] = f.s_m;
    loglik[ku] = -0.5 * (f.d_m / params_.lateral_sigma_m) * (f.d_m / params_.lateral_sigma_m);
    best = std::max(best, loglik[ku]);
  }
  for (int k = 0; k < scene::kNumIntentions; ++k) {
    const auto ku = static_cast<std::size_t>(k);
    if (!v.possible[ku]) continue;
    const double predicted = (1.0 - params_.switch_prob) * t.p[ku] + params_.switch_prob / n_possible;
    t.p[ku] = predicted * std::exp(loglik[ku] - best);
  }
  normalise(t.p, v, params_.min_prob);
  if (dt_s > 0.0) t.a_mps2 = 0.5 * t.a_mps2 + 0.5 * (v_mps - t.v_mps) / dt_s;
  t.v_mps = v_mps;
  t.position = xy;
}

void IntentionFilter::set_certain(int i, int k) {
  VehicleTrack& t = tracks_.at(static_cast<std::size_t>(i));
  t.p = {0.0, 0.0, 0.0};
  t.p.at(static_cast<std::size_t>(k)) = 1.0;
}

double IntentionFilter::approach_s_m(int i) const {
  const VehicleTrack& t = tracks_.at(static_cast<std::size_t>(i));
  const auto k = static_cast<std::size_t>(std::max_element(t.p.begin(), t.p.end()) - t.p.begin());
  return t.s_m[k];
}

}  // namespace ctp::leftturn
