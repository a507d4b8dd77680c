#pragma once
/// Comfort as nuPlan scores it (ego_is_comfortable): from the ego's motion sampled at 10 Hz, the
/// longitudinal acceleration, the lateral acceleration, the longitudinal jerk, the jerk of the
/// acceleration's magnitude, the yaw rate and the yaw acceleration, each within its bound.
/// Derivatives are nuPlan's: Savitzky-Golay, a window of 5 samples, polynomial order 2 (order 3
/// for the second derivative of the heading). At the ends the motion is continued for two samples
/// as it was there (accelerations held, the heading turning at its last rate) rather than fitted
/// on the first and last windows, which would make up a jerk where a ramp starts at t = 0.

#include <string>
#include <vector>

#include "ctp/common/params.h"

namespace ctp::sim {

/// nuPlan's bounds (nuplan-devkit, ego_is_comfortable).
struct ComfortBounds {
  double min_lon_accel_mps2 = -4.05;
  double max_lon_accel_mps2 = 2.40;
  double max_abs_lat_accel_mps2 = 4.89;
  double max_abs_lon_jerk_mps3 = 4.13;
  double max_abs_jerk_mps3 = 8.37;
  double max_abs_yaw_rate_rps = 0.95;
  double max_abs_yaw_accel_rps2 = 1.93;
};

/// One sample of the ego's motion.
struct MotionSample {
  double t_s = 0.0;
  double x_m = 0.0, y_m = 0.0;
  double heading_rad = 0.0;
  double v_mps = 0.0;
  double lon_accel_mps2 = 0.0;
  double lat_accel_mps2 = 0.0;  ///< signed, left positive
};

/// The measures of one motion, per sample and at their worst.
struct ComfortSeries {
  std::vector<double> lon_jerk_mps3, jerk_mps3, yaw_rate_rps, yaw_accel_rps2;
};
struct ComfortReport {
  double min_lon_accel_mps2 = 0.0;
  double max_lon_accel_mps2 = 0.0;
  double max_abs_lat_accel_mps2 = 0.0;
  double max_abs_lon_jerk_mps3 = 0.0;
  double max_abs_jerk_mps3 = 0.0;
  double max_abs_yaw_rate_rps = 0.0;
  double max_abs_yaw_accel_rps2 = 0.0;
  bool comfortable = true;
  std::string first_violation;  ///< the bound broken first in this list's order ("" if none)
};

/// Calls `f(name, value)` for the report's worst values, by the names the outputs give them
/// (summary.json's `comfort`, the Python metrics; episodes.csv's columns are the same).
template <typename F>
void for_each_worst(const ComfortReport& r, F&& f) {
  f("lon_accel_min_mps2", r.min_lon_accel_mps2);
  f("lon_accel_max_mps2", r.max_lon_accel_mps2);
  f("lat_accel_max_mps2", r.max_abs_lat_accel_mps2);
  f("lon_jerk_max_mps3", r.max_abs_lon_jerk_mps3);
  f("jerk_max_mps3", r.max_abs_jerk_mps3);
  f("yaw_rate_max_rps", r.max_abs_yaw_rate_rps);
  f("yaw_accel_max_rps2", r.max_abs_yaw_accel_rps2);
}

/// The Savitzky-Golay estimate of derivative `order` (1 or 2) of `y` sampled every `dt_s`, at each
/// sample (window 5; polynomial order 2 for the first derivative, 3 for the second). Fewer than 5
/// samples: zeros.
std::vector<double> savgol_derivative(const std::vector<double>& y, double dt_s, int order);

/// The derived series of samples taken every `dt_s` (equal spacing).
ComfortSeries comfort_series(const std::vector<MotionSample>& samples, double dt_s);
/// The worst values of the samples against `bounds`.
ComfortReport comfort_report(const std::vector<MotionSample>& samples, double dt_s, const ComfortBounds& bounds = {});

}  // namespace ctp::sim
