#include "ctp/leftturn/profile.h"

#include "ctp/scene/vehicle.h"

namespace ctp::leftturn {

ModelParams paper_model(ModelParams m) {
  // The paper's values are the declarations' defaults: one place holds them.
  const ModelParams d{};
  m.accelerations_mps2 = d.accelerations_mps2;
  m.jerk_mps3 = d.jerk_mps3;
  m.emergency_brake_mps2 = d.emergency_brake_mps2;
  m.yaw_rate_max_rps = d.yaw_rate_max_rps;
  m.yaw_accel_max_rps2 = d.yaw_accel_max_rps2;
  m.lateral_jerk_max_mps3 = d.lateral_jerk_max_mps3;
  return m;
}

ModelParams comfort_model(ModelParams m) {
  // The vehicle's comfortable limits are scene::EgoLimits' (nuPlan's bounds, with margins).
  const scene::EgoLimits car{};
  m.accelerations_mps2 = {-4, -3, -2, -1, 0, 1, 2};  // +3 and +4 break the 2.40 m/s^2 bound
  m.jerk_mps3 = car.jerk_mps3;
  m.emergency_brake_mps2 = car.emergency_brake_mps2;
  m.emergency_jerk_mps3 = car.emergency_jerk_mps3;
  m.yaw_rate_max_rps = car.yaw_rate_max_rps;
  m.yaw_accel_max_rps2 = car.yaw_accel_max_rps2;
  m.lateral_jerk_max_mps3 = car.lateral_jerk_max_mps3;
  return m;
}

void apply_profile(Profile profile, PlannerParams& planner, intersection::PathParams& paths) {
  ShieldParams& s = planner.shield;
  switch (profile) {
    case Profile::comfort:
      planner.model = comfort_model(planner.model);
      s.observed_accel_max_mps2 = 3.0;
      s.move_off_below_mps = 2.5;
      s.keep_options_brake_mps2 = 2.0;
      s.clear_region = true;
      planner.commit.road_geometry_margin_s = 0.0;
      paths.transition_m = 3.0;
      paths.road_geometry_path = true;
      break;
    case Profile::paper: {
      planner.model = paper_model(planner.model);
      const ShieldParams d{};
      s.observed_accel_max_mps2 = d.observed_accel_max_mps2;
      s.move_off_below_mps = d.move_off_below_mps;
      s.keep_options_brake_mps2 = d.keep_options_brake_mps2;
      s.clear_region = d.clear_region;
      planner.commit.road_geometry_margin_s = CommitParams{}.road_geometry_margin_s;
      paths.transition_m = intersection::PathParams{}.transition_m;
      paths.road_geometry_path = intersection::PathParams{}.road_geometry_path;
      break;
    }
  }
}

}  // namespace ctp::leftturn
