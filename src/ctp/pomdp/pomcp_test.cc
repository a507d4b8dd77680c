#include "ctp/pomdp/pomcp.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "ctp/common/error.h"
#include "ctp/pomdp/testing/corridor_model.h"
#include "ctp/pomdp/testing/pomcp_inspector.h"

namespace ctp::pomdp {
namespace {

using testing::Corridor;
using testing::inspect;
using Solver = Pomcp<Corridor>;

PomcpParams small_params() {
  PomcpParams p;
  p.ucb_c = 5.0;
  p.max_depth = 12;
  p.min_particles = 200;
  return p;
}

TEST(Pomcp, IterationBudgetIsExactAndRootVisitsCountIterations) {
  Corridor model;
  Solver pomcp(model, small_params(), 1);
  const Decision d = pomcp.search(Budget{1234, 0.0});
  ASSERT_EQ(d.status, SearchStatus::kOk);
  EXPECT_EQ(d.stats.iterations, 1234U);
  std::uint64_t visits = 0;
  for (const auto& av : d.stats.root_actions) visits += av.visits;
  EXPECT_EQ(visits, 1234U);
  EXPECT_GT(d.stats.tree_nodes, 1U);
  EXPECT_GT(d.stats.max_depth, 1U);
}

TEST(Pomcp, SameSeedAndIterationBudgetGiveBitIdenticalResults) {
  auto run = [](std::uint64_t seed) {
    Corridor model;
    Solver pomcp(model, small_params(), seed);
    Rng env(77);
    auto s = model.sample_initial(env);
    std::vector<double> trace;
    for (int t = 0; t < 6; ++t) {
      const Decision d = pomcp.search(Budget{800, 0.0});
      trace.push_back(static_cast<double>(d.action));
      for (const auto& av : d.stats.root_actions) trace.push_back(av.q);
      const auto st = model.step(s, d.action, env);
      if (st.terminal) break;
      pomcp.update(d.action, st.observation);
      s = st.next;
    }
    return trace;
  };
  const auto a = run(3);
  const auto b = run(3);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i], b[i]) << i;
  EXPECT_NE(a, run(4));
}

TEST(Pomcp, TreeReuseKeepsTheChildStatistics) {
  Corridor model;
  PomcpParams p = small_params();
  p.min_particles = 1;
  Solver pomcp(model, p, 5);
  pomcp.search(Budget{5000, 0.0});
  const auto child = inspect(pomcp).child_actions(Corridor::kRight, 1);
  ASSERT_FALSE(child.empty());
  const UpdateStats us = pomcp.update(Corridor::kRight, 1);
  EXPECT_TRUE(us.reused_child);
  const auto root = inspect(pomcp).root_actions();
  ASSERT_EQ(child.size(), root.size());
  for (std::size_t k = 0; k < root.size(); ++k) {
    EXPECT_EQ(child[k].action, root[k].action);
    EXPECT_EQ(child[k].visits, root[k].visits);
    EXPECT_EQ(child[k].q, root[k].q);
  }
  // The particles are the states of the simulations through (Right, 1): all consistent.
  ASSERT_GT(inspect(pomcp).root_particle_count(), 0U);
  for (const auto& s : inspect(pomcp).root_particles()) EXPECT_EQ(model.sensor[static_cast<std::size_t>(s.pos)], 1);
}

TEST(Pomcp, ReinvigoratesParticlesAndReportsDepletion) {
  Corridor model;
  PomcpParams p = small_params();
  p.min_particles = 3000;
  {
    Solver pomcp(model, p, 8);
    pomcp.search(Budget{200, 0.0});
    const UpdateStats us = pomcp.update(Corridor::kRight, 2);
    EXPECT_EQ(us.status, BeliefStatus::kReplenished);
    EXPECT_EQ(inspect(pomcp).root_particle_count(), 3000U);
    for (const auto& s : inspect(pomcp).root_particles()) EXPECT_EQ(model.sensor[static_cast<std::size_t>(s.pos)], 2);
  }
  {
    Solver pomcp(model, p, 8);
    pomcp.search(Budget{200, 0.0});
    EXPECT_EQ(pomcp.update(Corridor::kRight, 7).status, BeliefStatus::kDepleted);
    EXPECT_EQ(pomcp.search(Budget{10, 0.0}).status, SearchStatus::kNoParticles);
  }
}

TEST(Pomcp, BadOptionsGiveClearErrors) {
  Corridor model;
  Solver pomcp(model, small_params(), 1);
  EXPECT_THROW(pomcp.search(Budget{}), InvalidInputError);
  PomcpParams p = small_params();
  p.max_replenish_attempts = 0;
  try {
    Solver bad(model, p, 1);
    FAIL();
  } catch (const InvalidInputError& e) {
    EXPECT_NE(std::string(e.what()).find("max_replenish_attempts"), std::string::npos);
  }
}

}  // namespace
}  // namespace ctp::pomdp
