// Contract tests that both solvers pass on every benchmark model.

#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "ctp/common/error.h"
#include "ctp/pomdp/abt.h"
#include "ctp/pomdp/pomcp.h"
#include "ctp/problems/rocksample.h"
#include "ctp/problems/tag.h"
#include "ctp/problems/tiger.h"

namespace ctp::problems {
namespace {

using pomdp::Budget;
using pomdp::Decision;
using pomdp::Rng;

template <class M, template <class> class S>
struct Case {
  using Model = M;
  using Solver = S<M>;
};
template <class M>
using AbtT = pomdp::Abt<M>;
template <class M>
using PomcpT = pomdp::Pomcp<M>;

template <class M>
M make_model();
template <>
Tiger make_model<Tiger>() {
  return Tiger{};
}
template <>
RockSample make_model<RockSample>() {
  return RockSample(RockSample::Params{5, 4});
}
template <>
Tag make_model<Tag>() {
  return Tag{};
}
template <>
TagBelief make_model<TagBelief>() {  // node data and node heuristic (ABT); the legal actions
  TagBelief::Knowledge kn;
  kn.policy_steps = 12;
  return TagBelief(Tag::Params{}, kn);
}

template <class C>
class SolverContract : public ::testing::Test {};
using Cases = ::testing::Types<Case<Tiger, AbtT>, Case<Tiger, PomcpT>, Case<RockSample, AbtT>,
                               Case<RockSample, PomcpT>, Case<Tag, AbtT>, Case<Tag, PomcpT>, Case<TagBelief, AbtT>>;
TYPED_TEST_SUITE(SolverContract, Cases);

template <class Solver>
auto params_for() {
  if constexpr (requires(Solver& s) { s.prune(); }) {
    pomdp::AbtParams p;
    p.ucb_c = 10.0;
    p.max_depth = 30;
    p.min_particles = 300;
    return p;
  } else {
    pomdp::PomcpParams p;
    p.ucb_c = 10.0;
    p.max_depth = 30;
    p.min_particles = 300;
    return p;
  }
}

struct Trace {
  std::vector<double> values;
  double discounted_return = 0.0;
};

template <class C>
Trace run_episode(std::uint64_t seed, int steps, std::uint64_t iterations) {
  using M = typename C::Model;
  const M model = make_model<M>();
  typename C::Solver solver(model, params_for<typename C::Solver>(), seed);
  Rng env(seed + 1000);
  auto s = model.sample_initial(env);
  Trace tr;
  double disc = 1.0;
  for (int t = 0; t < steps; ++t) {
    const Decision d = solver.search(Budget{iterations, 0.0});
    EXPECT_EQ(d.status, pomdp::SearchStatus::kOk);
    if (d.status != pomdp::SearchStatus::kOk) break;
    // The decision is a legal action and the statistics are those of the search.
    pomdp::ActionList legal;
    model.legal_actions(s, legal);
    EXPECT_TRUE(legal.contains(d.action));
    EXPECT_EQ(d.stats.iterations, iterations);
    EXPECT_EQ(d.stats.root_actions.size(), legal.size());
    std::uint64_t visits = 0;
    for (std::size_t k = 0; k < d.stats.root_actions.size(); ++k) {
      EXPECT_EQ(d.stats.root_actions[k].action, legal[k]);
      visits += d.stats.root_actions[k].visits;
      tr.values.push_back(d.stats.root_actions[k].q);
    }
    // Reused statistics from earlier searches are kept: only the first search starts from zero.
    if (t == 0) {
      EXPECT_EQ(visits, iterations);
    } else {
      EXPECT_GE(visits, iterations);
    }
    EXPECT_GT(d.stats.memory_bytes, 0U);
    EXPECT_GT(d.stats.history_steps, 0U);
    tr.values.push_back(static_cast<double>(d.action));
    const auto st = model.step(s, d.action, env);
    tr.discounted_return += disc * st.reward;
    disc *= model.discount();
    if (st.terminal) break;
    const auto us = solver.update(d.action, st.observation);
    EXPECT_NE(us.status, pomdp::BeliefStatus::kDepleted);
    EXPECT_GT(us.particles, 0U);
    if (us.status == pomdp::BeliefStatus::kDepleted) break;
    s = st.next;
  }
  return tr;
}

TYPED_TEST(SolverContract, EpisodeWithLegalActionsAndConsistentStatistics) {
  run_episode<TypeParam>(1, 8, 400);
}

TYPED_TEST(SolverContract, SameSeedSameIterationsBitIdentical) {
  const Trace a = run_episode<TypeParam>(7, 5, 300);
  const Trace b = run_episode<TypeParam>(7, 5, 300);
  ASSERT_EQ(a.values.size(), b.values.size());
  for (std::size_t i = 0; i < a.values.size(); ++i) EXPECT_EQ(a.values[i], b.values[i]) << i;
  EXPECT_EQ(a.discounted_return, b.discounted_return);
}

TYPED_TEST(SolverContract, ZeroBudgetIsRejected) {
  using M = typename TypeParam::Model;
  const M model = make_model<M>();
  typename TypeParam::Solver solver(model, params_for<typename TypeParam::Solver>(), 1);
  EXPECT_THROW(solver.search(Budget{}), InvalidInputError);
}

}  // namespace
}  // namespace ctp::problems
