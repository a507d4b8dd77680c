// Throughput of the INTERACTION track parser and of k-means with the silhouette, on synthetic data.

#include <benchmark/benchmark.h>
#include <fmt/format.h>

#include <cmath>
#include <string>

#include "ctp/interaction/kmeans.h"
#include "ctp/interaction/tracks.h"

namespace {

std::string synthetic_csv(int tracks, int rows_per_track) {
  std::string s = "track_id,frame_id,timestamp_ms,agent_type,x,y,vx,vy,psi_rad,length,width\n";
  for (int t = 1; t <= tracks; ++t) {
    for (int f = 1; f <= rows_per_track; ++f) {
      const double a = 0.01 * f;
      s += fmt::format("{},{},{},car,{:.3f},{:.3f},{:.3f},{:.3f},{:.3f},4.39,1.93\n", t, f, 100 * f, 1000.0 + 10.0 * std::cos(a),
                       1000.0 + 10.0 * std::sin(a), -std::sin(a), std::cos(a), a);
    }
  }
  return s;
}

void BM_ParseTracks(benchmark::State& state) {
  const std::string csv = synthetic_csv(static_cast<int>(state.range(0)), 200);
  for (auto _ : state) benchmark::DoNotOptimize(ctp::interaction::parse_tracks(csv, "bench.csv"));
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) * static_cast<std::int64_t>(csv.size()));
  state.counters["rows"] = static_cast<double>(state.range(0) * 200);
}
BENCHMARK(BM_ParseTracks)->Arg(100)->Arg(1000);

void BM_KMeansWithSilhouette(benchmark::State& state) {
  ctp::interaction::PointSet pts;
  pts.dim = 2;
  ctp::interaction::Rng rng(1);
  for (int i = 0; i < state.range(0); ++i) {
    pts.values.push_back(rng.uniform() * 20.0);
    pts.values.push_back(rng.uniform() * 5.0);
  }
  ctp::interaction::KMeansParams p;
  p.k = 3;
  for (auto _ : state) {
    const auto r = ctp::interaction::kmeans(pts, p);
    benchmark::DoNotOptimize(ctp::interaction::silhouette(pts, r.labels, 3));
  }
}
BENCHMARK(BM_KMeansWithSilhouette)->Arg(100)->Arg(350);

}  // namespace

BENCHMARK_MAIN();
