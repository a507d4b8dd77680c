#pragma once
/// The belief over each other vehicle's intention, updated from what is observed: a per-vehicle
/// hidden Markov filter over {left, straight, right}. For each intention the vehicle is tracked
/// along that intention's route (seeded Frenet projection); the lateral offset of the observed
/// position from the route is the evidence (Gaussian, sigma = lateral_sigma_m). A small switching
/// probability per step keeps the filter able to follow a driver who changes their mind.

#include <array>
#include <string>
#include <vector>

#include "ctp/common/params.h"
#include "ctp/scene/scene.h"

namespace ctp::leftturn {

struct FilterParams {
  double lateral_sigma_m = 0.5;  ///< spread of the observed position around a route
  double switch_prob = 0.005;    ///< probability per step that the intention changes
  double min_prob = 1e-4;        ///< no possible intention falls below this

  template <typename V>
  void describe(V& v) {
    v.field(lateral_sigma_m, {.name = "lateral_sigma_m", .unit = "m", .doc = "spread of the observed position around a route",
                              .range = params::between(0.01, 10.0)});
    v.field(switch_prob, {.name = "switch_prob", .doc = "probability per step that the intention changes (a change of mind)",
                          .range = params::from_below(0.0, 0.5)});
    v.field(min_prob, {.name = "min_prob", .doc = "no possible intention falls below this", .range = params::from_below(0.0, 0.1)});
  }
  /// Throws FieldError naming the field.
  void validate(const std::string& where = "planner.filter") const { params::validate(*this, where); }
};

struct VehicleTrack {
  std::array<double, scene::kNumIntentions> p{};    ///< belief over intentions (sums to 1 over possible ones)
  std::array<double, scene::kNumIntentions> s_m{};  ///< arc length on each route
  double v_mps = 0.0;
  double a_mps2 = 0.0;  ///< observed acceleration (speed differences, smoothed over about two observations)
  geometry::Vec2 position;
};

class IntentionFilter {
 public:
  explicit IntentionFilter(FilterParams params = {});
  /// Starts tracking scene vehicle `i` (the next index, or an existing one whose vehicle the
  /// scene replaced: its track starts afresh), with `prior` over the possible intentions
  /// (renormalised).
  void add(const scene::Scene& scene, int i, geometry::Vec2 xy, double v_mps, std::array<double, scene::kNumIntentions> prior);
  /// Folds one observation of vehicle `i` in, `dt_s` after the previous one.
  void update(const scene::Scene& scene, int i, geometry::Vec2 xy, double v_mps, double dt_s);
  /// Makes the belief of vehicle i certain of intention k (an oracle's knowledge).
  void set_certain(int i, int k);
  const VehicleTrack& track(int i) const { return tracks_[static_cast<std::size_t>(i)]; }
  int size() const { return static_cast<int>(tracks_.size()); }
  /// The arc length all routes of vehicle i agree on while it approaches (its most likely route's).
  double approach_s_m(int i) const;

 private:
  FilterParams params_;
  std::vector<VehicleTrack> tracks_;
};

}  // namespace ctp::leftturn
