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

/// The motion at a constant acceleration, in the closed forms of travel and speed_after (the
/// paper's kinematics, bit for bit), with the acceleration at its end as ramp_motion reports it.
LonMotion constant_motion(double v, double a, double tau_s, double vmax_mps) {
  const LonMotion m{travel(v, a, tau_s, vmax_mps), {speed_after(v, a, tau_s, vmax_mps), a}};
  const bool held = (m.end.v_mps <= 0.0 && a <= 0.0) || (m.end.v_mps >= vmax_mps && a >= 0.0);
  return held ? LonMotion{m.ds_m, {m.end.v_mps, 0.0}} : m;
}

/// While the acceleration moves at `j` (0 or -jerk) from `a`, the first time in (0, limit) at which
/// the speed comes down to what fading the braking out takes, v(t) = a(t)^2 / 2 jerk with a(t) < 0
/// (the margin v(t) - a(t)^2 / 2 jerk is m0 + a t for j = 0 and m0 + 2 a t - jerk t^2 for j < 0;
/// it falls through 0 only while a(t) < 0); else `limit`.
double fade_start(double v, double a, double j, double jerk, double limit) {
  const double m0 = v - a * a / (2.0 * jerk);
  const double c1 = j == 0.0 ? a : 2.0 * a;
  const double c2 = j == 0.0 ? 0.0 : -jerk;
  double best = limit;
  auto take = [&](double x) {
    if (x > 1e-12 && x < best && a + j * x < 0.0) best = x;
  };
  if (c2 == 0.0) {
    if (c1 != 0.0) take(-m0 / c1);
    return best;
  }
  const double disc = c1 * c1 - 4.0 * c2 * m0;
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
  if (std::isinf(jerk_mps3)) return constant_motion(v, command_mps2, tau_s, vmax_mps);
  double a = s.a_mps2;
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
    // Braking to a stop eases off: once the speed left is what the braking takes to fade out at the
    // jerk limit (v = a^2 / 2j), it fades out, and speed and acceleration reach 0 together (no jolt
    // at the standstill), whatever braking is commanded (a positive command ramps up anyway).
    const double fade_v = a < 0.0 ? a * a / (2.0 * jerk_mps3) : 0.0;
    if (a < 0.0 && command_mps2 <= 0.0 && v <= fade_v * (1.0 + 1e-9) + 1e-12) {
      // (From less speed than that, it stops before the braking has faded: at a standstill the
      // brakes hold it at no acceleration, as above.)
      const double fade_s = -a / jerk_mps3;
      const double x = std::min({tau_s - t, fade_s, first_root(v, a, 0.5 * jerk_mps3, fade_s)});
      ds += v * x + 0.5 * a * x * x + jerk_mps3 * x * x * x / 6.0;
      if (x >= fade_s || x < std::min(tau_s - t, fade_s)) return {ds, {0.0, 0.0}};  // stopped
      v = std::max(0.0, v + a * x + 0.5 * jerk_mps3 * x * x);
      a += jerk_mps3 * x;
      t += x;
      continue;
    }
    const double j = a < command_mps2 ? jerk_mps3 : (a > command_mps2 ? -jerk_mps3 : 0.0);
    double len = tau_s - t;
    if (j != 0.0) len = std::min(len, (command_mps2 - a) / j);
    // The piece ends where the fade-out must begin: v - a^2 / 2j reaches 0 while braking (it stays
    // constant while the braking eases, j > 0).
    if (command_mps2 <= 0.0 && j <= 0.0 && a + j * len < 0.0) len = std::min(len, fade_start(v, a, j, jerk_mps3, len));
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
  if (std::isinf(jerk_mps3)) return s.v_mps * s.v_mps / (2.0 * brake_mps2);  // the closed form, exactly
  // Long enough to stop from any speed a road vehicle has at this braking and jerk.
  const double horizon = s.v_mps / brake_mps2 + (std::isinf(jerk_mps3) ? 0.0 : 2.0 * (brake_mps2 + std::abs(s.a_mps2)) / jerk_mps3) + 1.0;
  return ramp_motion(s, -brake_mps2, jerk_mps3, horizon, std::numeric_limits<double>::infinity()).ds_m;
}

double stoppable_command(LonState s, double command_mps2, double min_command_mps2, double room_m, double brake_mps2,
                         double jerk_mps3, double tau_s, double vmax_mps) {
  const auto fits = [&](double c) {
    const LonMotion m = ramp_motion(s, c, jerk_mps3, tau_s, vmax_mps);
    return m.ds_m + stopping_distance(m.end, brake_mps2, jerk_mps3) <= room_m;
  };
  if (command_mps2 <= min_command_mps2 || fits(command_mps2)) return std::max(command_mps2, min_command_mps2);
  if (!fits(min_command_mps2)) return min_command_mps2;
  double lo = min_command_mps2;  // fits
  double hi = command_mps2;      // does not
  while (hi - lo > 1e-3) {
    const double mid = 0.5 * (lo + hi);
    (fits(mid) ? lo : hi) = mid;
  }
  return lo;
}

}  // namespace ctp::scene
