#pragma once
/// Tiger (Kaelbling, Littman & Cassandra 1998). A tiger is behind the left or the right door.
/// Listening costs 1 and reports the tiger's side correctly with probability 0.85; opening the
/// tiger's door costs 100, opening the other door gains 10. After a door is opened the problem
/// resets (the tiger is placed uniformly at random again) and the observation is uninformative
/// (uniform). Discount 0.95. No heuristic: the literature evaluates leaves by rollouts.

#include <cstdint>

#include "ctp/pomdp/model.h"
#include "ctp/pomdp/rng.h"

namespace ctp::problems {

class Tiger {
 public:
  struct Params {
    double listen_accuracy = 0.85;  ///< P(hear the tiger's side | listen), in [0.5, 1]
    double listen_reward = -1.0;
    double open_tiger_reward = -100.0;
    double open_free_reward = 10.0;
    double discount = 0.95;
    /// Throws ctp::InvalidInputError naming the offending field.
    void validate() const;
  };

  enum Action : pomdp::Action { kListen = 0, kOpenLeft = 1, kOpenRight = 2 };
  enum Side : std::uint8_t { kLeft = 0, kRight = 1 };

  struct State {
    std::uint8_t tiger = kLeft;  ///< side of the tiger
    friend bool operator==(const State&, const State&) = default;
  };
  using Observation = std::uint8_t;  ///< side heard (kLeft or kRight)

  Tiger() : Tiger(Params{}) {}
  explicit Tiger(Params p);

  [[nodiscard]] const Params& params() const { return p_; }
  [[nodiscard]] double discount() const { return p_.discount; }

  State sample_initial(pomdp::Rng& rng) const { return State{static_cast<std::uint8_t>(rng.below(2))}; }

  void legal_actions(const State& /*s*/, pomdp::ActionList& out) const {
    out.push_back(kListen);
    out.push_back(kOpenLeft);
    out.push_back(kOpenRight);
  }

  [[nodiscard]] std::uint64_t obs_key(Observation o) const { return o; }

  // Split step.
  State next_state(const State& s, pomdp::Action a, pomdp::Rng& rng) const {
    if (a == kListen) return s;
    return sample_initial(rng);
  }
  Observation observation(const State& /*s*/, pomdp::Action a, const State& next, pomdp::Rng& rng) const {
    if (a == kListen) {
      const bool correct = rng.bernoulli(p_.listen_accuracy);
      return correct ? next.tiger : static_cast<Observation>(1 - next.tiger);
    }
    return static_cast<Observation>(rng.below(2));
  }
  [[nodiscard]] double reward(const State& s, pomdp::Action a, const State& /*next*/) const {
    if (a == kListen) return p_.listen_reward;
    const std::uint8_t opened = a == kOpenLeft ? kLeft : kRight;
    return opened == s.tiger ? p_.open_tiger_reward : p_.open_free_reward;
  }
  [[nodiscard]] bool is_terminal(const State& /*s*/) const { return false; }

  pomdp::StepResult<State, Observation> step(const State& s, pomdp::Action a, pomdp::Rng& rng) const {
    State n = next_state(s, a, rng);
    const Observation o = observation(s, a, n, rng);
    return {n, o, reward(s, a, n), false};
  }

 private:
  Params p_;
};

}  // namespace ctp::problems
