#pragma once
/// Tag (Pineau, Gordon & Thrun 2003). A robot chases an opponent on a 29-cell map: a 10 x 2
/// corridor with a 3 x 3 room above columns 5-7. Both start in uniformly random cells. Actions:
/// North, East, South, West (moves into a wall leave the robot in place) and Tag. Each move costs
/// 1; Tag gives +10 and ends the episode if the robot is in the opponent's cell, else -10. The
/// opponent moves away from the robot: with probability 0.2 it stays, otherwise it takes one of
/// the away moves (per axis: the away direction, or both directions if aligned; the two axes
/// equally likely), staying if that move is blocked. The robot observes its own cell and whether
/// the opponent is in it. Discount 0.95. Transition order and away moves as in TAPIR's Tag.
///
/// Heuristic (TAPIR's): chase for d * steps_per_cell steps, d the Manhattan distance, then tag:
/// -(1 - g^m) / (1 - g) + g^m * 10 with m = d * steps_per_cell (TAPIR: steps_per_cell = 1/0.2).

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "ctp/pomdp/model.h"
#include "ctp/pomdp/rng.h"

namespace ctp::problems {

class Tag {
 public:
  enum Action : pomdp::Action { kNorth = 0, kEast = 1, kSouth = 2, kWest = 3, kTag = 4 };
  static constexpr int kCells = 29;
  static constexpr int kRows = 5;
  static constexpr int kCols = 10;

  struct Params {
    double opponent_stay_probability = 0.2;
    double move_cost = 1.0;
    double tag_reward = 10.0;
    double failed_tag_penalty = 10.0;
    double discount = 0.95;
    double heuristic_steps_per_cell = 5.0;  ///< TAPIR: 1 / opponent_stay_probability
    /// Leaf heuristic: TAPIR's chase estimate (above), or the exact value of the fully observable
    /// MDP (the robot sees the opponent; value iteration over robot x opponent cells): an upper
    /// bound on the POMDP's value of any belief over these states.
    enum class Heuristic : std::uint8_t { kTapir, kMdp } heuristic = Heuristic::kTapir;
    void validate() const;
  };

  struct State {
    std::uint8_t robot = 0;     ///< cell index
    std::uint8_t opponent = 0;  ///< cell index
    std::uint8_t tagged = 0;
    friend bool operator==(const State&, const State&) = default;
  };
  using Observation = std::uint8_t;  ///< robot cell * 2 + (opponent seen ? 1 : 0)

  Tag() : Tag(Params{}) {}
  explicit Tag(Params p);

  [[nodiscard]] const Params& params() const { return p_; }
  [[nodiscard]] double discount() const { return p_.discount; }

  /// Row (0 = top) and column of a cell.
  [[nodiscard]] int row(int cell) const { return rows_[static_cast<std::size_t>(cell)]; }
  [[nodiscard]] int col(int cell) const { return cols_[static_cast<std::size_t>(cell)]; }
  /// Cell after moving in direction `dir` (0..3), or the same cell if blocked.
  [[nodiscard]] int moved(int cell, int dir) const {
    return move_[static_cast<std::size_t>(cell * 4 + dir)];
  }

  State sample_initial(pomdp::Rng& rng) const {
    return State{static_cast<std::uint8_t>(rng.below(kCells)), static_cast<std::uint8_t>(rng.below(kCells)), 0};
  }

  void legal_actions(const State& /*s*/, pomdp::ActionList& out) const {
    for (pomdp::Action a = 0; a < 5; ++a) out.push_back(a);
  }

  [[nodiscard]] std::uint64_t obs_key(Observation o) const { return o; }

  State next_state(const State& s, pomdp::Action a, pomdp::Rng& rng) const {
    if (s.tagged != 0) return s;
    if (a == kTag && s.robot == s.opponent) return State{s.robot, s.opponent, 1};
    State n = s;
    n.opponent = static_cast<std::uint8_t>(move_opponent(s.robot, s.opponent, rng));
    if (a < kTag) n.robot = static_cast<std::uint8_t>(moved(s.robot, static_cast<int>(a)));
    return n;
  }
  Observation observation(const State& /*s*/, pomdp::Action /*a*/, const State& next, pomdp::Rng& /*rng*/) const {
    return static_cast<Observation>(next.robot * 2 + (next.robot == next.opponent ? 1 : 0));
  }
  [[nodiscard]] double reward(const State& s, pomdp::Action a, const State& /*next*/) const {
    if (a == kTag) return s.robot == s.opponent ? p_.tag_reward : -p_.failed_tag_penalty;
    return -p_.move_cost;
  }
  [[nodiscard]] bool is_terminal(const State& s) const { return s.tagged != 0; }

