#include "ctp/leftturn/profile.h"

namespace ctp::leftturn {

ModelParams paper_model(ModelParams m) {
  m.accelerations_mps2 = {-4, -3, -2, -1, 0, 1, 2, 3, 4};  // applied at once, as the paper's
  m.jerk_mps3 = 0.0;
  m.emergency_brake_mps2 = 0.0;
  m.yaw_rate_max_rps = 0.0;
  m.yaw_accel_max_rps2 = 0.0;
  m.lateral_jerk_max_mps3 = 0.0;
  return m;
}

ModelParams comfort_model(ModelParams m) {
  // The comfort profile's values are the declarations' defaults: one place holds them.
  const ModelParams d{};
  m.accelerations_mps2 = d.accelerations_mps2;
  m.jerk_mps3 = d.jerk_mps3;
  m.emergency_brake_mps2 = d.emergency_brake_mps2;
  m.emergency_jerk_mps3 = d.emergency_jerk_mps3;
  m.yaw_rate_max_rps = d.yaw_rate_max_rps;
  m.yaw_accel_max_rps2 = d.yaw_accel_max_rps2;
  m.lateral_jerk_max_mps3 = d.lateral_jerk_max_mps3;
  return m;
}

namespace {

void paper_rules(PlannerParams& planner, intersection::PathParams& paths) {
  ShieldParams& s = planner.shield;
  s.observed_accel_max_mps2 = 0.0;
  s.move_off_below_mps = 0.0;
  s.keep_options_brake_mps2 = 0.0;
  s.clear_region = false;
  planner.commit.road_geometry_margin_s.reset();
  paths.transition_m = 0.0;
  paths.road_geometry_path = false;
}

void comfort_rules(PlannerParams& planner, intersection::PathParams& paths) {
  const ShieldParams d{};
  ShieldParams& s = planner.shield;
  s.observed_accel_max_mps2 = d.observed_accel_max_mps2;
  s.move_off_below_mps = d.move_off_below_mps;
  s.keep_options_brake_mps2 = d.keep_options_brake_mps2;
  s.clear_region = d.clear_region;
  planner.commit.road_geometry_margin_s = CommitParams{}.road_geometry_margin_s;
  paths.transition_m = intersection::PathParams{}.transition_m;
  paths.road_geometry_path = intersection::PathParams{}.road_geometry_path;
}

}  // namespace

void apply_profile(Profile profile, PlannerParams& planner, intersection::PathParams& paths) {
  switch (profile) {
    case Profile::comfort:
      planner.model = comfort_model(planner.model);
      comfort_rules(planner, paths);
      break;
    case Profile::paper:
      planner.model = paper_model(planner.model);
      paper_rules(planner, paths);
      break;
  }
}

}  // namespace ctp::leftturn
