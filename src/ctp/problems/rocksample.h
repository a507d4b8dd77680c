#pragma once
/// RockSample(n, k) (Smith & Simmons 2004). A rover on an n x n grid knows its position and the
/// positions of k rocks, not whether each rock is good. Actions: North, East, South, West,
/// Sample, Check(i). Moving off the east edge ends the episode with +10; sampling a good rock
/// gives +10 (the rock becomes bad), a bad rock -10; Check(i) returns good/bad, correct with
/// probability (1 + eta) / 2 where eta = 2^(-d / d0), d the Euclidean distance to rock i and d0
/// the half-efficiency distance (20). Moves and checks cost nothing. Discount 0.95. Every rock is
/// good with probability 1/2 initially. Layouts of (7, 8) and (11, 11) are the standard ones
/// (as in the RockSample_7_8 / 11_11 pomdpx files used by POMCP and DESPOT); other (n, k) place
/// rocks with a fixed-seed generator.
///
/// Legal actions depend only on the (fully observed) position, as in TAPIR's "legal" search:
/// no move into the north, south or west wall, Sample only on a rock. (A move that is not legal
/// is still defined: the rover stays and pays 100, TAPIR's illegal-move penalty.)
///
/// Heuristic: the exact value of the fully observable MDP (every rock's status known), computed
/// once by value iteration over (position, set of good rocks): TAPIR's "exactMdp" heuristic.

#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "ctp/pomdp/model.h"
#include "ctp/pomdp/rng.h"

namespace ctp::problems {

class RockSample {
 public:
  enum Action : pomdp::Action { kNorth = 0, kEast = 1, kSouth = 2, kWest = 3, kSample = 4, kCheck0 = 5 };
  enum Obs : std::uint8_t { kNone = 0, kGood = 1, kBad = 2 };

  struct Cell {
    int x = 0;  ///< column, 0 = west edge
    int y = 0;  ///< row, 0 = south edge
  };

  struct Params {
    int n = 7;  ///< grid size
    int k = 8;  ///< number of rocks, <= 16
    double half_efficiency_distance = 20.0;
    double discount = 0.95;
    std::uint64_t layout_seed = 0;  ///< seed of the generated layout when (n, k) is not standard
    /// Leaf heuristic: the exact fully observable MDP value (an upper bound, TAPIR's exactMdp),
    /// or the value of walking straight to the east exit (a lower bound, DESPOT's default policy).
    enum class Heuristic : std::uint8_t { kExactMdp, kExitEast } heuristic = Heuristic::kExactMdp;
    void validate() const;
  };

  struct State {
    std::uint8_t x = 0;
    std::uint8_t y = 0;
    std::uint16_t good = 0;  ///< bit i set: rock i is good
    std::uint8_t done = 0;   ///< 1 once the rover has left through the east edge
    friend bool operator==(const State&, const State&) = default;
  };
  using Observation = std::uint8_t;

  explicit RockSample(Params p);

  [[nodiscard]] const Params& params() const { return p_; }
  [[nodiscard]] double discount() const { return p_.discount; }
  [[nodiscard]] const std::vector<Cell>& rocks() const { return rocks_; }
  [[nodiscard]] Cell start() const { return start_; }

  State sample_initial(pomdp::Rng& rng) const {
    State s;
    s.x = static_cast<std::uint8_t>(start_.x);
    s.y = static_cast<std::uint8_t>(start_.y);
    s.good = static_cast<std::uint16_t>(rng() & ((1ULL << static_cast<unsigned>(p_.k)) - 1ULL));
    return s;
  }

  void legal_actions(const State& s, pomdp::ActionList& out) const {
    if (s.y + 1 < p_.n) out.push_back(kNorth);
    out.push_back(kEast);
    if (s.y > 0) out.push_back(kSouth);
    if (s.x > 0) out.push_back(kWest);
    if (rock_at(s.x, s.y) >= 0) out.push_back(kSample);
    for (int i = 0; i < p_.k; ++i) out.push_back(static_cast<pomdp::Action>(kCheck0 + i));
  }

  [[nodiscard]] std::uint64_t obs_key(Observation o) const { return o; }

