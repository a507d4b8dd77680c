#pragma once
/// Conflict regions: where two paths come closer than a given distance, as s intervals on both.

#include <vector>

#include "ctp/geometry/path.h"

namespace ctp::intersection {

/// A closed interval of arc length, metres.
struct SInterval {
  double begin_m = 0.0;
  double end_m = 0.0;
  bool contains(double s_m) const { return s_m >= begin_m && s_m <= end_m; }
};

/// One connected region where the two paths are closer than the threshold.
struct ConflictRegion {
  SInterval ego_s;    ///< on the first path
  SInterval other_s;  ///< on the second path
  double min_distance_m = 0.0;
};

/// Regions (ordered along the first path) where a point of `ego` lies closer than `distance_m`
/// to `other`, between s = 0 and the end of each path. Interval ends are located to within
/// about 1e-4 m. `spacing_m` is the sampling step used to find them (regions shorter than
/// that can be missed).
std::vector<ConflictRegion> conflict_regions(const geometry::Path& ego, const geometry::Path& other, double distance_m,
                                             double spacing_m = 0.05);

}  // namespace ctp::intersection
