#include "ctp/scene/kinematics.h"

#include <cmath>

namespace ctp::scene {

namespace {

/// The smallest x in (eps, limit] with c0 + c1 x + c2 x^2 = 0, else `limit`.
double first_root(double c0, double c1, double c2, double limit) {
  constexpr double kEps = 1e-12;
  double best = limit;
  auto take = [&](double x) {
    if (x > kEps && x < best) best = x;
  };
  if (std::abs(c2) < 1e-15) {
    if (std::abs(c1) > 1e-15) take(-c0 / c1);
    return best;
  }
  const double disc = c1 * c1 - 4.0 * c2 * c0;
  if (disc < 0.0) return best;
  const double r = std::sqrt(disc);
  take((-c1 - r) / (2.0 * c2));
  take((-c1 + r) / (2.0 * c2));
  return best;
}

}  // namespace

LonMotion ramp_motion(LonState s, double command_mps2, double jerk_mps3, double tau_s, double vmax_mps) {
  double v = std::clamp(s.v_mps, 0.0, vmax_mps);
  if (!(jerk_mps3 > 0.0)) jerk_mps3 = kNoJerkLimit;
  double a = std::isinf(jerk_mps3) ? command_mps2 : s.a_mps2;
  double ds = 0.0;
  double t = 0.0;
  // At most a few pieces: a ramp, a stop or the cap inside it, holding, the constant part.
  for (int piece = 0; piece < 12 && t < tau_s; ++piece) {
    if (v <= 0.0 && command_mps2 <= 0.0 && a <= 0.0) {
      // Stopped: the brakes hold the vehicle, whose acceleration is then 0, while the command is
      // not positive.
      return {ds, {0.0, 0.0}};
    }
    if (v <= 0.0 && a < 0.0) a = 0.0;  // a positive command moves a stopped vehicle off from 0
    if (v >= vmax_mps && command_mps2 >= 0.0 && a >= 0.0) {
      // At the cap: it holds it, at no acceleration, while the command is not negative.
      return {ds + vmax_mps * (tau_s - t), {vmax_mps, 0.0}};
    }
    if (v >= vmax_mps && a > 0.0) a = 0.0;
    const double j = a < command_mps2 ? jerk_mps3 : (a > command_mps2 ? -jerk_mps3 : 0.0);
    double len = tau_s - t;
    if (j != 0.0) len = std::min(len, (command_mps2 - a) / j);
    // Moving: v(x) = v + a x + j x^2 / 2 until it reaches 0 or vmax, or the piece ends.
    const double to_stop = first_root(v, a, 0.5 * j, len);
    const double to_cap = first_root(v - vmax_mps, a, 0.5 * j, len);
    const double x = std::min(to_stop, to_cap);
    ds += v * x + 0.5 * a * x * x + j * x * x * x / 6.0;
    // Exactly on the bound it reached (rounding would leave it a hair inside and let it run on).
    v = x == to_stop && x < len ? 0.0 : x == to_cap && x < len ? vmax_mps : std::clamp(v + a * x + 0.5 * j * x * x, 0.0, vmax_mps);
    a += j * x;
    t += x;
  }
  return {ds, {v, a}};
}

double stopping_distance(LonState s, double brake_mps2, double jerk_mps3) {
  if (s.v_mps <= 0.0) return 0.0;
  if (!(jerk_mps3 > 0.0)) jerk_mps3 = kNoJerkLimit;
  // Long enough to stop from any speed a road vehicle has at this braking and jerk.
  const double horizon = s.v_mps / brake_mps2 + (std::isinf(jerk_mps3) ? 0.0 : 2.0 * (brake_mps2 + std::abs(s.a_mps2)) / jerk_mps3) + 1.0;
  return ramp_motion(s, -brake_mps2, jerk_mps3, horizon, std::numeric_limits<double>::infinity()).ds_m;
}

}  // namespace ctp::scene