  State next_state(const State& s, pomdp::Action a, pomdp::Rng& /*rng*/) const {
    State n = s;
    switch (a) {
      case kNorth:
        if (s.y + 1 < p_.n) ++n.y;
        break;
      case kEast:
        if (s.x + 1 < p_.n) {
          ++n.x;
        } else {
          n.done = 1;
        }
        break;
      case kSouth:
        if (s.y > 0) --n.y;
        break;
      case kWest:
        if (s.x > 0) --n.x;
        break;
      case kSample: {
        const int r = rock_at(s.x, s.y);
        if (r >= 0) n.good = static_cast<std::uint16_t>(n.good & ~(1U << static_cast<unsigned>(r)));
        break;
      }
      default:
        break;
    }
    return n;
  }

  Observation observation(const State& s, pomdp::Action a, const State& /*next*/, pomdp::Rng& rng) const {
    if (a < kCheck0) return kNone;
    const auto r = static_cast<int>(a - kCheck0);
    const bool good = ((s.good >> static_cast<unsigned>(r)) & 1U) != 0;
    const bool correct = rng.bernoulli(p_correct_[static_cast<std::size_t>(cell_index(s.x, s.y) * p_.k + r)]);
    return (good == correct) ? kGood : kBad;
  }

  [[nodiscard]] double reward(const State& s, pomdp::Action a, const State& /*next*/) const {
    switch (a) {
      case kNorth: return s.y + 1 < p_.n ? 0.0 : -100.0;
      case kEast: return s.x + 1 < p_.n ? 0.0 : 10.0;
      case kSouth: return s.y > 0 ? 0.0 : -100.0;
      case kWest: return s.x > 0 ? 0.0 : -100.0;
      case kSample: {
        const int r = rock_at(s.x, s.y);
        if (r < 0) return -100.0;
        return ((s.good >> static_cast<unsigned>(r)) & 1U) != 0 ? 10.0 : -10.0;
      }
      default: return 0.0;
    }
  }
  [[nodiscard]] bool is_terminal(const State& s) const { return s.done != 0; }

  pomdp::StepResult<State, Observation> step(const State& s, pomdp::Action a, pomdp::Rng& rng) const {
    State n = next_state(s, a, rng);
    const Observation o = observation(s, a, n, rng);
    const double r = reward(s, a, n);
    return {n, o, r, n.done != 0};
  }

  /// The leaf heuristic chosen by Params::heuristic (0 once done).
  [[nodiscard]] double heuristic(const State& s) const {
    if (s.done != 0) return 0.0;
    if (p_.heuristic == Params::Heuristic::kExitEast) return exit_value_[s.x];
    return mdp_value_[(static_cast<std::size_t>(cell_index(s.x, s.y)) << static_cast<unsigned>(p_.k)) | s.good];
  }

  /// Probability that Check(rock) from (x, y) reports the rock's true status: (1 + eta) / 2.
  [[nodiscard]] double check_accuracy(int x, int y, int rock) const {
    return p_correct_[static_cast<std::size_t>(cell_index(x, y) * p_.k + rock)];
  }

  /// Rock index at (x, y), or -1.
  [[nodiscard]] int rock_at(int x, int y) const { return rock_grid_[static_cast<std::size_t>(cell_index(x, y))]; }

 private:
  void solve_mdp();

 protected:
  [[nodiscard]] int cell_index(int x, int y) const { return y * p_.n + x; }
  [[nodiscard]] double mdp_value(int x, int y, std::uint16_t good) const {
    return mdp_value_[(static_cast<std::size_t>(cell_index(x, y)) << static_cast<unsigned>(p_.k)) | good];
  }

 private:

