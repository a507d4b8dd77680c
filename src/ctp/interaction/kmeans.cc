#include "ctp/interaction/kmeans.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>

#include "ctp/common/error.h"

namespace ctp::interaction {

std::uint64_t Rng::next() {
  std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}
double Rng::uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
std::size_t Rng::below(std::size_t n) { return static_cast<std::size_t>(uniform() * static_cast<double>(n)) % n; }

void KMeansParams::validate() const {
  if (k < 1) throw InvalidInputError("kmeans.k: expected an integer >= 1, got " + std::to_string(k));
  if (restarts < 1) throw InvalidInputError("kmeans.restarts: expected an integer >= 1, got " + std::to_string(restarts));
  if (max_iterations < 1) {
    throw InvalidInputError("kmeans.max_iterations: expected an integer >= 1, got " + std::to_string(max_iterations));
  }
}

namespace {

double sq_dist(const double* a, const double* b, std::size_t dim) {
  double s = 0.0;
  for (std::size_t d = 0; d < dim; ++d) s += (a[d] - b[d]) * (a[d] - b[d]);
  return s;
}

/// k-means++ seeding: `k` centres (row by row), the first a uniform pick, each next one a point
/// drawn with probability proportional to its squared distance to the nearest centre so far.
std::vector<double> seed_centres(const PointSet& pts, std::size_t k, Rng& rng) {
  const std::size_t n = pts.size();
  const std::size_t dim = pts.dim;
  std::vector<double> c(k * dim);
  std::vector<double> d2(n, std::numeric_limits<double>::infinity());
  std::size_t first = rng.below(n);
  std::copy(pts[first], pts[first] + dim, c.begin());
  for (std::size_t j = 1; j < k; ++j) {
    double total = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      d2[i] = std::min(d2[i], sq_dist(pts[i], &c[(j - 1) * dim], dim));
      total += d2[i];
    }
    std::size_t pick = rng.below(n);
    if (total > 0.0) {
      double r = rng.uniform() * total;
      for (std::size_t i = 0; i < n; ++i) {
        r -= d2[i];
        if (r < 0.0) {
          pick = i;
          break;
        }
      }
    }
    std::copy(pts[pick], pts[pick] + dim, c.begin() + static_cast<std::ptrdiff_t>(j * dim));
  }
  return c;
}

/// Labels each point with its nearest centre (the first of equals); true if a label changed.
bool assign_labels(const PointSet& pts, const std::vector<double>& c, std::size_t k, std::vector<int>& labels) {
  bool changed = false;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    int best = 0;
    double bd = std::numeric_limits<double>::infinity();
    for (std::size_t j = 0; j < k; ++j) {
      const double d = sq_dist(pts[i], &c[j * pts.dim], pts.dim);
      if (d < bd) {
        bd = d;
        best = static_cast<int>(j);
      }
    }
    if (labels[i] != best) {
      labels[i] = best;
      changed = true;
    }
  }
  return changed;
}

/// Moves each centre, in order, to the mean of its points. An empty cluster takes the point
/// farthest from its centre (measured against the centres moved so far); true if one did.
bool move_centres(const PointSet& pts, const std::vector<int>& labels, std::size_t k, std::vector<double>& c) {
  const std::size_t n = pts.size();
  const std::size_t dim = pts.dim;
  std::vector<double> sum(k * dim, 0.0);
  std::vector<int> count(k, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const auto j = static_cast<std::size_t>(labels[i]);
    ++count[j];
    for (std::size_t d = 0; d < dim; ++d) sum[j * dim + d] += pts[i][d];
  }
  bool refilled = false;
  for (std::size_t j = 0; j < k; ++j) {
    if (count[j] == 0) {
      std::size_t far = 0;
      double fd = -1.0;
      for (std::size_t i = 0; i < n; ++i) {
        const double d = sq_dist(pts[i], &c[static_cast<std::size_t>(labels[i]) * dim], dim);
        if (d > fd) {
          fd = d;
          far = i;
        }
      }
      std::copy(pts[far], pts[far] + dim, c.begin() + static_cast<std::ptrdiff_t>(j * dim));
      refilled = true;
      continue;
    }
    for (std::size_t d = 0; d < dim; ++d) c[j * dim + d] = sum[j * dim + d] / count[j];
  }
  return refilled;
}

