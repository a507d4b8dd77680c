// The solvers' inner loop: search iterations (simulated histories) per second on Tag and
// RockSample(7,8), with the tree growing as in one real step (reset every 25,000 iterations).
//   build/release/bench/bench_pomdp --benchmark_repetitions=3

#include <benchmark/benchmark.h>

#include "ctp/pomdp/abt.h"
#include "ctp/pomdp/pomcp.h"
#include "ctp/problems/rocksample.h"
#include "ctp/problems/tag.h"

namespace {

using namespace ctp;

template <class Solver, class Params, class M>
void run(benchmark::State& state, const M& model, Params p) {
  constexpr std::uint64_t kChunk = 1000;
  constexpr std::uint64_t kPerStep = 25000;
  Solver solver(model, p, 42);
  std::uint64_t in_tree = 0;
  std::uint64_t total = 0;
  double bytes_per_step = 0;
  double last_bytes = 0;
  for (auto _ : state) {
    if (in_tree >= kPerStep) {
      state.PauseTiming();
      bytes_per_step = last_bytes;  // memory held per stored history step at the end of a step
      solver.reset();
      in_tree = 0;
      state.ResumeTiming();
    }
    const auto d = solver.search(pomdp::Budget{kChunk, 0.0});
    benchmark::DoNotOptimize(d.action);
    in_tree += kChunk;
    total += kChunk;
    last_bytes = d.stats.bytes_per_history_step;
  }
  if (bytes_per_step == 0) bytes_per_step = last_bytes;
  state.SetItemsProcessed(static_cast<std::int64_t>(total));
  state.counters["bytes_per_history_step"] = bytes_per_step;
}

pomdp::AbtParams abt_params(double c, std::uint32_t particles) {
  pomdp::AbtParams p;
  p.ucb_c = c;
  p.min_particles = particles;
  return p;
}
pomdp::PomcpParams pomcp_params(double c, std::uint32_t particles) {
  pomdp::PomcpParams p;
  p.ucb_c = c;
  p.min_particles = particles;
  return p;
}

void BM_AbtTag(benchmark::State& state) {
  const problems::Tag model;
  run<pomdp::Abt<problems::Tag>>(state, model, abt_params(10.0, 5000));
}
void BM_AbtRockSample78(benchmark::State& state) {
  const problems::RockSample model(problems::RockSample::Params{7, 8});
  run<pomdp::Abt<problems::RockSample>>(state, model, abt_params(5.0, 1000));
}
void BM_PomcpTag(benchmark::State& state) {
  const problems::Tag model;
  run<pomdp::Pomcp<problems::Tag>>(state, model, pomcp_params(10.0, 5000));
}
void BM_PomcpRockSample78(benchmark::State& state) {
  const problems::RockSample model(problems::RockSample::Params{7, 8});
  run<pomdp::Pomcp<problems::RockSample>>(state, model, pomcp_params(5.0, 1000));
}

BENCHMARK(BM_AbtTag)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_AbtRockSample78)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PomcpTag)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PomcpRockSample78)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
