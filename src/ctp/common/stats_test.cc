#include "ctp/common/stats.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

namespace ctp {
namespace {

TEST(Stats, LinearPercentileInterpolatesBetweenOrderStatistics) {
  EXPECT_NEAR(percentile({4, 1, 3, 2, 5}, 0.5), 3.0, 1e-12);
  EXPECT_NEAR(percentile({1, 2}, 0.25), 1.25, 1e-12);
  EXPECT_TRUE(std::isnan(percentile({}, 0.5)));
  EXPECT_EQ(percentile({7}, 0.9), 7.0);
}

// The mean lies within the data, moves with a shift of every value, and is 0 without values.
TEST(Stats, MeanLiesWithinTheDataAndFollowsAShift) {
  EXPECT_EQ(mean({}), 0.0);
  EXPECT_EQ(mean({2.5}), 2.5);
  EXPECT_NEAR(mean({1, 2, 3, 6}), 3.0, 1e-12);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-50.0, 50.0);
  for (int k = 0; k < 100; ++k) {
    std::vector<double> v(1 + static_cast<std::size_t>(k % 17));
    for (double& x : v) x = u(rng);
    const double m = mean(v);
    EXPECT_GE(m, *std::min_element(v.begin(), v.end()) - 1e-12);
    EXPECT_LE(m, *std::max_element(v.begin(), v.end()) + 1e-12);
    for (double& x : v) x += 10.0;
    EXPECT_NEAR(mean(v), m + 10.0, 1e-9);
  }
}

TEST(Stats, NearestRankIsAMeasuredValue) {
  EXPECT_EQ(percentile_nearest_rank({}, 0.99), 0.0);
  EXPECT_EQ(percentile_nearest_rank({3, 1, 2}, 0.0), 1.0);
  EXPECT_EQ(percentile_nearest_rank({3, 1, 2}, 0.5), 2.0);
  EXPECT_EQ(percentile_nearest_rank({3, 1, 2}, 1.0), 3.0);
  std::vector<double> v(100);
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = static_cast<double>(i + 1);
  EXPECT_EQ(percentile_nearest_rank(v, 0.99), 99.0);
}

// Both are monotone in q, lie within the data's range, and the nearest rank is always one of the data.
TEST(Stats, PercentilesAreMonotoneAndWithinTheData) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-10.0, 10.0);
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<double> v(1 + trial % 17);
    for (double& x : v) x = u(rng);
    const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
    double last_lin = -1e300, last_rank = -1e300;
    for (double q = 0.0; q <= 1.0; q += 0.05) {
      const double lin = percentile(v, q), rank = percentile_nearest_rank(v, q);
      EXPECT_GE(lin, last_lin);
      EXPECT_GE(rank, last_rank);
      EXPECT_GE(lin, *lo);
      EXPECT_LE(lin, *hi);
      EXPECT_NE(std::find(v.begin(), v.end(), rank), v.end());
      last_lin = lin;
      last_rank = rank;
    }
  }
}

}  // namespace
}  // namespace ctp
