#pragma once
/// k-means clustering (Lloyd's algorithm, k-means++ seeding), the silhouette criterion and
/// bootstrap intervals, all deterministic from an explicit seed.

#include <cstdint>
#include <vector>

namespace ctp::interaction {

/// Points of `dim` coordinates each, stored row by row.
struct PointSet {
  std::size_t dim = 1;
  std::vector<double> values;
  std::size_t size() const { return dim == 0 ? 0 : values.size() / dim; }
  const double* operator[](std::size_t i) const { return values.data() + i * dim; }
};

struct KMeansParams {
  int k = 3;
  std::uint64_t seed = 1;
  int restarts = 10;        ///< best of this many seedings (lowest inertia)
  int max_iterations = 100;
  /// Throws InvalidInputError naming the field.
  void validate() const;
};

struct KMeansResult {
  std::vector<std::vector<double>> centres;  ///< k centres, sorted by their first coordinate
  std::vector<int> labels;                   ///< cluster of each point (index into centres)
  std::vector<int> sizes;
  double inertia = 0.0;                      ///< sum of squared distances to the centres
};

/// Throws InvalidInputError if there are fewer points than k.
KMeansResult kmeans(const PointSet& points, const KMeansParams& params);

/// Mean silhouette coefficient (Rousseeuw 1987) in [-1, 1]; 0 when k < 2 or every cluster has
/// one point. A point alone in its cluster scores 0.
double silhouette(const PointSet& points, const std::vector<int>& labels, int k);

/// A small deterministic generator (SplitMix64) so results do not depend on the standard library.
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next();
  double uniform();                        ///< in [0, 1)
  std::size_t below(std::size_t n);        ///< in [0, n)
 private:
  std::uint64_t state_;
};

}  // namespace ctp::interaction
