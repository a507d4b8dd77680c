#pragma once
/// One-dimensional motion along a path, the speed held within [0, vmax]: the planner's model and
/// the simulated world move vehicles with the same equations (exact when a vehicle stops, or
/// reaches vmax, inside the interval). Other vehicles move at a constant acceleration per step
/// (travel, speed_after); the ego's acceleration is continuous: its controller moves it towards
/// the command at a bounded jerk (ramp_motion), as a comfortable driver does.

#include <algorithm>
#include <limits>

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

/// A vehicle's longitudinal state: speed and acceleration.
struct LonState {
  double v_mps = 0.0;
  double a_mps2 = 0.0;
  bool operator==(const LonState&) const = default;
};

/// The motion over an interval: distance covered and the state at its end.
struct LonMotion {
  double ds_m = 0.0;
  LonState end;
};

/// Motion over `tau_s` from `s` when the acceleration moves towards `command_mps2` at up to
/// `jerk_mps3` (infinity or 0: at once, as travel/speed_after) and then holds it, the speed kept
/// within [0, vmax]: a vehicle that stops is held by its brakes, at no acceleration, while the
/// command is not positive, and moves off from 0 when it is; one at vmax holds it at no
/// acceleration while the command is not negative. Exact; consecutive intervals compose (the
/// motion over t1 + t2 is the motion over t1 followed by the motion over t2 from its end).
LonMotion ramp_motion(LonState s, double command_mps2, double jerk_mps3, double tau_s, double vmax_mps);

/// The distance a vehicle at `s` needs to stop when its acceleration moves towards -brake_mps2 at
/// up to `jerk_mps3` (exact; 0 when it stands).
double stopping_distance(LonState s, double brake_mps2, double jerk_mps3);

/// The largest command in [min_command_mps2, command_mps2] after which (held for `tau_s`, reached
/// at `jerk_mps3` as ramp_motion does) the vehicle can still stop within `room_m` of where it is
/// now, braking at `brake_mps2` at that jerk (stopping_distance); `min_command_mps2` when none
/// can. What a planner that commands raw accelerations needs to stop where it means to when its
/// commands are carried out at a bounded jerk. Exact to 1e-3 m/s^2 (bisection; the distance grows
/// with the command).
double stoppable_command(LonState s, double command_mps2, double min_command_mps2, double room_m, double brake_mps2,
                         double jerk_mps3, double tau_s, double vmax_mps);

inline constexpr double kNoJerkLimit = std::numeric_limits<double>::infinity();

}  // namespace ctp::scene
