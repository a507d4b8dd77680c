#include "ctp/problems/rocksample.h"

#include <algorithm>
#include <string>

#include "ctp/common/error.h"

namespace ctp::problems {

void RockSample::Params::validate() const {
  if (n < 1 || n > 64) throw InvalidInputError("rocksample.n must be in [1, 64], got " + std::to_string(n));
  if (k < 0 || k > 16) throw InvalidInputError("rocksample.k must be in [0, 16], got " + std::to_string(k));
  if (k > n * n) throw InvalidInputError("rocksample.k must be <= n*n, got k=" + std::to_string(k));
  if (static_cast<long long>(n) * n * (1LL << k) > (1LL << 24))
    throw InvalidInputError("rocksample: n*n*2^k must be <= 2^24 (size of the exact-MDP heuristic table)");
  if (!(half_efficiency_distance > 0.0))
    throw InvalidInputError("rocksample.half_efficiency_distance must be > 0");
  if (!(discount > 0.0 && discount < 1.0)) throw InvalidInputError("rocksample.discount must be in (0, 1)");
}

RockSample::RockSample(Params p) : p_(p) {
  p_.validate();
  if (p_.n == 7 && p_.k == 8) {
    rocks_ = {{2, 0}, {0, 1}, {3, 1}, {6, 3}, {2, 4}, {3, 4}, {5, 5}, {1, 6}};
    start_ = {0, 3};
  } else if (p_.n == 11 && p_.k == 11) {
    rocks_ = {{0, 3}, {0, 7}, {1, 8}, {2, 4}, {3, 3}, {3, 8}, {4, 3}, {5, 8}, {6, 1}, {9, 3}, {9, 9}};
    start_ = {0, 5};
  } else {
    pomdp::Rng rng(p_.layout_seed);
    while (static_cast<int>(rocks_.size()) < p_.k) {
      const Cell c{static_cast<int>(rng.below(static_cast<std::uint32_t>(p_.n))),
                   static_cast<int>(rng.below(static_cast<std::uint32_t>(p_.n)))};
      const bool taken =
          std::any_of(rocks_.begin(), rocks_.end(), [&](const Cell& o) { return o.x == c.x && o.y == c.y; });
      if (!taken) rocks_.push_back(c);
    }
    start_ = {0, p_.n / 2};
  }
  const auto cells = static_cast<std::size_t>(p_.n * p_.n);
  rock_grid_.assign(cells, -1);
  for (std::size_t i = 0; i < rocks_.size(); ++i) {
    rock_grid_[static_cast<std::size_t>(cell_index(rocks_[i].x, rocks_[i].y))] = static_cast<int>(i);
  }
  p_correct_.assign(cells * static_cast<std::size_t>(p_.k), 0.5);
  for (int y = 0; y < p_.n; ++y) {
    for (int x = 0; x < p_.n; ++x) {
      for (int r = 0; r < p_.k; ++r) {
        const double dx = x - rocks_[static_cast<std::size_t>(r)].x;
        const double dy = y - rocks_[static_cast<std::size_t>(r)].y;
        const double eta = std::pow(2.0, -std::sqrt(dx * dx + dy * dy) / p_.half_efficiency_distance);
        p_correct_[static_cast<std::size_t>(cell_index(x, y) * p_.k + r)] = 0.5 * (1.0 + eta);
      }
    }
  }
  solve_mdp();
  for (int x = 0; x < p_.n; ++x) exit_value_.push_back(std::pow(p_.discount, p_.n - 1 - x) * 10.0);
}

void RockSample::solve_mdp() {
  const int n = p_.n;
  const auto masks = static_cast<std::size_t>(1ULL << static_cast<unsigned>(p_.k));
  const auto cells = static_cast<std::size_t>(n * n);
  mdp_value_.assign(cells * masks, 0.0);
  const double g = p_.discount;
  auto at = [&](int x, int y, std::size_t mask) -> double& {
    return mdp_value_[(static_cast<std::size_t>(cell_index(x, y)) << static_cast<unsigned>(p_.k)) | mask];
  };
  // Sampling only clears bits, so masks are solved in increasing order; within one mask the
  // deterministic moves are solved by Gauss-Seidel value iteration to convergence.
  for (std::size_t mask = 0; mask < masks; ++mask) {
    for (;;) {
      double change = 0.0;
      for (int y = 0; y < n; ++y) {
        for (int x = 0; x < n; ++x) {
          double best = x + 1 < n ? g * at(x + 1, y, mask) : 10.0;
          if (y + 1 < n) best = std::max(best, g * at(x, y + 1, mask));
          if (y > 0) best = std::max(best, g * at(x, y - 1, mask));
          if (x > 0) best = std::max(best, g * at(x - 1, y, mask));
          const int r = rock_at(x, y);
          if (r >= 0 && ((mask >> static_cast<unsigned>(r)) & 1U) != 0) {
            best = std::max(best, 10.0 + g * at(x, y, mask & ~(std::size_t{1} << static_cast<unsigned>(r))));
          }
          double& v = at(x, y, mask);
          change = std::max(change, std::abs(best - v));
          v = best;
        }
      }
      if (change < 1e-12) break;
    }
  }
}

RockSampleKnowledge::NodeData RockSampleKnowledge::child_data(const NodeData& d, pomdp::Action a,
                                                              Observation o) const {
  NodeData c = d;
  const int n = params().n;
  switch (a) {
    case kNorth:
      if (c.y + 1 < n) ++c.y;
      break;
    case kEast:
      if (c.x + 1 < n) ++c.x;
      break;
    case kSouth:
      if (c.y > 0) --c.y;
      break;
    case kWest:
      if (c.x > 0) --c.x;
      break;
    case kSample: {
      const int r = rock_at(c.x, c.y);
      if (r >= 0) {
        c.sampled = static_cast<std::uint16_t>(c.sampled | (1U << static_cast<unsigned>(r)));
        c.log_odds[static_cast<std::size_t>(r)] = static_cast<std::int8_t>(-kCertain);
      }
      break;
    }
    default: {
      const auto r = static_cast<int>(a - kCheck0);
      if (r < 0 || r >= params().k) break;
      const auto ri = static_cast<std::size_t>(r);
      if (c.checks[ri] < 255) ++c.checks[ri];
      int lo = c.log_odds[ri];
      if (lo == kCertain || lo == -kCertain) break;
      const double p = check_accuracy(c.x, c.y, r);
      const bool good = o == kGood;
      if (p >= 1.0) {
        lo = good ? kCertain : -kCertain;
      } else {
        const auto step = static_cast<int>(std::lround(kUnitsPerNat * std::log(p / (1.0 - p))));
        lo = std::clamp(lo + (good ? step : -step), -(kCertain - 1), kCertain - 1);
      }
      c.log_odds[ri] = static_cast<std::int8_t>(lo);
      break;
    }
  }
  return c;
}

double RockSampleKnowledge::probability_good(const NodeData& d, int rock) const {
  const int lo = d.log_odds[static_cast<std::size_t>(rock)];
  if (lo == kCertain) return 1.0;
  if (lo == -kCertain) return 0.0;
  return 1.0 / (1.0 + std::exp(-static_cast<double>(lo) / kUnitsPerNat));
}

double RockSampleKnowledge::belief_value(int x, int y, const NodeData& d) const {
  const int n = params().n;
  const int k = params().k;
  const double g = discount();
  const int x0 = x;
  std::uint16_t mask = 0;
  for (int r = 0; r < k; ++r) {
    const int lo = d.log_odds[static_cast<std::size_t>(r)];
    if (((d.sampled >> static_cast<unsigned>(r)) & 1U) == 0 && (lo > 0 || (kn_.check_on_arrival && lo == 0))) {
      mask = static_cast<std::uint16_t>(mask | (1U << static_cast<unsigned>(r)));
    }
  }
  // Follow the exact-MDP policy for "the rocks in mask are good" (values strictly increase along
  // zero-reward moves and sampling shrinks the mask, so this ends), crediting each sample with its
  // expected reward under the posterior.
  constexpr double kTie = 1e-9;
  double value = 0.0;
  double disc = 1.0;
  const int guard = n * n * (k + 2) + 4;
  for (int it = 0; it < guard; ++it) {
    const double v = mdp_value(x, y, mask);
    const int r = rock_at(x, y);
    if (r >= 0 && ((mask >> static_cast<unsigned>(r)) & 1U) != 0) {
      const auto m2 = static_cast<std::uint16_t>(mask & ~(1U << static_cast<unsigned>(r)));
      if (std::abs(10.0 + g * mdp_value(x, y, m2) - v) <= kTie * std::max(1.0, v)) {
        const double p = probability_good(d, r);
        const double blind = 10.0 * (2.0 * p - 1.0);
        const double checked = g * 10.0 * p;  // Check (exact here), then Sample if good
        mask = m2;
        if (kn_.check_on_arrival && checked > blind) {
          value += disc * checked;
          disc *= g * (p * g + (1.0 - p));  // the check's step, and the sample's if it is good
        } else {
          value += disc * blind;
          disc *= g;
        }
        continue;
      }
    }
    if (x + 1 == n && std::abs(10.0 - v) <= kTie * std::max(1.0, v)) {
      value += disc * 10.0;
      break;
    }
    double best = -1.0;
    int bx = x;
    int by = y;
    const int cand[4][2] = {{x + 1, y}, {x, y + 1}, {x, y - 1}, {x - 1, y}};
    for (const auto& c : cand) {
      if (c[0] < 0 || c[0] >= n || c[1] < 0 || c[1] >= n) continue;
      const double w = mdp_value(c[0], c[1], mask);
      if (w > best) {
        best = w;
        bx = c[0];
        by = c[1];
      }
    }
    x = bx;
    y = by;
    disc *= g;
  }
  // Walking east at once is also an executable policy: the better of the two is still a lower bound.
  return kn_.check_on_arrival ? std::max(value, 10.0 * std::pow(g, n - 1 - x0)) : value;
}

void RockSampleKnowledge::node_actions(const NodeData& d, const State& s, pomdp::ActionList& out) const {
  if (!kn_.preferred_actions) {
    legal_actions(s, out);
    return;
  }
  const int k = params().k;
  const int here = rock_at(s.x, s.y);
  const auto unsampled = [&](int r) { return ((d.sampled >> static_cast<unsigned>(r)) & 1U) == 0; };
  if (here >= 0 && unsampled(here) && d.log_odds[static_cast<std::size_t>(here)] > 0) {
    out.push_back(kSample);
    // Unlike Silver & Veness' rule: a check here is exact, so it stays preferred while in doubt.
    if (kn_.check_here && d.log_odds[static_cast<std::size_t>(here)] < kCertain) {
      out.push_back(static_cast<pomdp::Action>(kCheck0 + here));
    }
    return;
  }
  bool any = false;
  bool north = false;
  bool east = false;
  bool south = false;
  bool west = false;
  for (int r = 0; r < k; ++r) {
    if (!unsampled(r) || d.log_odds[static_cast<std::size_t>(r)] < 0) continue;
    any = true;
    const Cell& c = rocks()[static_cast<std::size_t>(r)];
    north = north || c.y > s.y;
    south = south || c.y < s.y;
    east = east || c.x > s.x;
    west = west || c.x < s.x;
  }
  if (!any) {
    out.push_back(kEast);
    return;
  }
  if (north && s.y + 1 < params().n) out.push_back(kNorth);
  if (east) out.push_back(kEast);
  if (south && s.y > 0) out.push_back(kSouth);
  if (west && s.x > 0) out.push_back(kWest);
  const int uncertain = static_cast<int>(3.0 * kUnitsPerNat);
  for (int r = 0; r < k; ++r) {
    const auto ri = static_cast<std::size_t>(r);
    if (unsampled(r) && std::abs(static_cast<int>(d.log_odds[ri])) < uncertain && d.checks[ri] < 5) {
      out.push_back(static_cast<pomdp::Action>(kCheck0 + r));
    }
  }
  if (out.empty()) legal_actions(s, out);
}

}  // namespace ctp::problems
