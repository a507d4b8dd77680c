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

}  // namespace ctp::problems
