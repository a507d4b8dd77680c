// Contract tests that every benchmark model passes, and the definitions of each problem.

#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "ctp/common/error.h"
#include "ctp/pomdp/abt_tree.h"
#include "ctp/pomdp/model.h"
#include "ctp/problems/rocksample.h"
#include "ctp/problems/tag.h"
#include "ctp/problems/tiger.h"

namespace ctp::problems {
namespace {

// The sizes docs/solvers.md gives: a stored history step of each problem, Tag's posterior.
static_assert(sizeof(pomdp::AbtTree<Tag>::Entry) == 24, "a Tag history entry is 24 bytes (docs/solvers.md)");
static_assert(sizeof(pomdp::AbtTree<Tiger>::Entry) == 24, "a Tiger history entry is 24 bytes (docs/solvers.md)");
static_assert(sizeof(pomdp::AbtTree<RockSample>::Entry) == 32, "a RockSample history entry is 32 bytes (docs/solvers.md)");
static_assert(sizeof(TagBelief::NodeData) == 120, "TagBelief's node data is 120 bytes (docs/solvers.md)");

using pomdp::ActionList;
using pomdp::Rng;

static_assert(pomdp::Model<Tiger> && pomdp::HasSplitStep<Tiger> && !pomdp::HasHeuristic<Tiger>);
static_assert(pomdp::Model<RockSample> && pomdp::HasSplitStep<RockSample> && pomdp::HasHeuristic<RockSample>);
static_assert(pomdp::Model<Tag> && pomdp::HasSplitStep<Tag> && pomdp::HasHeuristic<Tag> &&
              pomdp::HasParticleGenerator<Tag>);

template <class M>
struct Factory;
template <>
struct Factory<Tiger> {
  static Tiger make() { return Tiger{}; }
};
template <>
struct Factory<RockSample> {
  static RockSample make() { return RockSample(RockSample::Params{}); }
};
template <>
struct Factory<Tag> {
  static Tag make() { return Tag{}; }
};

template <class M>
class ModelContract : public ::testing::Test {};
using Models = ::testing::Types<Tiger, RockSample, Tag>;
TYPED_TEST_SUITE(ModelContract, Models);

// Along random trajectories: legal actions are valid; the step is the composition of the split
// step (same random numbers); the step is deterministic given the generator; heuristics are finite.
TYPED_TEST(ModelContract, StepIsDeterministicAndEqualsTheSplitStep) {
  const TypeParam m = Factory<TypeParam>::make();
  EXPECT_GT(m.discount(), 0.0);
  EXPECT_LE(m.discount(), 1.0);
  Rng rng(1);
  for (int episode = 0; episode < 50; ++episode) {
    auto s = m.sample_initial(rng);
    EXPECT_FALSE(m.is_terminal(s));
    for (int t = 0; t < 60; ++t) {
      ActionList legal;
      m.legal_actions(s, legal);
      ASSERT_FALSE(legal.empty());
      ASSERT_FALSE(legal.overflowed());
      std::set<pomdp::Action> unique(legal.begin(), legal.end());
      EXPECT_EQ(unique.size(), legal.size());
      for (auto a : legal) EXPECT_LT(a, pomdp::kMaxActionId);
      const auto a = legal[rng.below(static_cast<std::uint32_t>(legal.size()))];
      Rng r1(static_cast<std::uint64_t>(episode * 1000 + t));
      Rng r2 = r1;
      Rng r3 = r1;
      const auto st = m.step(s, a, r1);
      const auto again = m.step(s, a, r3);
      EXPECT_TRUE(st.next == again.next);
      EXPECT_EQ(st.observation, again.observation);
      const auto n2 = m.next_state(s, a, r2);
      const auto o2 = m.observation(s, a, n2, r2);
      EXPECT_TRUE(st.next == n2);
      EXPECT_EQ(st.observation, o2);
      EXPECT_EQ(m.obs_key(st.observation), m.obs_key(o2));
      EXPECT_EQ(st.reward, m.reward(s, a, n2));
      EXPECT_EQ(st.terminal, m.is_terminal(n2));
      EXPECT_TRUE(std::isfinite(st.reward));
      if constexpr (pomdp::HasHeuristic<TypeParam>) {
        EXPECT_TRUE(std::isfinite(m.heuristic(st.next)));
      }
      if (st.terminal) {
        if constexpr (pomdp::HasHeuristic<TypeParam>) {
          EXPECT_EQ(m.heuristic(st.next), 0.0);
        }
        break;
      }
      s = st.next;
    }
  }
}

TEST(Tiger, DefinitionAsInKaelblingLittmanCassandra) {
  const Tiger m;
  Rng rng(3);
  int correct = 0;
  const Tiger::State left{Tiger::kLeft};
  for (int i = 0; i < 100000; ++i) {
    const auto st = m.step(left, Tiger::kListen, rng);
    EXPECT_EQ(st.reward, -1.0);
    EXPECT_TRUE(st.next == left);
    correct += st.observation == Tiger::kLeft ? 1 : 0;
  }
  EXPECT_NEAR(correct / 100000.0, 0.85, 0.005);
  EXPECT_EQ(m.reward(left, Tiger::kOpenLeft, left), -100.0);
  EXPECT_EQ(m.reward(left, Tiger::kOpenRight, left), 10.0);
  EXPECT_THROW(Tiger(Tiger::Params{0.3}), InvalidInputError);
}

TEST(RockSample, StandardLayoutAndSensor) {
  const RockSample m(RockSample::Params{});
  ASSERT_EQ(m.rocks().size(), 8U);
  EXPECT_EQ(m.start().x, 0);
  EXPECT_EQ(m.start().y, 3);
  EXPECT_EQ(m.rock_at(2, 0), 0);
  EXPECT_EQ(m.rock_at(1, 6), 7);
  Rng rng(4);
  // At the rock, the check is always right; far away it is right with probability (1 + eta) / 2.
  RockSample::State s{2, 0, 0b1, 0};
  for (int i = 0; i < 1000; ++i) EXPECT_EQ(m.step(s, RockSample::kCheck0, rng).observation, RockSample::kGood);
  s = RockSample::State{6, 6, 0b1, 0};
  int good = 0;
  for (int i = 0; i < 100000; ++i) good += m.step(s, RockSample::kCheck0, rng).observation == RockSample::kGood;
  const double eta = std::pow(2.0, -std::sqrt(16.0 + 36.0) / 20.0);
  EXPECT_NEAR(good / 100000.0, 0.5 * (1 + eta), 0.005);
  // Sampling a good rock: +10 and the rock turns bad; again: -10.
  s = RockSample::State{2, 0, 0b1, 0};
  auto st = m.step(s, RockSample::kSample, rng);
  EXPECT_EQ(st.reward, 10.0);
  EXPECT_EQ(st.next.good, 0);
  EXPECT_EQ(m.step(st.next, RockSample::kSample, rng).reward, -10.0);
  // Exit through the east edge.
  st = m.step(RockSample::State{6, 2, 0, 0}, RockSample::kEast, rng);
  EXPECT_TRUE(st.terminal);
  EXPECT_EQ(st.reward, 10.0);
}

TEST(RockSample, LegalActionsDependOnPositionOnly) {
  const RockSample m(RockSample::Params{});
  ActionList a;
  m.legal_actions(RockSample::State{0, 0, 0, 0}, a);  // south-west corner, no rock
  EXPECT_TRUE(a.contains(RockSample::kNorth));
  EXPECT_TRUE(a.contains(RockSample::kEast));
  EXPECT_FALSE(a.contains(RockSample::kSouth));
  EXPECT_FALSE(a.contains(RockSample::kWest));
  EXPECT_FALSE(a.contains(RockSample::kSample));
  EXPECT_EQ(a.size(), 2U + 8U);
  ActionList b;
  m.legal_actions(RockSample::State{2, 0, 0xff, 0}, b);
  EXPECT_TRUE(b.contains(RockSample::kSample));
}

TEST(RockSample, ExactMdpHeuristic) {
  const RockSample m(RockSample::Params{});
  const double g = 0.95;
  // No good rock: walk east, 6 moves then the exit.
  EXPECT_NEAR(m.heuristic(RockSample::State{0, 3, 0, 0}), std::pow(g, 6) * 10.0, 1e-12);
  // One good rock at (3, 4): 3 east + 1 north, sample, 3 east + exit:
  // g^4 * 10 + g^5 * g^3 * 10, unless going straight out is better (it is not).
  EXPECT_NEAR(m.heuristic(RockSample::State{0, 3, 1U << 5U, 0}), std::pow(g, 4) * 10 + std::pow(g, 8) * 10, 1e-12);
  // It bounds the value of any policy from above, e.g. of walking east at once.
  Rng rng(1);
  for (int i = 0; i < 100; ++i) {
    const auto s = m.sample_initial(rng);
    EXPECT_GE(m.heuristic(s), std::pow(g, 6) * 10.0 - 1e-12);
  }
  EXPECT_THROW(RockSample(RockSample::Params{7, 17}), InvalidInputError);
}

TEST(Tag, MapAndOpponentMovesAway) {
  const Tag m;
  std::set<std::pair<int, int>> cells;
  for (int c = 0; c < Tag::kCells; ++c) cells.emplace(m.row(c), m.col(c));
  EXPECT_EQ(cells.size(), 29U);
  EXPECT_EQ(m.distance(0, 0), 0);
  Rng rng(5);
  int stayed = 0;
  int total = 0;
  for (int i = 0; i < 20000; ++i) {
    auto s = m.sample_initial(rng);
    if (s.robot == s.opponent) continue;
    const auto st = m.step(s, Tag::kTag, rng);  // the robot does not move
    EXPECT_EQ(st.reward, -10.0);
    EXPECT_FALSE(st.terminal);
    EXPECT_GE(m.distance(st.next.robot, st.next.opponent), m.distance(s.robot, s.opponent));
    EXPECT_LE(std::abs(m.row(st.next.opponent) - m.row(s.opponent)) + std::abs(m.col(st.next.opponent) - m.col(s.opponent)), 1);
    stayed += st.next.opponent == s.opponent ? 1 : 0;
    ++total;
  }
  EXPECT_GT(stayed, total / 5);  // 0.2 stays, plus blocked moves
  const Tag::State same{7, 7, 0};
  const auto st = m.step(same, Tag::kTag, rng);
  EXPECT_TRUE(st.terminal);
  EXPECT_EQ(st.reward, 10.0);
  // The robot sees the opponent only in its own cell.
  const auto mv = m.step(Tag::State{20, 21, 0}, Tag::kEast, rng);
  EXPECT_EQ(mv.observation & 1U, mv.next.robot == mv.next.opponent ? 1U : 0U);
  EXPECT_EQ(mv.observation >> 1U, mv.next.robot);
  EXPECT_EQ(mv.reward, -1.0);
}

TEST(Tag, HeuristicAndParticleGenerator) {
  const Tag m;
  EXPECT_NEAR(m.heuristic(Tag::State{3, 3, 0}), 10.0, 1e-12);
  EXPECT_EQ(m.heuristic(Tag::State{3, 3, 1}), 0.0);
  EXPECT_LT(m.heuristic(Tag::State{0, 28, 0}), m.heuristic(Tag::State{0, 1, 0}));
  std::vector<Tag::State> out;
  Rng rng(1);
  const std::vector<Tag::State> parent{Tag::State{4, 5, 0}};
  m.generate_particles(parent, Tag::kEast, static_cast<Tag::Observation>(5 * 2 + 1), 10, rng, out);
  ASSERT_EQ(out.size(), 10U);
  for (const auto& s : out) EXPECT_TRUE(s == (Tag::State{5, 5, 0}));
}

}  // namespace
}  // namespace ctp::problems
