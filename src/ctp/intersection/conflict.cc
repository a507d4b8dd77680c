#include "ctp/intersection/conflict.h"

#include <algorithm>
#include <cmath>

#include "ctp/common/error.h"

namespace ctp::intersection {

namespace {

struct Run {
  SInterval s;
  double min_distance_m;
  double foot_s_m;  // foot on the other path of the closest sample
};

// Runs of s on `a` where the distance to `b` is below the threshold, with bisected ends.
std::vector<Run> close_runs(const geometry::Path& a, const geometry::Path& b, double threshold_m, double spacing_m) {
  auto dist = [&](double s) { return b.project_within(a.point_at(s)).distance_m; };
  auto refine = [&](double inside, double outside) {
    for (int i = 0; i < 30 && std::abs(outside - inside) > 1e-5; ++i) {
      const double mid = 0.5 * (inside + outside);
      (dist(mid) < threshold_m ? inside : outside) = mid;
    }
    return inside;
  };
  std::vector<Run> runs;
  const double len = a.length_m();
  const int n = std::max(1, static_cast<int>(std::ceil(len / spacing_m)));
  bool open = false;
  double prev_s = 0.0;
  for (int i = 0; i <= n; ++i) {
    const double s = std::min(len, i * spacing_m);
    const geometry::Projection pr = b.project_within(a.point_at(s));
    const bool close = pr.distance_m < threshold_m;
    if (close && !open) {
      runs.push_back({{i == 0 ? 0.0 : refine(s, prev_s), s}, pr.distance_m, pr.s_m});
      open = true;
    }
    if (close) {
      Run& r = runs.back();
      r.s.end_m = s;
      if (pr.distance_m < r.min_distance_m) {
        r.min_distance_m = pr.distance_m;
        r.foot_s_m = pr.s_m;
      }
    }
    if (!close && open) {
      runs.back().s.end_m = refine(prev_s, s);
      open = false;
    }
    prev_s = s;
  }
  return runs;
}

}  // namespace

std::vector<ConflictRegion> conflict_regions(const geometry::Path& ego, const geometry::Path& other, double distance_m,
                                             double spacing_m) {
  if (!(distance_m > 0.0)) throw InvalidInputError("conflict distance_m must be > 0");
  if (!(spacing_m > 0.0)) throw InvalidInputError("conflict spacing_m must be > 0");
  const auto on_ego = close_runs(ego, other, distance_m, spacing_m);
  const auto on_other = close_runs(other, ego, distance_m, spacing_m);
  std::vector<ConflictRegion> out;
  for (const Run& e : on_ego) {
    // The run on the other path that holds the foot of e's closest point.
    const Run* best = nullptr;
    double best_gap = 1e18;
    for (const Run& o : on_other) {
      const double gap = o.s.contains(e.foot_s_m) ? 0.0
                                                  : std::min(std::abs(o.s.begin_m - e.foot_s_m),
                                                             std::abs(o.s.end_m - e.foot_s_m));
      if (gap < best_gap) {
        best_gap = gap;
        best = &o;
      }
    }
    if (best == nullptr) continue;
    out.push_back({e.s, best->s, std::min(e.min_distance_m, best->min_distance_m)});
  }
  return out;
}

}  // namespace ctp::intersection
