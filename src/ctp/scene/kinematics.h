#pragma once
/// One-dimensional motion along a path at constant acceleration, the speed held within [0, vmax]:
/// the planner's model and the simulated world move vehicles with the same equations (exact when
/// a vehicle stops, or reaches vmax, inside the interval).

#include <algorithm>

namespace ctp::scene {

/// Distance covered in time tau from speed v under acceleration a.
inline double travel(double v, double a, double tau, double vmax) {
  if (a < 0.0) {
    const double t_stop = v / -a;
    if (tau >= t_stop) return 0.5 * v * t_stop;
  } else if (a > 0.0) {
    if (v >= vmax) return v * tau;
    const double t_max = (vmax - v) / a;
    if (tau >= t_max) return 0.5 * (v + vmax) * t_max + vmax * (tau - t_max);
  }
  return v * tau + 0.5 * a * tau * tau;
}

/// Speed after time tau from speed v under acceleration a.
inline double speed_after(double v, double a, double tau, double vmax) {
  if (a >= 0.0 && v >= vmax) return v;
  return std::clamp(v + a * tau, 0.0, vmax);
}

}  // namespace ctp::scene
