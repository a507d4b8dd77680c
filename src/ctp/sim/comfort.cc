#include "ctp/sim/comfort.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace ctp::sim {

namespace {

/// Least-squares polynomial of degree `deg` through y[first..first+4] at x = -2..2 (relative to
/// the window's centre), evaluated for derivative `order` at x = `at`.
double window_fit(const std::vector<double>& y, std::size_t first, int deg, int order, double at) {
  // Normal equations of the 5-point fit: A^T A c = A^T y with A[i][k] = x_i^k.
  double ata[4][4] = {}, aty[4] = {};
  for (int i = 0; i < 5; ++i) {
    const double x = i - 2.0;
    double pk = 1.0;
    double row[4];
    for (int k = 0; k <= deg; ++k) {
      row[k] = pk;
      pk *= x;
    }
    for (int r = 0; r <= deg; ++r) {
      aty[r] += row[r] * y[first + static_cast<std::size_t>(i)];
      for (int c = 0; c <= deg; ++c) ata[r][c] += row[r] * row[c];
    }
  }
  // Gaussian elimination (the matrix is small and well conditioned).
  const int n = deg + 1;
  for (int p = 0; p < n; ++p) {
    for (int r = p + 1; r < n; ++r) {
      const double f = ata[r][p] / ata[p][p];
      for (int c = p; c < n; ++c) ata[r][c] -= f * ata[p][c];
      aty[r] -= f * aty[p];
    }
  }
  double coef[4] = {};
  for (int r = n - 1; r >= 0; --r) {
    double s = aty[r];
    for (int c = r + 1; c < n; ++c) s -= ata[r][c] * coef[c];
    coef[r] = s / ata[r][r];
  }
  // d^order/dx^order of sum c_k x^k at x = at.
  double value = 0.0;
  for (int k = order; k <= deg; ++k) {
    double f = 1.0;
    for (int m = 0; m < order; ++m) f *= k - m;
    value += coef[k] * f * std::pow(at, k - order);
  }
  return value;
}

double unwrap_step(double prev, double next) {
  double d = next - prev;
  while (d > std::numbers::pi) d -= 2.0 * std::numbers::pi;
  while (d < -std::numbers::pi) d += 2.0 * std::numbers::pi;
  return prev + d;
}

}  // namespace

std::vector<double> savgol_derivative(const std::vector<double>& y, double dt_s, int order) {
  std::vector<double> out(y.size(), 0.0);
  if (y.size() < 5) return out;
  const int deg = order == 1 ? 2 : 3;
  const double scale = std::pow(dt_s, order);
  for (std::size_t i = 0; i < y.size(); ++i) {
    // The centred window where it fits, else the first or last window (scipy's "interp" mode).
    const std::size_t first = std::clamp<std::size_t>(i < 2 ? 0 : i - 2, 0, y.size() - 5);
    const double at = static_cast<double>(i) - static_cast<double>(first) - 2.0;
    out[i] = window_fit(y, first, deg, order, at) / scale;
  }
  return out;
}

ComfortSeries comfort_series(const std::vector<MotionSample>& samples, double dt_s) {
  // Two samples before the first and after the last continue the motion as it was there (the
  // accelerations held, the heading turning at its last rate), so that the window fits of the
  // ends do not make up a jerk the motion does not have.
  constexpr std::size_t kPad = 2;
  std::vector<double> lon, mag, heading;
  for (const MotionSample& m : samples) {
    lon.push_back(m.lon_accel_mps2);
    mag.push_back(std::hypot(m.lon_accel_mps2, m.lat_accel_mps2));
    heading.push_back(heading.empty() ? m.heading_rad : unwrap_step(heading.back(), m.heading_rad));
  }
  if (samples.size() < 2) return {std::vector<double>(samples.size()), std::vector<double>(samples.size()),
                                  std::vector<double>(samples.size()), std::vector<double>(samples.size())};
  const auto pad = [&](const std::vector<double>& y, bool extrapolate) {
    const double first_step = extrapolate ? y[1] - y[0] : 0.0;
    const double last_step = extrapolate ? y[y.size() - 1] - y[y.size() - 2] : 0.0;
    std::vector<double> out(y.size() + 2 * kPad);
    std::copy(y.begin(), y.end(), out.begin() + kPad);
    double before = y.front(), after = y.back();
    for (std::size_t k = 0; k < kPad; ++k) {
      before -= first_step;
      after += last_step;
      out[kPad - 1 - k] = before;
      out[kPad + y.size() + k] = after;
    }
    return out;
  };
  lon = pad(lon, false);
  mag = pad(mag, false);
  heading = pad(heading, true);
  const auto strip = [&](std::vector<double> d) { return std::vector<double>(d.begin() + kPad, d.end() - kPad); };
  return {strip(savgol_derivative(lon, dt_s, 1)), strip(savgol_derivative(mag, dt_s, 1)), strip(savgol_derivative(heading, dt_s, 1)),
          strip(savgol_derivative(heading, dt_s, 2))};
}

ComfortReport comfort_report(const std::vector<MotionSample>& samples, double dt_s, const ComfortBounds& b) {
  ComfortReport r;
  if (samples.empty()) return r;
  const ComfortSeries s = comfort_series(samples, dt_s);
  r.min_lon_accel_mps2 = r.max_lon_accel_mps2 = samples.front().lon_accel_mps2;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    r.min_lon_accel_mps2 = std::min(r.min_lon_accel_mps2, samples[i].lon_accel_mps2);
    r.max_lon_accel_mps2 = std::max(r.max_lon_accel_mps2, samples[i].lon_accel_mps2);
    r.max_abs_lat_accel_mps2 = std::max(r.max_abs_lat_accel_mps2, std::abs(samples[i].lat_accel_mps2));
    r.max_abs_lon_jerk_mps3 = std::max(r.max_abs_lon_jerk_mps3, std::abs(s.lon_jerk_mps3[i]));
    r.max_abs_jerk_mps3 = std::max(r.max_abs_jerk_mps3, std::abs(s.jerk_mps3[i]));
    r.max_abs_yaw_rate_rps = std::max(r.max_abs_yaw_rate_rps, std::abs(s.yaw_rate_rps[i]));
    r.max_abs_yaw_accel_rps2 = std::max(r.max_abs_yaw_accel_rps2, std::abs(s.yaw_accel_rps2[i]));
  }
  const std::pair<bool, const char*> checks[] = {
      {r.min_lon_accel_mps2 >= b.min_lon_accel_mps2, "lon_accel_min"},
      {r.max_lon_accel_mps2 <= b.max_lon_accel_mps2, "lon_accel_max"},
      {r.max_abs_lat_accel_mps2 <= b.max_abs_lat_accel_mps2, "lat_accel"},
      {r.max_abs_lon_jerk_mps3 <= b.max_abs_lon_jerk_mps3, "lon_jerk"},
      {r.max_abs_jerk_mps3 <= b.max_abs_jerk_mps3, "jerk"},
      {r.max_abs_yaw_rate_rps <= b.max_abs_yaw_rate_rps, "yaw_rate"},
      {r.max_abs_yaw_accel_rps2 <= b.max_abs_yaw_accel_rps2, "yaw_accel"}};
  for (const auto& [ok, name] : checks) {
    if (!ok && r.comfortable) r.first_violation = name;
    r.comfortable = r.comfortable && ok;
  }
  return r;
}

}  // namespace ctp::sim