  pomdp::StepResult<State, Observation> step(const State& s, pomdp::Action a, pomdp::Rng& rng) const {
    State n = next_state(s, a, rng);
    const Observation o = observation(s, a, n, rng);
    return {n, o, reward(s, a, n), n.tagged != 0};
  }

  [[nodiscard]] double heuristic(const State& s) const {
    if (s.tagged != 0) return 0.0;
    const auto i = static_cast<std::size_t>(s.robot * kCells + s.opponent);
    return p_.heuristic == Params::Heuristic::kMdp ? mdp_[i] : heuristic_[i];
  }

  /// If the opponent was seen, the belief is exact: `count` copies of that state. Otherwise
  /// nothing (the solver falls back to rejection sampling).
  void generate_particles(std::span<const State> /*parent*/, pomdp::Action a, Observation o, std::size_t count,
                          pomdp::Rng& /*rng*/, std::vector<State>& out) const {
    if ((o & 1U) == 0) return;
    const auto cell = static_cast<std::uint8_t>(o >> 1U);
    (void)a;
    for (std::size_t i = 0; i < count; ++i) out.push_back(State{cell, cell, 0});
  }

  /// Probability that the opponent moves from `opp` to `to` in one step while the robot is at
  /// `robot` (before the robot's own move), as in next_state.
  [[nodiscard]] double opponent_move_probability(int robot, int opp, int to) const;

  /// Exact value of the fully observable MDP at (robot, opponent), not yet tagged.
  [[nodiscard]] double mdp_value(int robot, int opp) const {
    return mdp_[static_cast<std::size_t>(robot * kCells + opp)];
  }

  /// Manhattan distance between two cells.
  [[nodiscard]] int distance(int a, int b) const;

  /// TagKnowledge's preferred actions after `last` (0 before the first observation, else the
  /// observation + 1): see TagKnowledge.
  void preferred_actions(std::uint8_t last, pomdp::ActionList& out) const {
    if (last == 0) {
      for (pomdp::Action a = kNorth; a <= kWest; ++a) out.push_back(a);
      return;
    }
    const auto o = static_cast<unsigned>(last - 1U);
    if ((o & 1U) != 0) {
      out.push_back(kTag);
      return;
    }
    const int cell = static_cast<int>(o >> 1U);
    for (int dir = 0; dir < 4; ++dir) {
      if (moved(cell, dir) != cell) out.push_back(static_cast<pomdp::Action>(dir));
    }
  }

 private:
  int move_opponent(int robot, int opp, pomdp::Rng& rng) const {
    if (rng.bernoulli(p_.opponent_stay_probability)) return opp;
    // Four equally likely entries: two for the row axis, two for the column axis.
    const std::uint32_t pick = rng.below(4);
    int dir;
    const int ri = row(robot);
    const int oi = row(opp);
    const int rj = col(robot);
    const int oj = col(opp);
    if (pick < 2) {
      if (ri > oi) {
        dir = kNorth;
      } else if (ri < oi) {
        dir = kSouth;
      } else {
        dir = pick == 0 ? kNorth : kSouth;
      }
    } else {
      if (rj > oj) {
        dir = kWest;
      } else if (rj < oj) {
        dir = kEast;
      } else {
        dir = pick == 2 ? kEast : kWest;
      }
    }
    return moved(opp, dir);
  }

  Params p_;
  std::array<int, kCells> rows_{};
  std::array<int, kCells> cols_{};
  std::array<int, kCells * 4> move_{};
  std::vector<double> heuristic_;
  std::vector<double> mdp_;
};

/// Tag with domain knowledge for the search: the same POMDP as Tag. Each ABT node carries its
/// last observation (NodeData: 0 before the first one, else observation + 1), and the searched
/// actions are (an option, preferred_actions): Tag alone if the opponent was just seen (the
/// robot is then certainly in its cell, and tagging earns the largest reward there is); otherwise
/// the moves that change the robot's cell (a failed Tag costs 10 for the transition of a move
/// into a wall, which costs 1; a move into a wall leaves the robot waiting, and the opponent never
/// comes closer). Before the first observation (robot cell unknown) the four moves.
class TagKnowledge : public Tag {
 public:
  using NodeData = std::uint8_t;

  TagKnowledge() : Tag() {}
  explicit TagKnowledge(Params p) : Tag(p) {}

