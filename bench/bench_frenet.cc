// Frenet projection on a three-segment candidate path (straight, quarter circle, straight), the
// planner's inner-loop query. Prints projections per second (items_per_second).
//   build/release/bench/bench_frenet --benchmark_repetitions=5 --benchmark_report_aggregates_only=true

#include <benchmark/benchmark.h>

#include <numbers>
#include <random>
#include <vector>

#include "ctp/geometry/path.h"

namespace {

using ctp::geometry::Path;
using ctp::geometry::PathBuilder;
using ctp::geometry::Vec2;

Path candidate() {
  // The default intersection's ctp2: 5.1 m straight, R = 7.65 m quarter circle, 15.1 m straight.
  return PathBuilder({{1.75, -11.0}, std::numbers::pi / 2}).line(5.1).arc(7.65, std::numbers::pi / 2).line(15.1).build();
}

std::vector<Vec2> points_near(const Path& p, std::size_t n) {
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> us(-5.0, p.length_m() + 5.0);
  std::uniform_real_distribution<double> ud(-3.0, 3.0);
  std::vector<Vec2> out;
  out.reserve(n);
  for (std::size_t i = 0; i < n; ++i) out.push_back(p.to_cartesian({us(rng), ud(rng)}));
  return out;
}

void BM_ToFrenetGlobal(benchmark::State& state) {
  const Path p = candidate();
  const auto pts = points_near(p, 4096);
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(p.to_frenet(pts[i++ & 4095]));
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()));
}
BENCHMARK(BM_ToFrenetGlobal);

void BM_ToFrenetSeeded(benchmark::State& state) {
  // A vehicle tracked along the path: each projection is seeded with the previous s.
  const Path p = candidate();
  std::vector<Vec2> track;
  for (double s = -5.0; s < p.length_m() + 5.0; s += 0.25) track.push_back(p.to_cartesian({s, 0.4}));
  std::size_t i = 0;
  double seed = -5.0;
  for (auto _ : state) {
    const auto f = p.to_frenet(track[i], seed, 2.0);
    seed = f.s_m;
    benchmark::DoNotOptimize(f);
    if (++i == track.size()) {
      i = 0;
      seed = -5.0;
    }
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()));
}
BENCHMARK(BM_ToFrenetSeeded);

void BM_ToCartesian(benchmark::State& state) {
  const Path p = candidate();
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> us(-5.0, p.length_m() + 5.0);
  std::vector<double> ss(4096);
  for (double& s : ss) s = us(rng);
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(p.to_cartesian({ss[i++ & 4095], 0.5}));
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()));
}
BENCHMARK(BM_ToCartesian);

}  // namespace

BENCHMARK_MAIN();
