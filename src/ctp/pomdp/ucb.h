#pragma once
/// Action choice over per-action statistics, shared by ABT and POMCP: UCB1 to pick the action a
/// simulation tries at a node, and the action recommended at the root after a search. Each solver
/// stores its statistics in its own layout; `mean(stat)` gives the mean return Q(b, a) of a
/// visited action (stat.n > 0) in that layout.

#include <cmath>
#include <cstdint>
#include <limits>

#include "ctp/pomdp/rng.h"
#include "ctp/pomdp/search_types.h"

namespace ctp::pomdp {

/// The index (among `stats[0 .. num_actions)`) of the action UCB1 tries next at a node whose
/// action visits sum to `node_visits`: an untried action (stat.n == 0) first, chosen uniformly with
/// `rng`; otherwise the largest mean(stat) + ucb_c * sqrt(ln(node_visits) / stat.n), the first of
/// equals. `rng` is drawn from only when some action is untried. Precondition: num_actions > 0.
template <class Stat, class Mean>
[[nodiscard]] std::uint32_t select_ucb1(const Stat* stats, std::uint32_t num_actions, std::uint32_t node_visits,
                                        double ucb_c, Rng& rng, Mean&& mean) {
  std::uint32_t untried = 0;
  for (std::uint32_t k = 0; k < num_actions; ++k) untried += stats[k].n == 0 ? 1U : 0U;
  if (untried > 0) {
    std::uint32_t pick = rng.below(untried);
    for (std::uint32_t k = 0; k < num_actions; ++k) {
      if (stats[k].n == 0) {
        if (pick == 0) return k;
        --pick;
      }
    }
  }
  const double log_n = std::log(static_cast<double>(node_visits));
  double best = -std::numeric_limits<double>::infinity();
  std::uint32_t best_k = 0;
  for (std::uint32_t k = 0; k < num_actions; ++k) {
    const double n = static_cast<double>(stats[k].n);
    const double u = mean(stats[k]) + ucb_c * std::sqrt(log_n / n);
    if (u > best) {
      best = u;
      best_k = k;
    }
  }
  return best_k;
}

/// The index (among `stats[0 .. num_actions)`) of the action to recommend: among the visited ones,
/// the highest mean (Recommendation::kBestMean) or the most visits, ties to the highest mean
/// (kMostVisited); the first of equals. 0 if no action was visited.
template <class Stat, class Mean>
[[nodiscard]] std::uint32_t recommended_index(const Stat* stats, std::uint32_t num_actions, Recommendation rule,
                                              Mean&& mean) {
  constexpr std::uint32_t kNone = 0xffffffffU;
  std::uint32_t best = kNone;
  for (std::uint32_t k = 0; k < num_actions; ++k) {
    if (stats[k].n == 0) continue;
    if (best == kNone) {
      best = k;
      continue;
    }
    const double q = mean(stats[k]);
    const double qb = mean(stats[best]);
    if (rule == Recommendation::kBestMean) {
      if (q > qb) best = k;
    } else if (stats[k].n > stats[best].n || (stats[k].n == stats[best].n && q > qb)) {
      best = k;
    }
  }
  return best == kNone ? 0 : best;
}

}  // namespace ctp::pomdp