  [[nodiscard]] NodeData root_data() const { return 0; }
  [[nodiscard]] NodeData child_data(NodeData /*d*/, pomdp::Action /*a*/, Observation o) const {
    return static_cast<NodeData>(o + 1U);
  }
  void node_actions(NodeData d, const State& /*s*/, pomdp::ActionList& out) const { preferred_actions(d, out); }
};

/// Tag with the exact belief at each ABT node: the same POMDP as Tag. A node's data is the
/// posterior over the opponent's cell given the node's action-observation history (Bayes' filter:
/// the opponent's move relative to the robot's cell before the action, then the observation; at
/// the first step the robot's cell before the action is any cell from which the action reaches the
/// observed one, uniformly, as the initial belief is uniform and independent), with the last
/// observation. The leaf value depends only on what the robot knows, not on the history's own,
/// unobserved, opponent cell: the expected return under the posterior of a search policy
/// (policy_value, Knowledge::policy_steps), or with policy_steps 0 the chase estimate (Tag's
/// heuristic table, `heuristic` and `heuristic_steps_per_cell`) averaged over the posterior,
/// E_b[h(robot, opponent)]. Optionally the preferred actions of TagKnowledge.
class TagBelief : public Tag {
 public:
  struct Knowledge {
    bool preferred_actions = false;  ///< search TagKnowledge's preferred actions
    /// > 0: the leaf value is the exact expected return, under the node's posterior, of the
    /// policy "move towards the cell of largest P(opponent) * g^distance; Tag when seen" for this
    /// many steps, then the averaged chase estimate of the posterior left (policy_value); 0: the
    /// averaged chase estimate alone. 12: docs/solvers.md, "Tag: a leaf value from the posterior".
    int policy_steps = 12;
  };
  static constexpr std::uint8_t kUnknownCell = 0xFF;
  struct NodeData {
    std::array<float, kCells> opponent{};  ///< P(opponent in cell | history), sums to 1
    std::uint8_t robot = kUnknownCell;     ///< the robot's cell (known after the first step)
    std::uint8_t last = 0;                 ///< 0 before the first observation, else observation + 1
    friend bool operator==(const NodeData&, const NodeData&) = default;
  };

  TagBelief() : TagBelief(Params{}, Knowledge{}) {}
  TagBelief(Params p, Knowledge kn);

  [[nodiscard]] const Knowledge& knowledge() const { return kn_; }

  [[nodiscard]] NodeData root_data() const {
    NodeData d;
    d.opponent.fill(1.0F / static_cast<float>(kCells));
    return d;
  }
  [[nodiscard]] NodeData child_data(const NodeData& d, pomdp::Action a, Observation o) const;
  void node_actions(const NodeData& d, const State& s, pomdp::ActionList& out) const {
    if (kn_.preferred_actions) {
      preferred_actions(d.last, out);
    } else {
      legal_actions(s, out);
    }
  }
  [[nodiscard]] double node_heuristic(const State& s, const NodeData& d) const {
    if (s.tagged != 0) return 0.0;
    if (d.robot == kUnknownCell) return heuristic(s);
    return kn_.policy_steps > 0 ? policy_value(d) : expected_heuristic(d.robot, d);
  }
  /// The expected return from the node's belief of the search policy of Knowledge::policy_steps
  /// (Tag at once if the node's observation saw the opponent, +10).
  /// Its actions depend only on the observations, which until the opponent is seen are all "not
  /// seen": so it is one sequence of moves, and its value is computed exactly by carrying the
  /// probability mass of "not seen yet" through the opponent's moves (no sampling): each step
  /// costs -1 times the mass still unseen, and the mass that the robot's new cell catches is
  /// tagged at the next step (+10, discounted). An executable policy's value: up to the chase
  /// estimate at its end, a lower bound on the belief's optimal value, and one that accounts
  /// for the robot not knowing where the opponent is.
  [[nodiscard]] double policy_value(const NodeData& d) const;
  /// E_b[h(robot, opponent)] under the node's posterior.
  [[nodiscard]] double expected_heuristic(int robot, const NodeData& d) const {
    const double* h = table_.data() + static_cast<std::ptrdiff_t>(robot) * kCells;
    double v = 0.0;
    for (int c = 0; c < kCells; ++c) v += static_cast<double>(d.opponent[static_cast<std::size_t>(c)]) * h[c];
    return v;
  }

 private:
  /// The opponent's moves from one cell with the robot at another: up to 5 successors.
  struct Moves {
    std::array<std::uint8_t, 5> to{};
    std::array<float, 5> p{};
    std::uint8_t n = 0;
  };
  Knowledge kn_;
  std::vector<Moves> moves_;   ///< [robot * kCells + opponent]
  std::vector<double> table_;  ///< the leaf table, [robot * kCells + opponent]
  std::vector<double> reach_;  ///< g^distance, [cell * kCells + cell]
};

}  // namespace ctp::problems