  Params p_;
  Cell start_;
  std::vector<Cell> rocks_;
  std::vector<int> rock_grid_;
  std::vector<double> p_correct_;   ///< [cell * k + rock]
  std::vector<double> mdp_value_;   ///< [cell << k | good]
  std::vector<double> exit_value_;  ///< [x]: g^(n-1-x) * 10
};

/// RockSample(n, k) with domain knowledge for the search: the same POMDP (the same states,
/// transitions, observations, rewards and discount as RockSample). Each belief node of ABT carries
/// (NodeData, TAPIR's "historical data") what its action-observation history says: the rover's
/// position, the rocks already sampled, and each rock's posterior log-odds of being good (Bayes'
/// rule for the independent rocks, quantised to 1/16 nat) and number of checks. With it, each an
/// option (Knowledge):
///
/// * preferred_actions (Silver & Veness 2010, the "smart knowledge" of POMCP's RockSample, used
///   here as the searched action set rather than as a prior): on an unsampled rock that is more
///   likely good than bad, only Sample; if no unsampled rock is at least as likely good as bad,
///   only East; otherwise the moves towards such rocks (never into a wall) and Check(i) of every
///   unsampled rock whose status is still uncertain (|log-odds| < 3 nats) and that was checked
///   fewer than 5 times; if that leaves nothing, the legal actions. Otherwise: the legal actions.
/// * belief_heuristic: the leaf value is the expected return, under the node's posterior, of the
///   open-loop policy "follow the exact-MDP route that samples the rocks more likely good than
///   bad, then exit": sum over the rocks it samples of g^t * 10 * (2 P(good) - 1), plus g^T * 10
///   for the exit. It is the value of an executable policy, so (up to the quantisation of the
///   posterior) a lower bound on the optimal value of the belief, and it values information: a
///   check that raises P(good) above 1/2 raises it. With check_on_arrival the policy also goes to
///   the rocks still even or better and checks each one on arrival (exact at distance 0) before
///   sampling it: a tighter lower bound that credits a rock not yet checked with g * 10 * P(good)
///   rather than nothing. Otherwise: RockSample::heuristic.
class RockSampleKnowledge : public RockSample {
 public:
  struct Knowledge {
    bool preferred_actions = true;
    bool belief_heuristic = true;
    bool check_here = false;  ///< on a likely good rock not known good: Check of it preferred too
    /// With belief_heuristic: weight of the exact-MDP value (an upper bound) mixed into the leaf
    /// value, w * MDP + (1 - w) * belief value (0: the belief value alone).
    double upper_weight = 0.0;
    /// With belief_heuristic: the policy behind the leaf value also visits the rocks whose status
    /// is still even or better (P(good) >= 1/2), checks each one on arrival (at distance 0 the
    /// sensor is exact) and samples it only if good, whenever that is worth more than sampling
    /// blindly: each such rock is credited g * 10 * P(good) instead of 10 * (2 P(good) - 1).
    bool check_on_arrival = false;
  };
  struct NodeData {
    std::array<std::int8_t, 16> log_odds{};  ///< 1/16 nat; +-kCertain: known good / bad
    std::array<std::uint8_t, 16> checks{};   ///< Check(i) actions so far (saturating)
    std::uint16_t sampled = 0;               ///< bit i: rock i was sampled (it is bad now)
    std::uint8_t x = 0;
    std::uint8_t y = 0;
    friend bool operator==(const NodeData&, const NodeData&) = default;
  };
  static constexpr int kCertain = 127;
  static constexpr double kUnitsPerNat = 16.0;

  RockSampleKnowledge(Params p, Knowledge kn) : RockSample(p), kn_(kn) {}

  [[nodiscard]] const Knowledge& knowledge() const { return kn_; }

  [[nodiscard]] NodeData root_data() const {
    NodeData d;
    d.x = static_cast<std::uint8_t>(start().x);
    d.y = static_cast<std::uint8_t>(start().y);
    return d;
  }
  [[nodiscard]] NodeData child_data(const NodeData& d, pomdp::Action a, Observation o) const;
  void node_actions(const NodeData& d, const State& s, pomdp::ActionList& out) const;
  [[nodiscard]] double node_heuristic(const State& s, const NodeData& d) const {
    if (s.done != 0) return 0.0;
    if (!kn_.belief_heuristic) return heuristic(s);
    const double lower = belief_value(s.x, s.y, d);
    return kn_.upper_weight > 0.0 ? kn_.upper_weight * heuristic(s) + (1.0 - kn_.upper_weight) * lower : lower;
  }

  /// Posterior probability that `rock` is good given the node's history (0 once sampled).
  [[nodiscard]] double probability_good(const NodeData& d, int rock) const;
  /// The belief heuristic at position (x, y) (see the class comment).
  [[nodiscard]] double belief_value(int x, int y, const NodeData& d) const;

 private:
  Knowledge kn_;
};

}  // namespace ctp::problems
