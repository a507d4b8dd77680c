#include "ctp/problems/tag.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <utility>
#include <string>

#include "ctp/common/error.h"

namespace ctp::problems {

void Tag::Params::validate() const {
  if (!(opponent_stay_probability >= 0.0 && opponent_stay_probability <= 1.0))
    throw InvalidInputError("tag.opponent_stay_probability must be in [0, 1]");
  if (!(discount > 0.0 && discount < 1.0)) throw InvalidInputError("tag.discount must be in (0, 1)");
  if (!(heuristic_steps_per_cell >= 0.0)) throw InvalidInputError("tag.heuristic_steps_per_cell must be >= 0");
  if (!std::isfinite(move_cost) || !std::isfinite(tag_reward) || !std::isfinite(failed_tag_penalty))
    throw InvalidInputError("tag rewards must be finite");
}

Tag::Tag(Params p) : p_(p) {
  p_.validate();
  // Map (row 0 at the top):   rows 0-2: columns 5-7 only;  rows 3-4: columns 0-9.
  int grid[kRows][kCols];
  int c = 0;
  for (int i = 0; i < kRows; ++i) {
    for (int j = 0; j < kCols; ++j) {
      const bool open = i >= 3 || (j >= 5 && j <= 7);
      grid[i][j] = open ? c : -1;
      if (open) {
        rows_[static_cast<std::size_t>(c)] = i;
        cols_[static_cast<std::size_t>(c)] = j;
        ++c;
      }
    }
  }
  const int di[4] = {-1, 0, 1, 0};  // N, E, S, W
  const int dj[4] = {0, 1, 0, -1};
  for (int cell = 0; cell < kCells; ++cell) {
    for (int d = 0; d < 4; ++d) {
      const int i = row(cell) + di[d];
      const int j = col(cell) + dj[d];
      const bool ok = i >= 0 && i < kRows && j >= 0 && j < kCols && grid[i][j] >= 0;
      move_[static_cast<std::size_t>(cell * 4 + d)] = ok ? grid[i][j] : cell;
    }
  }
  heuristic_.assign(static_cast<std::size_t>(kCells * kCells), 0.0);
  const double g = p_.discount;
  for (int a = 0; a < kCells; ++a) {
    for (int b = 0; b < kCells; ++b) {
      const double m = distance(a, b) * p_.heuristic_steps_per_cell;
      const double gm = std::pow(g, m);
      heuristic_[static_cast<std::size_t>(a * kCells + b)] = -p_.move_cost * (1.0 - gm) / (1.0 - g) + gm * p_.tag_reward;
    }
  }
  // Fully observable MDP by value iteration. Successors: the opponent moves (relative to the
  // robot's current cell), then the robot.
  std::vector<std::array<std::pair<int, double>, 5>> opp_next(static_cast<std::size_t>(kCells * kCells));
  std::vector<int> opp_count(static_cast<std::size_t>(kCells * kCells), 0);
  for (int r = 0; r < kCells; ++r) {
    for (int o = 0; o < kCells; ++o) {
      const auto i = static_cast<std::size_t>(r * kCells + o);
      for (int to = 0; to < kCells; ++to) {
        const double q = opponent_move_probability(r, o, to);
        if (q > 0.0) opp_next[i][static_cast<std::size_t>(opp_count[i]++)] = {to, q};
      }
    }
  }
  mdp_.assign(static_cast<std::size_t>(kCells * kCells), 0.0);
  for (int sweep = 0; sweep < 100000; ++sweep) {
    double change = 0.0;
    for (int r = 0; r < kCells; ++r) {
      for (int o = 0; o < kCells; ++o) {
        const auto i = static_cast<std::size_t>(r * kCells + o);
        double best = r == o ? p_.tag_reward : -std::numeric_limits<double>::infinity();
        constexpr int kTagAction = static_cast<int>(kTag);
        for (int a = 0; a <= kTagAction; ++a) {
          if (a == kTagAction && r == o) continue;
          double ev = 0.0;
          for (int j = 0; j < opp_count[i]; ++j) {
            const auto [to, q] = opp_next[i][static_cast<std::size_t>(j)];
            const int r2 = a == kTagAction ? r : moved(r, a);
            ev += q * mdp_[static_cast<std::size_t>(r2 * kCells + to)];
          }
          best = std::max(best, (a == kTagAction ? -p_.failed_tag_penalty : -p_.move_cost) + g * ev);
        }
        change = std::max(change, std::abs(best - mdp_[i]));
        mdp_[i] = best;
      }
    }
    if (change < 1e-10) break;
  }
}

double Tag::opponent_move_probability(int robot, int opp, int to) const {
  const double stay = p_.opponent_stay_probability;
  double p = opp == to ? stay : 0.0;
  const int ri = row(robot);
  const int oi = row(opp);
  const int rj = col(robot);
  const int oj = col(opp);
  for (int pick = 0; pick < 4; ++pick) {
    int dir;
    if (pick < 2) {
      dir = static_cast<int>(ri > oi ? kNorth : ri < oi ? kSouth : (pick == 0 ? kNorth : kSouth));
    } else {
      dir = static_cast<int>(rj > oj ? kWest : rj < oj ? kEast : (pick == 2 ? kEast : kWest));
    }
    if (moved(opp, dir) == to) p += (1.0 - stay) * 0.25;
  }
  return p;
}

TagBelief::TagBelief(Params p, Knowledge kn) : Tag(p), kn_(kn) {
  moves_.resize(static_cast<std::size_t>(kCells * kCells));
  table_.resize(static_cast<std::size_t>(kCells * kCells));
  for (int r = 0; r < kCells; ++r) {
    for (int o = 0; o < kCells; ++o) {
      Moves& m = moves_[static_cast<std::size_t>(r * kCells + o)];
      for (int to = 0; to < kCells; ++to) {
        const double q = opponent_move_probability(r, o, to);
        if (q <= 0.0) continue;
        m.to[m.n] = static_cast<std::uint8_t>(to);
        m.p[m.n] = static_cast<float>(q);
        ++m.n;
      }
      table_[static_cast<std::size_t>(r * kCells + o)] =
          heuristic(State{static_cast<std::uint8_t>(r), static_cast<std::uint8_t>(o), 0});
      reach_.push_back(std::pow(p.discount, distance(r, o)));
    }
  }
}

TagBelief::NodeData TagBelief::child_data(const NodeData& d, pomdp::Action a, Observation o) const {
  NodeData c;
  c.last = static_cast<std::uint8_t>(o + 1U);
  const int robot = static_cast<int>(o >> 1U);
  c.robot = static_cast<std::uint8_t>(robot);
  if ((o & 1U) != 0) {  // seen: the opponent is in the robot's cell
    c.opponent[static_cast<std::size_t>(robot)] = 1.0F;
    return c;
  }
  // The robot's cells before the action: its known cell, or (first step) every cell from which
  // the action leads to the observed one, equally likely.
  std::array<std::uint8_t, kCells> before{};
  int n_before = 0;
  if (d.robot != kUnknownCell) {
    before[0] = d.robot;
    n_before = 1;
  } else {
    for (int cell = 0; cell < kCells; ++cell) {
      const int after = a == kTag ? cell : moved(cell, static_cast<int>(a));
      if (after == robot) before[static_cast<std::size_t>(n_before++)] = static_cast<std::uint8_t>(cell);
    }
  }
  std::array<double, kCells> next{};
  for (int i = 0; i < n_before; ++i) {
    const int r = before[static_cast<std::size_t>(i)];
    for (int from = 0; from < kCells; ++from) {
      // At the first step a Tag from the opponent's cell would have ended the episode.
      const bool tagged = d.robot == kUnknownCell && a == kTag && from == r;
      const double pf = tagged ? 0.0 : d.opponent[static_cast<std::size_t>(from)];
      if (pf == 0.0) continue;
      const Moves& m = moves_[static_cast<std::size_t>(r * kCells + from)];
      for (int j = 0; j < m.n; ++j) next[m.to[static_cast<std::size_t>(j)]] += pf * m.p[static_cast<std::size_t>(j)];
    }
  }
  next[static_cast<std::size_t>(robot)] = 0.0;  // not seen
  double total = 0.0;
  for (double v : next) total += v;
  if (!(total > 0.0)) {  // an observation the history makes impossible: keep the prediction's support
    c.opponent.fill(1.0F / static_cast<float>(kCells - 1));
    c.opponent[static_cast<std::size_t>(robot)] = 0.0F;
    return c;
  }
  for (int cell = 0; cell < kCells; ++cell)
    c.opponent[static_cast<std::size_t>(cell)] = static_cast<float>(next[static_cast<std::size_t>(cell)] / total);
  return c;
}

double TagBelief::policy_value(const NodeData& d) const {
  const double g = params().discount;
  std::array<double, kCells> u{};  // P(not seen yet, opponent in cell)
  for (int c = 0; c < kCells; ++c) u[static_cast<std::size_t>(c)] = d.opponent[static_cast<std::size_t>(c)];
  int robot = d.robot;
  // The opponent seen in the robot's cell: Tag now.
  double value = u[static_cast<std::size_t>(robot)] * params().tag_reward;
  u[static_cast<std::size_t>(robot)] = 0.0;
  double gt = 1.0;  // g^t
  for (int t = 0; t < kn_.policy_steps; ++t) {
    double alive = 0.0;
    int target = robot;
    double best = -1.0;
    const double* reach = reach_.data() + static_cast<std::ptrdiff_t>(robot) * kCells;
    for (int c = 0; c < kCells; ++c) {
      const double m = u[static_cast<std::size_t>(c)];
      alive += m;
      if (m * reach[c] > best) {
        best = m * reach[c];
        target = c;
      }
    }
    if (alive < 1e-9) return value;
    // The move (never into a wall) that brings the robot nearest the target.
    int next = robot;
    int nearest = 1 << 20;
    for (int dir = 0; dir < 4; ++dir) {
      const int to = moved(robot, dir);
      if (to == robot) continue;
      const int dist = distance(to, target);
      if (dist < nearest) {
        nearest = dist;
        next = to;
      }
    }
    std::array<double, kCells> v{};
    for (int from = 0; from < kCells; ++from) {
      const double m = u[static_cast<std::size_t>(from)];
      if (m == 0.0) continue;
      const Moves& mv = moves_[static_cast<std::size_t>(robot * kCells + from)];
      for (int j = 0; j < mv.n; ++j) v[mv.to[static_cast<std::size_t>(j)]] += m * mv.p[static_cast<std::size_t>(j)];
    }
    value -= gt * params().move_cost * alive;
    gt *= g;
    robot = next;
    const double caught = v[static_cast<std::size_t>(robot)];
    value += gt * caught * params().tag_reward;  // tagged at step t + 1
    v[static_cast<std::size_t>(robot)] = 0.0;
    u = v;
  }
  // What is still unseen: the chase estimate from where the robot is.
  const double* h = table_.data() + static_cast<std::ptrdiff_t>(robot) * kCells;
  double tail = 0.0;
  for (int c = 0; c < kCells; ++c) tail += u[static_cast<std::size_t>(c)] * h[c];
  return value + gt * tail;
}

int Tag::distance(int a, int b) const { return std::abs(row(a) - row(b)) + std::abs(col(a) - col(b)); }

}  // namespace ctp::problems
