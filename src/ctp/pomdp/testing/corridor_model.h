#pragma once
/// A small problem for the solver tests only (not part of the library's interface): a corridor
/// of cells with a hidden position, slipping moves, walls, a deterministic per-cell sensor and
/// per-cell exit rewards. Every part of it can be changed at run time, to test ABT's repair.

#include <cstdint>
#include <vector>

#include "ctp/pomdp/model.h"
#include "ctp/pomdp/rng.h"

namespace ctp::pomdp::testing {

class Corridor {
 public:
  enum Act : Action { kLeft = 0, kRight = 1, kExit = 2 };

  struct State {
    std::int8_t pos = 0;
    std::uint8_t done = 0;
    friend bool operator==(const State&, const State&) = default;
  };
  using Observation = std::uint8_t;

  explicit Corridor(int cells = 8)
      : exit_reward(static_cast<std::size_t>(cells), -5.0),
        sensor(static_cast<std::size_t>(cells), 0),
        wall(static_cast<std::size_t>(cells), 0) {
    for (int i = 0; i < cells; ++i) sensor[static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(i % 3);
    exit_reward[static_cast<std::size_t>(cells - 1)] = 10.0;
  }

  [[nodiscard]] int cells() const { return static_cast<int>(sensor.size()); }
  [[nodiscard]] double discount() const { return 0.95; }

  State sample_initial(Rng& rng) const {
    return State{static_cast<std::int8_t>(rng.below(static_cast<std::uint32_t>(cells()))), 0};
  }
  void legal_actions(const State& /*s*/, ActionList& out) const {
    out.push_back(kLeft);
    out.push_back(kRight);
    out.push_back(kExit);
  }
  [[nodiscard]] std::uint64_t obs_key(Observation o) const { return o; }

  State next_state(const State& s, Action a, Rng& rng) const {
    if (a == kExit) return State{s.pos, 1};
    if (rng.bernoulli(slip)) return s;
    const int to = s.pos + (a == kLeft ? -1 : 1);
    if (to < 0 || to >= cells() || wall[static_cast<std::size_t>(to)] != 0) return s;
    return State{static_cast<std::int8_t>(to), 0};
  }
  Observation observation(const State& /*s*/, Action /*a*/, const State& next, Rng& /*rng*/) const {
    return next.done != 0 ? Observation{9} : sensor[static_cast<std::size_t>(next.pos)];
  }
  [[nodiscard]] double reward(const State& s, Action a, const State& /*next*/) const {
    return a == kExit ? exit_reward[static_cast<std::size_t>(s.pos)] : -1.0;
  }
  [[nodiscard]] bool is_terminal(const State& s) const { return s.done != 0; }
  StepResult<State, Observation> step(const State& s, Action a, Rng& rng) const {
    State n = next_state(s, a, rng);
    const Observation o = observation(s, a, n, rng);
    return {n, o, reward(s, a, n), n.done != 0};
  }
  [[nodiscard]] double heuristic(const State& s) const {
    return s.done != 0 ? 0.0 : 0.5 * exit_reward[static_cast<std::size_t>(s.pos)];
  }

  double slip = 0.2;
  std::vector<double> exit_reward;
  std::vector<std::uint8_t> sensor;
  std::vector<std::uint8_t> wall;
};

}  // namespace ctp::pomdp::testing
