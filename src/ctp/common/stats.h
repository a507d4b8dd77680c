#pragma once
/// The mean and order statistics shared by the summaries, the solver reports and the benchmarks.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

namespace ctp {

/// The arithmetic mean, summed in order (the same values in the same order give the same bits);
/// 0 when empty.
inline double mean(const std::vector<double>& values) {
  double sum = 0.0;
  for (double x : values) sum += x;
  return values.empty() ? 0.0 : sum / static_cast<double>(values.size());
}

/// The q-quantile (q in [0, 1], clamped) by linear interpolation between the order statistics
/// (type 7 of Hyndman and Fan, numpy's default); `values` need not be sorted. NaN when empty.
inline double percentile(std::vector<double> values, double q) {
  if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(values.begin(), values.end());
  const double pos = std::clamp(q, 0.0, 1.0) * static_cast<double>(values.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, values.size() - 1);
  return values[lo] + (pos - static_cast<double>(lo)) * (values[hi] - values[lo]);
}

/// The q-quantile by the nearest rank: the smallest value with at least q of the values at or
/// below it (a value that was measured, as latency reports give it); `values` need not be sorted.
/// 0 when empty.
inline double percentile_nearest_rank(std::vector<double> values, double q) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const double rank = std::ceil(std::clamp(q, 0.0, 1.0) * static_cast<double>(values.size()));
  const auto i = static_cast<std::size_t>(std::max(rank, 1.0)) - 1;
  return values[std::min(i, values.size() - 1)];
}

}  // namespace ctp
