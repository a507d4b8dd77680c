#include "ctp/leftturn/profile.h"

namespace ctp::leftturn {

ModelParams paper_model(ModelParams m) {
  m.accelerations_mps2 = {-4, -3, -2, -1, 0, 1, 2, 3, 4};
  m.jerk_mps3 = 0.0;
  m.emergency_brake_mps2 = 0.0;
  m.yaw_rate_max_rps = 0.0;
  m.yaw_accel_max_rps2 = 0.0;
  m.lateral_jerk_max_mps3 = 0.0;
  return m;
}

void apply_profile(Profile profile, PlannerParams& planner, intersection::PathParams& paths) {
  // The comfort values are the declarations' defaults: one place holds them.
  const ModelParams model_default{};
  const ShieldParams shield_default{};
  const intersection::PathParams paths_default{};
  ModelParams& m = planner.model;
  ShieldParams& s = planner.shield;
  switch (profile) {
    case Profile::comfort:
      m.accelerations_mps2 = model_default.accelerations_mps2;
      m.jerk_mps3 = model_default.jerk_mps3;
      m.emergency_brake_mps2 = model_default.emergency_brake_mps2;
      m.yaw_rate_max_rps = model_default.yaw_rate_max_rps;
      m.yaw_accel_max_rps2 = model_default.yaw_accel_max_rps2;
      m.lateral_jerk_max_mps3 = model_default.lateral_jerk_max_mps3;
      s.observed_accel_max_mps2 = shield_default.observed_accel_max_mps2;
      s.move_off_below_mps = shield_default.move_off_below_mps;
      s.keep_options_brake_mps2 = shield_default.keep_options_brake_mps2;
      s.clear_region = shield_default.clear_region;
      paths.transition_m = paths_default.transition_m;
      break;
    case Profile::paper:
      m = paper_model(m);
      s.observed_accel_max_mps2 = 0.0;
      s.move_off_below_mps = 0.0;
      s.keep_options_brake_mps2 = 0.0;
      s.clear_region = false;
      paths.transition_m = 0.0;
      break;
  }
}

}  // namespace ctp::leftturn
