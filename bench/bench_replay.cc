// Where a replay's time goes (docs/replay.md, "Throughput"): the planner's leaf heuristic with a
// full scene of vehicles, and whole `ctp replay` episodes on INTERACTION's MA recording (the first
// 12 episodes of its first file) at 1000 iterations per decision, one planner at a time. Prints
// the CPU time per episode, decisions per episode, CPU time per decision (the replay world's steps
// between decisions included) and episodes per CPU second. The recorded data
// is read from $CTP_DATA_DIR or ../shared/data next to the source tree; without it the replay
// benchmarks say so and are skipped.
//
//   build/release/bench/bench_replay [--benchmark_filter=Heuristic|ReplayMA]

#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "ctp/common/testing/interaction_data.h"
#include "ctp/leftturn/model.h"
#include "ctp/replay/run.h"

namespace {

using namespace ctp;

/// The default intersection with scene::kMaxOthers vehicles on the three other arms, and states
/// drawn around the junction (every vehicle past or near its stop line at some time).
struct Crowd {
  Crowd() : scene{x, scene::PathFamily::ctp}, model{scene, leftturn::ModelParams{}, &belief} {
    const intersection::Arm arms[] = {intersection::Arm::north, intersection::Arm::east, intersection::Arm::west};
    for (int i = 0; i < scene::kMaxOthers; ++i) scene.add_vehicle(arms[i % 3], 0, {4.2 + 0.1 * i, 1.8});
  }
  leftturn::State state(pomdp::Rng& rng) const {
    leftturn::State s;
    s.ego_s_m = -25.0 + 30.0 * rng.uniform();
    s.ego_v_mps = 7.0 * rng.uniform();
    s.n_others = static_cast<std::uint8_t>(scene.num_others());
    for (int i = 0; i < scene.num_others(); ++i) {
      s.others[static_cast<std::size_t>(i)] = {static_cast<float>(-80.0 + 80.0 * rng.uniform()), static_cast<float>(4.0 + 8.0 * rng.uniform()),
                                               static_cast<std::uint8_t>(rng() % 3)};
    }
    return s;
  }
  intersection::Intersection x{intersection::IntersectionSpec{}};
  scene::Scene scene;
  leftturn::RootBelief belief{};
  leftturn::Model model;
};

void BM_HeuristicEightVehicles(benchmark::State& state) {
  const Crowd c;
  pomdp::Rng rng(1);
  std::vector<leftturn::State> states;
  for (int i = 0; i < 256; ++i) states.push_back(c.state(rng));
  std::size_t k = 0;
  for (auto _ : state) benchmark::DoNotOptimize(c.model.heuristic(states[k++ % states.size()]));
  state.counters["time_per_call"] = benchmark::Counter(static_cast<double>(state.iterations()),
                                                       benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_HeuristicEightVehicles);

/// MA's first recording, catalogued once for every replay benchmark (nullopt: no data).
const replay::Catalogue* ma_catalogue() {
  static const std::optional<replay::Catalogue> c = []() -> std::optional<replay::Catalogue> {
    const auto root = ctp::testing::interaction_data_dir();
    const auto map = root / "maps" / "DR_USA_Intersection_MA.osm";
    const auto tracks = root / "recorded_trackfiles" / "DR_USA_Intersection_MA" / "vehicle_tracks_000.csv";
    if (!std::filesystem::exists(map) || !std::filesystem::exists(tracks)) return std::nullopt;
    return replay::catalogue(map, {tracks}, "all", replay::ReplayParams{});
  }();
  return c ? &*c : nullptr;
}

/// Replay episodes 0, 1, 2, ... of MA's first file in turn (one per benchmark iteration), with the
/// planner `name` and the agents `mode`, as `ctp replay --iterations 1000` runs them.
void replay_episodes(benchmark::State& state, const std::string& name, replay::AgentMode mode) {
  const replay::Catalogue* c = ma_catalogue();
  if (c == nullptr) {
    state.SkipWithError("INTERACTION data not found (set CTP_DATA_DIR to the folder holding interaction_trajgen/)");
    return;
  }
  replay::ReplaySpec spec;
  spec.catalogue = c;
  spec.agents = mode;
  spec.planners = replay::named_planners(name);
  spec.base.budget = {1000, 0.0};
  spec.base.world = spec.params.world;
  double decisions = 0.0;
  std::size_t k = 0;
  for (auto _ : state) {
    const replay::ReplayRow r = replay::run_replay_episode(spec, k++ % spec.num_episodes());
    decisions += static_cast<double>(r.decisions);
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["decisions_per_episode"] = decisions / n;
  // Rates of the CPU time (Google Benchmark's default): what a decision and an episode cost.
  state.counters["time_per_decision"] = benchmark::Counter(decisions, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["episodes_per_s"] = benchmark::Counter(n, benchmark::Counter::kIsRate);
}

void BM_ReplayMA(benchmark::State& state, const char* planner, replay::AgentMode mode) { replay_episodes(state, planner, mode); }
BENCHMARK_CAPTURE(BM_ReplayMA, ours_log, "ours", replay::AgentMode::log)->Unit(benchmark::kMillisecond)->Iterations(12);
BENCHMARK_CAPTURE(BM_ReplayMA, ours_reactive, "ours", replay::AgentMode::reactive)->Unit(benchmark::kMillisecond)->Iterations(12);
BENCHMARK_CAPTURE(BM_ReplayMA, baseline_log, "baseline", replay::AgentMode::log)->Unit(benchmark::kMillisecond)->Iterations(12);
BENCHMARK_CAPTURE(BM_ReplayMA, gap_acceptance_log, "gap_acceptance", replay::AgentMode::log)->Unit(benchmark::kMillisecond)->Iterations(12);

}  // namespace

BENCHMARK_MAIN();
