// Tiger: the solvers' root value converges to the exact finite-horizon optimum (exhaustive
// search over beliefs), and the first action is to listen.

#include <gtest/gtest.h>

#include <algorithm>

#include "ctp/pomdp/abt.h"
#include "ctp/pomdp/pomcp.h"
#include "ctp/problems/tiger.h"

namespace ctp::problems {
namespace {

/// Exact optimal value of `horizon` steps from belief b = P(tiger left), by exhaustive search.
double exact_value(const Tiger::Params& p, double b, int horizon) {
  if (horizon == 0) return 0.0;
  const double g = p.discount;
  const double acc = p.listen_accuracy;
  // Listen: observation "left" with probability b*acc + (1-b)*(1-acc).
  const double p_left = b * acc + (1 - b) * (1 - acc);
  const double b_left = b * acc / p_left;
  const double b_right = b * (1 - acc) / (1 - p_left);
  const double listen = p.listen_reward + g * (p_left * exact_value(p, b_left, horizon - 1) +
                                               (1 - p_left) * exact_value(p, b_right, horizon - 1));
  const double reset = g * exact_value(p, 0.5, horizon - 1);
  const double open_left = b * p.open_tiger_reward + (1 - b) * p.open_free_reward + reset;
  const double open_right = (1 - b) * p.open_tiger_reward + b * p.open_free_reward + reset;
  return std::max({listen, open_left, open_right});
}

TEST(TigerExact, ReferenceValues) {
  const Tiger::Params p;
  EXPECT_NEAR(exact_value(p, 0.5, 1), -1.0, 1e-12);  // listening beats -45 for opening
  EXPECT_GT(exact_value(p, 0.5, 4), exact_value(p, 0.5, 2) - 1e-12);
}

class TigerConvergence : public ::testing::TestWithParam<int> {};

TEST_P(TigerConvergence, AbtRootValueConvergesToTheExactFiniteHorizonOptimumAndListensFirst) {
  const int horizon = GetParam();
  const Tiger model;
  pomdp::AbtParams p;
  p.max_depth = static_cast<std::uint32_t>(horizon);
  p.ucb_c = 110.0;  // the reward range, as POMCP sets it for Tiger
  p.estimator = pomdp::ValueEstimator::kMax;  // the sample-based Bellman backup
  pomdp::Abt<Tiger> abt(model, p, 17);
  const auto d = abt.search(pomdp::Budget{200000, 0.0});
  const double exact = exact_value(model.params(), 0.5, horizon);
  EXPECT_NEAR(d.stats.root_value, exact, 0.05 * (1.0 + std::abs(exact))) << "horizon " << horizon;
  EXPECT_EQ(d.action, Tiger::kListen);
}

TEST_P(TigerConvergence, PomcpListensFirstAndItsValueApproachesTheOptimum) {
  const int horizon = GetParam();
  const Tiger model;
  pomdp::PomcpParams p;
  p.max_depth = static_cast<std::uint32_t>(horizon);
  p.ucb_c = 110.0;  // the reward range, as POMCP sets it for Tiger
  pomdp::Pomcp<Tiger> pomcp(model, p, 17);
  const auto d = pomcp.search(pomdp::Budget{500000, 0.0});
  const double exact = exact_value(model.params(), 0.5, horizon);
  // POMCP's Q is a mean of returns under the (converging) UCB policy, exploration included: it
  // approaches the optimum from below, more slowly than ABT's Bellman backup.
  EXPECT_LE(d.stats.root_value, exact + 0.05 * (1.0 + std::abs(exact))) << "horizon " << horizon;
  EXPECT_GE(d.stats.root_value, exact - 0.25 * (1.0 + std::abs(exact))) << "horizon " << horizon;
  EXPECT_EQ(d.action, Tiger::kListen);
}

INSTANTIATE_TEST_SUITE_P(Horizons, TigerConvergence, ::testing::Values(2, 3, 4));

}  // namespace
}  // namespace ctp::problems
