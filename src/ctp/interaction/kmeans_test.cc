#include "ctp/interaction/kmeans.h"

#include <gtest/gtest.h>

#include <cmath>

#include "ctp/common/error.h"

namespace ctp::interaction {
namespace {

PointSet blobs(const std::vector<std::vector<double>>& centres, int per, double sigma, std::uint64_t seed) {
  PointSet s;
  s.dim = centres[0].size();
  Rng rng(seed);
  for (const auto& c : centres) {
    for (int i = 0; i < per; ++i) {
      for (double v : c) {
        // Box-Muller normal.
        const double u1 = std::max(rng.uniform(), 1e-12);
        const double u2 = rng.uniform();
        s.values.push_back(v + sigma * std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * 3.14159265358979 * u2));
      }
    }
  }
  return s;
}

TEST(KMeans, RecoversKnownClustersIn1D) {
  const PointSet s = blobs({{0.6}, {0.2}, {0.4}}, 50, 0.02, 7);
  KMeansParams p;
  p.k = 3;
  const KMeansResult r = kmeans(s, p);
  ASSERT_EQ(r.centres.size(), 3U);
  EXPECT_NEAR(r.centres[0][0], 0.2, 0.01);  // sorted by coordinate
  EXPECT_NEAR(r.centres[1][0], 0.4, 0.01);
  EXPECT_NEAR(r.centres[2][0], 0.6, 0.01);
  EXPECT_EQ(r.sizes, (std::vector<int>{50, 50, 50}));
  // Points generated from one blob share a label.
  for (int b = 0; b < 3; ++b) {
    for (int i = 1; i < 50; ++i) EXPECT_EQ(r.labels[b * 50 + i], r.labels[b * 50]);
  }
}

TEST(KMeans, RecoversKnownClustersIn2DAndIsDeterministic) {
  const PointSet s = blobs({{0, 0}, {10, 0}, {0, 10}, {10, 10}}, 30, 0.5, 3);
  KMeansParams p;
  p.k = 4;
  p.seed = 99;
  const KMeansResult a = kmeans(s, p);
  const KMeansResult b = kmeans(s, p);
  EXPECT_EQ(a.labels, b.labels);
  EXPECT_EQ(a.centres, b.centres);
  for (const auto& c : a.centres) {
    EXPECT_NEAR(std::fmod(c[0] + 0.5, 10.0) - 0.5, 0.0, 0.4);
    EXPECT_NEAR(std::fmod(c[1] + 0.5, 10.0) - 0.5, 0.0, 0.4);
  }
  EXPECT_EQ(a.sizes, (std::vector<int>{30, 30, 30, 30}));
}

TEST(Silhouette, PeaksAtTheTrueK) {
  const PointSet s = blobs({{0.15}, {0.4}, {0.65}}, 40, 0.02, 11);
  double best = -2.0;
  int best_k = 0;
  for (int k = 2; k <= 6; ++k) {
    KMeansParams p;
    p.k = k;
    const KMeansResult r = kmeans(s, p);
    const double sil = silhouette(s, r.labels, k);
    EXPECT_GE(sil, -1.0);
    EXPECT_LE(sil, 1.0);
    if (sil > best) {
      best = sil;
      best_k = k;
    }
  }
  EXPECT_EQ(best_k, 3);
  EXPECT_GT(best, 0.8);
}

TEST(Silhouette, HandComputedExample) {
  // Clusters {0, 1} and {5}: s(0) = 1 - 1/5, s(1) = 1 - 1/4, s(5) = 0 (alone).
  PointSet s;
  s.values = {0.0, 1.0, 5.0};
  EXPECT_NEAR(silhouette(s, {0, 0, 1}, 2), ((1.0 - 1.0 / 5.0) + (1.0 - 1.0 / 4.0) + 0.0) / 3.0, 1e-12);
  EXPECT_EQ(silhouette(s, {0, 0, 0}, 1), 0.0);
}

TEST(KMeans, RejectsBadInput) {
  PointSet s;
  s.values = {1.0, 2.0};
  KMeansParams p;
  p.k = 3;
  EXPECT_THROW(kmeans(s, p), InvalidInputError);
  p.k = 0;
  EXPECT_THROW(kmeans(s, p), InvalidInputError);
}

TEST(Rng, DeterministicAndUniform) {
  Rng a(5);
  Rng b(5);
  double sum = 0.0;
  for (int i = 0; i < 10000; ++i) {
    const double u = a.uniform();
    EXPECT_EQ(u, b.uniform());
    EXPECT_GE(u, 0.0);
    EXPECT_LT(u, 1.0);
    sum += u;
  }
  EXPECT_NEAR(sum / 10000.0, 0.5, 0.02);
}

}  // namespace
}  // namespace ctp::interaction