KMeansResult lloyd(const PointSet& pts, int k, Rng& rng, int max_iterations) {
  const std::size_t n = pts.size();
  const std::size_t dim = pts.dim;
  const auto ku = static_cast<std::size_t>(k);
  std::vector<double> c = seed_centres(pts, ku, rng);
  std::vector<int> labels(n, -1);
  for (int it = 0; it < max_iterations; ++it) {
    const bool relabelled = assign_labels(pts, c, ku, labels);
    const bool refilled = move_centres(pts, labels, ku, c);
    if (!relabelled && !refilled && it > 0) break;
  }
  KMeansResult r;
  r.labels = labels;
  r.sizes.assign(ku, 0);
  for (std::size_t i = 0; i < n; ++i) {
    ++r.sizes[static_cast<std::size_t>(labels[i])];
    r.inertia += sq_dist(pts[i], &c[static_cast<std::size_t>(labels[i]) * dim], dim);
  }
  for (std::size_t j = 0; j < ku; ++j) r.centres.emplace_back(c.begin() + static_cast<std::ptrdiff_t>(j * dim),
                                                              c.begin() + static_cast<std::ptrdiff_t>((j + 1) * dim));
  return r;
}

}  // namespace

KMeansResult kmeans(const PointSet& points, const KMeansParams& params) {
  params.validate();
  if (points.dim == 0 || points.values.size() % points.dim != 0) {
    throw InvalidInputError("kmeans: expected points with a positive, consistent number of coordinates");
  }
  if (points.size() < static_cast<std::size_t>(params.k)) {
    throw InvalidInputError("kmeans: " + std::to_string(points.size()) + " point(s) cannot form k = " +
                            std::to_string(params.k) + " clusters");
  }
  Rng rng(params.seed);
  KMeansResult best;
  best.inertia = std::numeric_limits<double>::infinity();
  for (int r = 0; r < params.restarts; ++r) {
    KMeansResult res = lloyd(points, params.k, rng, params.max_iterations);
    if (res.inertia < best.inertia) best = std::move(res);
  }
  // Sort clusters by their first coordinate and relabel.
  std::vector<int> order(static_cast<std::size_t>(params.k));
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    return best.centres[static_cast<std::size_t>(a)] < best.centres[static_cast<std::size_t>(b)];
  });
  std::vector<int> rank(order.size());
  for (std::size_t i = 0; i < order.size(); ++i) rank[static_cast<std::size_t>(order[i])] = static_cast<int>(i);
  KMeansResult sorted;
  sorted.inertia = best.inertia;
  for (int o : order) {
    sorted.centres.push_back(best.centres[static_cast<std::size_t>(o)]);
    sorted.sizes.push_back(best.sizes[static_cast<std::size_t>(o)]);
  }
  for (int l : best.labels) sorted.labels.push_back(rank[static_cast<std::size_t>(l)]);
  return sorted;
}

double silhouette(const PointSet& points, const std::vector<int>& labels, int k) {
  const std::size_t n = points.size();
  if (k < 2 || n < 2) return 0.0;
  const auto ku = static_cast<std::size_t>(k);
  std::vector<int> count(ku, 0);
  for (int l : labels) ++count[static_cast<std::size_t>(l)];
  double total = 0.0;
  std::vector<double> sum(ku);
  for (std::size_t i = 0; i < n; ++i) {
    std::fill(sum.begin(), sum.end(), 0.0);
    for (std::size_t j = 0; j < n; ++j) {
      if (i != j) sum[static_cast<std::size_t>(labels[j])] += std::sqrt(sq_dist(points[i], points[j], points.dim));
    }
    const auto own = static_cast<std::size_t>(labels[i]);
    if (count[own] <= 1) continue;  // s = 0
    const double a = sum[own] / (count[own] - 1);
    double b = std::numeric_limits<double>::infinity();
    for (std::size_t c = 0; c < ku; ++c) {
      if (c != own && count[c] > 0) b = std::min(b, sum[c] / count[c]);
    }
    if (!std::isfinite(b)) continue;
    const double m = std::max(a, b);
    total += m > 0.0 ? (b - a) / m : 0.0;
  }
  return total / static_cast<double>(n);
}

}  // namespace ctp::interaction
