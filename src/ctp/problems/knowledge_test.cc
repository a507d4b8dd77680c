// Domain knowledge of the benchmark problems: RockSample's per-node posterior, preferred actions
// and belief heuristic (RockSampleKnowledge), Tag's exact MDP heuristic and per-node posterior
// (TagBelief), and ABT's per-node data.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "ctp/pomdp/abt.h"
#include "ctp/pomdp/model.h"
#include "ctp/pomdp/testing/abt_inspector.h"
#include "ctp/problems/rocksample.h"
#include "ctp/problems/tag.h"

namespace ctp::problems {
namespace {

using pomdp::ActionList;
using pomdp::Rng;
using K = RockSampleKnowledge;

static_assert(pomdp::HasNodeData<K> && pomdp::HasNodeActions<K> && pomdp::HasNodeHeuristic<K>);
static_assert(!pomdp::HasNodeData<RockSample> && !pomdp::HasNodeData<Tag>);
static_assert(pomdp::HasNodeData<TagBelief> && pomdp::HasNodeActions<TagBelief> && pomdp::HasNodeHeuristic<TagBelief>);

// Walks a random legal trajectory of the true POMDP from the start, tracking the node data.
struct Walk {
  std::vector<K::NodeData> data;
  std::vector<RockSample::State> states;
};

Walk random_walk(const K& m, Rng& rng, int steps) {
  Walk w;
  auto s = m.sample_initial(rng);
  K::NodeData d = m.root_data();
  w.data.push_back(d);
  w.states.push_back(s);
  for (int t = 0; t < steps; ++t) {
    ActionList legal;
    m.legal_actions(s, legal);
    pomdp::Action a = legal[rng.below(static_cast<std::uint32_t>(legal.size()))];
    if (a == RockSample::kEast && s.x + 1 == m.params().n) a = RockSample::kCheck0;  // stay inside
    const auto st = m.step(s, a, rng);
    d = m.child_data(d, a, st.observation);
    s = st.next;
    w.data.push_back(d);
    w.states.push_back(s);
  }
  return w;
}

TEST(RockSampleKnowledge, PosteriorIsBayesRuleAndPositionIsTracked) {
  const K m(RockSample::Params{}, K::Knowledge{});
  Rng rng(11);
  for (int ep = 0; ep < 200; ++ep) {
    // Exact posterior log-odds of each rock from the same history, in doubles.
    auto s = m.sample_initial(rng);
    K::NodeData d = m.root_data();
    std::vector<double> lo(8, 0.0);
    std::vector<bool> known(8, false);
    std::uint16_t sampled = 0;
    for (int t = 0; t < 40; ++t) {
      ActionList legal;
      m.legal_actions(s, legal);
      pomdp::Action a = legal[rng.below(static_cast<std::uint32_t>(legal.size()))];
      if (a == RockSample::kEast && s.x + 1 == 7) a = RockSample::kCheck0 + 3;
      const auto st = m.step(s, a, rng);
      if (a >= RockSample::kCheck0) {
        const int r = static_cast<int>(a - RockSample::kCheck0);
        const double p = m.check_accuracy(s.x, s.y, r);
        if (!known[static_cast<std::size_t>(r)]) {
          if (p >= 1.0) {
            known[static_cast<std::size_t>(r)] = true;
            lo[static_cast<std::size_t>(r)] = st.observation == RockSample::kGood ? 1e9 : -1e9;
          } else {
            // The stored log-odds saturate at +-126/16 nat (clamping is 1-Lipschitz: errors do not grow).
            lo[static_cast<std::size_t>(r)] = std::clamp(
                lo[static_cast<std::size_t>(r)] + (st.observation == RockSample::kGood ? 1 : -1) * std::log(p / (1 - p)),
                -126.0 / 16, 126.0 / 16);
          }
        }
      } else if (a == RockSample::kSample) {
        const int r = m.rock_at(s.x, s.y);
        sampled = static_cast<std::uint16_t>(sampled | (1U << static_cast<unsigned>(r)));
        known[static_cast<std::size_t>(r)] = true;
        lo[static_cast<std::size_t>(r)] = -1e9;
      }
      d = m.child_data(d, a, st.observation);
      s = st.next;
      ASSERT_EQ(d.x, s.x);
      ASSERT_EQ(d.y, s.y);
      ASSERT_EQ(d.sampled, sampled);
      for (int r = 0; r < 8; ++r) {
        const double exact = 1.0 / (1.0 + std::exp(-lo[static_cast<std::size_t>(r)]));
        const double clamped = lo[static_cast<std::size_t>(r)];
        if (known[static_cast<std::size_t>(r)]) {
          EXPECT_EQ(m.probability_good(d, r), exact) << r;
        } else {
          // Quantisation: at most 1/32 nat per check.
          const int checks = d.checks[static_cast<std::size_t>(r)];
          const double got = std::log(m.probability_good(d, r) / (1 - m.probability_good(d, r)));
          EXPECT_NEAR(got, clamped, checks / 32.0 + 1e-9) << r;
        }
      }
    }
  }
}

TEST(RockSampleKnowledge, PreferredActionsAreLegalAndFollowTheRules) {
  const K m(RockSample::Params{}, K::Knowledge{});
  Rng rng(12);
  for (int ep = 0; ep < 200; ++ep) {
    const Walk w = random_walk(m, rng, 30);
    for (std::size_t i = 0; i < w.data.size(); ++i) {
      const auto& s = w.states[i];
      const auto& d = w.data[i];
      ActionList pref;
      ActionList legal;
      m.node_actions(d, s, pref);
      m.legal_actions(s, legal);
      ASSERT_FALSE(pref.empty());
      for (auto a : pref) EXPECT_TRUE(legal.contains(a)) << a;
      const int here = m.rock_at(s.x, s.y);
      if (here >= 0 && ((d.sampled >> static_cast<unsigned>(here)) & 1U) == 0 && m.probability_good(d, here) > 0.5) {
        EXPECT_EQ(pref.size(), 1U);
        EXPECT_TRUE(pref.contains(RockSample::kSample));
      }
      // A rock believed bad is never sampled; a sampled rock is never checked again.
      if (here >= 0 && m.probability_good(d, here) < 0.5) {
        EXPECT_FALSE(pref.contains(RockSample::kSample));
      }
      for (int r = 0; r < 8; ++r) {
        if (((d.sampled >> static_cast<unsigned>(r)) & 1U) != 0) {
          EXPECT_FALSE(pref.contains(RockSample::kCheck0 + static_cast<pomdp::Action>(r)));
        }
      }
    }
  }
  // Without the option, the searched actions are the legal ones.
  const K plain(RockSample::Params{}, K::Knowledge{false, true});
  ActionList a;
  ActionList b;
  plain.node_actions(plain.root_data(), plain.sample_initial(rng), a);
  plain.legal_actions(plain.sample_initial(rng), b);
  EXPECT_EQ(a.size(), b.size());
}

// E over the posterior of the exact MDP value (full information) bounds the belief heuristic
// (the value of one executable policy) from above; with every rock known they coincide.
class BeliefHeuristic : public ::testing::TestWithParam<bool> {};

TEST_P(BeliefHeuristic, IsBelowTheMdpValueAndExactWhenAllIsKnown) {
  K::Knowledge kn;
  kn.check_on_arrival = GetParam();
  const K m(RockSample::Params{}, kn);
  Rng rng(13);
  for (int ep = 0; ep < 100; ++ep) {
    const Walk w = random_walk(m, rng, 25);
    for (std::size_t i = 0; i < w.data.size(); i += 5) {
      const auto& d = w.data[i];
      const auto& s = w.states[i];
      if (s.done != 0) continue;
      double upper = 0.0;
      for (unsigned mask = 0; mask < 256; ++mask) {
        double p = 1.0;
        for (int r = 0; r < 8; ++r) {
          const double g = m.probability_good(d, r);
          p *= ((mask >> static_cast<unsigned>(r)) & 1U) != 0 ? g : 1.0 - g;
        }
        if (p == 0.0) continue;
        upper += p * m.heuristic(RockSample::State{s.x, s.y, static_cast<std::uint16_t>(mask), 0});
      }
      const double h = m.belief_value(s.x, s.y, d);
      EXPECT_LE(h, upper + 1e-9);
      // At least the value of walking east at once.
      EXPECT_GE(h, std::pow(0.95, 6 - s.x) * 10.0 - 1e-9);
    }
  }
  // All rocks known: rocks 2 and 5 good, the others bad.
  K::NodeData d = m.root_data();
  for (int r = 0; r < 8; ++r) d.log_odds[static_cast<std::size_t>(r)] = static_cast<std::int8_t>(r == 2 || r == 5 ? K::kCertain : -K::kCertain);
  const RockSample::State s{0, 3, (1U << 2U) | (1U << 5U), 0};
  EXPECT_NEAR(m.belief_value(0, 3, d), m.heuristic(s), 1e-12);
  EXPECT_EQ(m.node_heuristic(s, d), m.belief_value(0, 3, d));
}

INSTANTIATE_TEST_SUITE_P(RockSampleKnowledge, BeliefHeuristic, ::testing::Values(false, true),
                         [](const ::testing::TestParamInfo<bool>& i) { return i.param ? "CheckOnArrival" : "Blind"; });

// With checks on arrival, a rock still even is worth g * 10 * P(good) to the leaf value, not
// nothing: at the start (every rock even) the value is above the blind policy's (walk east) and
// a good check result raises it.
TEST(RockSampleKnowledge, CheckOnArrivalCreditsTheRocksStillEven) {
  K::Knowledge blind_kn;
  K::Knowledge check_kn;
  check_kn.check_on_arrival = true;
  const K blind(RockSample::Params{}, blind_kn);
  const K check(RockSample::Params{}, check_kn);
  const K::NodeData d0 = check.root_data();
  const double walk_east = 10.0 * std::pow(0.95, 6);
  EXPECT_NEAR(blind.belief_value(0, 3, d0), walk_east, 1e-12);
  EXPECT_GT(check.belief_value(0, 3, d0), walk_east + 1.0);
  // Rock 0 reported good: more likely good than bad, worth more than before.
  const K::NodeData d1 = check.child_data(d0, RockSample::kCheck0, RockSample::kGood);
  EXPECT_GT(check.probability_good(d1, 0), 0.5);
  EXPECT_GT(check.belief_value(0, 3, d1), check.belief_value(0, 3, d0));
  // Every rock known bad: walk east.
  K::NodeData bad = d0;
  for (auto& lo : bad.log_odds) lo = static_cast<std::int8_t>(-K::kCertain);
  EXPECT_NEAR(check.belief_value(0, 3, bad), walk_east, 1e-12);
}

// ABT keeps the model's node data along the tree: the root's data after a real step is the
// child data of the step, and the root's searched actions are the node actions.
TEST(RockSampleKnowledge, AbtCarriesNodeDataAndSearchesTheNodeActions) {
  const K m(RockSample::Params{}, K::Knowledge{});
  pomdp::AbtParams p;
  p.ucb_c = 5.0;
  p.min_particles = 200;
  pomdp::Abt<K> abt(m, p, 3);
  Rng env(4);
  auto s = m.sample_initial(env);
  K::NodeData d = m.root_data();
  for (int t = 0; t < 10; ++t) {
    const auto dec = abt.search(pomdp::Budget{2000, 0.0});
    ASSERT_EQ(dec.status, pomdp::SearchStatus::kOk);
    ActionList pref;
    m.node_actions(d, s, pref);
    ASSERT_EQ(dec.stats.root_actions.size(), pref.size());
    for (std::size_t k = 0; k < pref.size(); ++k) EXPECT_EQ(dec.stats.root_actions[k].action, pref[k]);
    const auto st = m.step(s, dec.action, env);
    if (st.terminal) break;
    abt.update(dec.action, st.observation);
    d = m.child_data(d, dec.action, st.observation);
    EXPECT_TRUE(pomdp::testing::inspect(abt).root_node_data() == d) << t;
    abt.prune();
    EXPECT_TRUE(pomdp::testing::inspect(abt).root_node_data() == d) << t;
    s = st.next;
  }
}

TEST(Tag, OpponentMoveProbabilitiesMatchTheTransition) {
  const Tag m;
  Rng rng(21);
  for (int r = 0; r < Tag::kCells; r += 3) {
    for (int o = 0; o < Tag::kCells; o += 2) {
      double sum = 0.0;
      for (int to = 0; to < Tag::kCells; ++to) sum += m.opponent_move_probability(r, o, to);
      EXPECT_NEAR(sum, 1.0, 1e-12);
      if (r == o) continue;
      std::vector<int> count(Tag::kCells, 0);
      const int n = 20000;
      for (int i = 0; i < n; ++i) {
        const auto st = m.step(Tag::State{static_cast<std::uint8_t>(r), static_cast<std::uint8_t>(o), 0}, Tag::kTag, rng);
        ++count[st.next.opponent];
      }
      for (int to = 0; to < Tag::kCells; ++to) {
        EXPECT_NEAR(count[static_cast<std::size_t>(to)] / static_cast<double>(n), m.opponent_move_probability(r, o, to), 0.015);
      }
    }
  }
}

// The exact MDP value satisfies Bellman's equation, is 10 when tagging is possible, and bounds
// from above the return of a policy that knows the opponent's cell (greedy chase, Monte Carlo).
TEST(Tag, MdpHeuristicIsTheFullyObservableValue) {
  Tag::Params tp;
  tp.heuristic = Tag::Params::Heuristic::kMdp;
  const Tag m(tp);
  const double g = 0.95;
  for (int r = 0; r < Tag::kCells; ++r) {
    for (int o = 0; o < Tag::kCells; ++o) {
      double best = r == o ? 10.0 : -1e300;
      for (int a = 0; a < 5; ++a) {
        if (a == 4 && r == o) continue;
        double ev = 0.0;
        for (int to = 0; to < Tag::kCells; ++to) {
          const int r2 = a == 4 ? r : m.moved(r, a);
          ev += m.opponent_move_probability(r, o, to) * m.mdp_value(r2, to);
        }
        best = std::max(best, (a == 4 ? -10.0 : -1.0) + g * ev);
      }
      EXPECT_NEAR(m.mdp_value(r, o), best, 1e-8);
      EXPECT_EQ(m.heuristic(Tag::State{static_cast<std::uint8_t>(r), static_cast<std::uint8_t>(o), 0}), m.mdp_value(r, o));
    }
  }
  EXPECT_EQ(m.mdp_value(5, 5), 10.0);
  Rng rng(22);
  for (int trial = 0; trial < 20; ++trial) {
    const auto s0 = m.sample_initial(rng);
    double total = 0.0;
    const int n = 300;
    for (int i = 0; i < n; ++i) {
      auto s = s0;
      double disc = 1.0;
      for (int t = 0; t < 200; ++t) {
        pomdp::Action a = Tag::kTag;
        if (s.robot != s.opponent) {
          int bestd = 1000;
          for (pomdp::Action b = 0; b < 4; ++b) {
            const int d = m.distance(m.moved(s.robot, static_cast<int>(b)), s.opponent);
            if (d < bestd) {
              bestd = d;
              a = b;
            }
          }
        }
        const auto st = m.step(s, a, rng);
        total += disc * st.reward;
        disc *= g;
        if (st.terminal) break;
        s = st.next;
      }
    }
    EXPECT_LE(total / n, m.mdp_value(s0.robot, s0.opponent) + 0.3);
  }
}

// TagBelief's node data is Bayes' posterior over the opponent's cell: along random histories of
// the true POMDP (first actions Tag and moves included), it equals the distribution of the
// opponent's cell among initial states that, simulated through the same actions, give the same
// observations (rejection sampling); its leaf value is the chase table averaged over it.
TEST(TagBelief, NodeDataIsThePosteriorOfTheOpponentsCell) {
  Tag::Params tp;
  tp.heuristic_steps_per_cell = 2.0;
  TagBelief::Knowledge averaged;
  averaged.policy_steps = 0;  // the leaf value checked below is the averaged chase estimate
  const TagBelief m(tp, averaged);
  const Tag plain(tp);
  Rng env(31);
  int compared = 0;
  for (int trial = 0; trial < 6; ++trial) {
    auto s = m.sample_initial(env);
    TagBelief::NodeData d = m.root_data();
    std::vector<pomdp::Action> actions;
    std::vector<Tag::Observation> obs;
    for (int t = 0; t < 4; ++t) {
      const auto a = static_cast<pomdp::Action>(t == 0 && trial % 2 == 0 ? Tag::kTag : env.below(4));
      const auto st = m.step(s, a, env);
      if (st.terminal) break;
      actions.push_back(a);
      obs.push_back(st.observation);
      d = m.child_data(d, a, st.observation);
      s = st.next;
      EXPECT_EQ(d.robot, s.robot);
      EXPECT_EQ(d.last, st.observation + 1U);
      double sum = 0.0;
      for (float p : d.opponent) sum += p;
      EXPECT_NEAR(sum, 1.0, 1e-5);
      // Rejection sampling of the same history.
      std::vector<double> count(Tag::kCells, 0.0);
      double accepted = 0.0;
      Rng sim(1000U + static_cast<std::uint64_t>(trial * 10 + t));
      for (int i = 0; i < 2000000 && accepted < 100000; ++i) {
        auto x = m.sample_initial(sim);
        bool ok = true;
        for (std::size_t k = 0; k < actions.size() && ok; ++k) {
          const auto r = m.step(x, actions[k], sim);
          ok = !r.terminal && r.observation == obs[k];
          x = r.next;
        }
        if (!ok) continue;
        count[x.opponent] += 1.0;
        accepted += 1.0;
      }
      ASSERT_GT(accepted, 2000.0);
      for (int c = 0; c < Tag::kCells; ++c) {
        // Five standard errors of the sampled frequency (at least 0.002).
        const double q = count[static_cast<std::size_t>(c)] / accepted;
        const double tol = std::max(0.002, 5.0 * std::sqrt(std::max(q, 1.0 / accepted) * (1.0 - q) / accepted));
        EXPECT_NEAR(d.opponent[static_cast<std::size_t>(c)], q, tol)
            << "trial " << trial << " step " << t << " cell " << c;
      }
      double expected = 0.0;
      for (int c = 0; c < Tag::kCells; ++c) {
        expected += d.opponent[static_cast<std::size_t>(c)] *
                    plain.heuristic(Tag::State{s.robot, static_cast<std::uint8_t>(c), 0});
      }
      EXPECT_NEAR(m.node_heuristic(s, d), expected, 1e-9);
      ++compared;
    }
  }
  EXPECT_GT(compared, 12);
  // Seen: the posterior is the robot's cell.
  const TagBelief::NodeData seen = m.child_data(m.root_data(), Tag::kEast, static_cast<Tag::Observation>(7 * 2 + 1));
  EXPECT_EQ(seen.opponent[7], 1.0F);
  EXPECT_EQ(m.node_heuristic(Tag::State{7, 7, 0}, seen), 10.0);
}

/// The cell the search policy heads for: the most likely cell discounted by its distance.
int policy_target(const TagBelief& m, const TagBelief::NodeData& b, double g) {
  int target = b.robot;
  double best = -1.0;
  for (int c = 0; c < Tag::kCells; ++c) {
    const double w = b.opponent[static_cast<std::size_t>(c)] * std::pow(g, m.distance(b.robot, c));
    if (w > best) {
      best = w;
      target = c;
    }
  }
  return target;
}

/// The first move (in action order) that changes the cell and ends nearest `target`.
pomdp::Action policy_move(const TagBelief& m, int robot, int target) {
  pomdp::Action dir = 0;
  int nearest = 1 << 20;
  for (pomdp::Action k = 0; k < 4; ++k) {
    const int to = m.moved(robot, static_cast<int>(k));
    if (to != robot && m.distance(to, target) < nearest) {
      nearest = m.distance(to, target);
      dir = k;
    }
  }
  return dir;
}

/// A cell drawn from the posterior.
int draw_cell(const TagBelief::NodeData& d, Rng& rng) {
  double u = rng.uniform();
  int opp = 0;
  for (; opp < Tag::kCells - 1; ++opp) {
    u -= d.opponent[static_cast<std::size_t>(opp)];
    if (u < 0.0) break;
  }
  return opp;
}

/// One return of the search policy written out here, against an opponent drawn from the node's
/// posterior, the policy tracking the posterior with child_data; the chase estimate after its
/// last step unless it caught the opponent.
double sampled_policy_return(const TagBelief& m, const Tag::Params& tp, int policy_steps, const TagBelief::NodeData& d,
                             Rng& rng) {
  const double g = tp.discount;
  Tag::State x{d.robot, static_cast<std::uint8_t>(draw_cell(d, rng)), 0};
  TagBelief::NodeData b = d;
  double ret = 0.0;
  double gt = 1.0;
  for (int t = 0; t < policy_steps; ++t) {
    const pomdp::Action dir = policy_move(m, b.robot, policy_target(m, b, g));
    const auto st = m.step(x, dir, rng);
    ret += gt * st.reward;
    gt *= g;
    x = st.next;
    if ((st.observation & 1U) != 0) return ret + gt * tp.tag_reward;
    b = m.child_data(b, dir, st.observation);
  }
  return ret + gt * m.expected_heuristic(b.robot, b);
}

// TagBelief's policy value is the expected return of its search policy from the node's belief:
// Monte Carlo of the policy against opponents drawn from the posterior, the policy tracking the
// posterior with child_data, agrees with the exact computation; longer policies are worth more
// than the chase estimate averaged over the posterior where the opponent is hard to find.
TEST(TagBelief, PolicyValueIsTheSearchPolicysExpectedReturn) {
  Tag::Params tp;
  tp.heuristic_steps_per_cell = 2.0;
  TagBelief::Knowledge kn;
  kn.policy_steps = 12;
  const TagBelief m(tp, kn);
  Rng env(41);
  int compared = 0;
  for (int trial = 0; trial < 4; ++trial) {
    // A node a few steps into an episode.
    auto s = m.sample_initial(env);
    TagBelief::NodeData d = m.root_data();
    for (int t = 0; t < 3; ++t) {
      const auto a = static_cast<pomdp::Action>(env.below(4));
      const auto st = m.step(s, a, env);
      if (st.terminal || (st.observation & 1U) != 0) break;
      d = m.child_data(d, a, st.observation);
      s = st.next;
    }
    if (d.robot == TagBelief::kUnknownCell) continue;
    ++compared;
    const double exact = m.policy_value(d);
    Rng sim(500U + static_cast<std::uint64_t>(trial));
    const int n = 100000;
    double sum = 0.0;
    double sum2 = 0.0;
    for (int i = 0; i < n; ++i) {
      const double ret = sampled_policy_return(m, tp, kn.policy_steps, d, sim);
      sum += ret;
      sum2 += ret * ret;
    }
    const double mean = sum / n;
    const double se = std::sqrt(std::max(0.0, sum2 / n - mean * mean) / n);
    EXPECT_NEAR(exact, mean, 4.0 * se + 1e-3) << "trial " << trial;
  }
  EXPECT_GE(compared, 3);
  // A node whose observation saw the opponent: Tag at once, +10 (at the first step and later).
  const TagBelief::NodeData seen_first = m.child_data(m.root_data(), Tag::kEast, static_cast<Tag::Observation>(7 * 2 + 1));
  EXPECT_DOUBLE_EQ(m.node_heuristic(Tag::State{7, 7, 0}, seen_first), 10.0);
  const TagBelief::NodeData unseen = m.child_data(m.root_data(), Tag::kEast, static_cast<Tag::Observation>(12 * 2));
  const TagBelief::NodeData seen_later = m.child_data(unseen, Tag::kEast, static_cast<Tag::Observation>(13 * 2 + 1));
  EXPECT_DOUBLE_EQ(m.node_heuristic(Tag::State{13, 13, 0}, seen_later), 10.0);
  EXPECT_LT(m.node_heuristic(Tag::State{12, 3, 0}, unseen), 10.0);
  // Zero steps of the policy: the averaged chase estimate.
  TagBelief::Knowledge none;
  none.policy_steps = 0;
  const TagBelief avg(tp, none);
  const TagBelief::NodeData d = avg.child_data(avg.root_data(), Tag::kWest, static_cast<Tag::Observation>(10 * 2));
  EXPECT_EQ(avg.node_heuristic(Tag::State{10, 3, 0}, d), avg.expected_heuristic(10, d));
}

// With preferred actions, TagBelief searches TagKnowledge's actions; without, the legal ones.
TEST(TagBelief, SearchesThePreferredOrTheLegalActions) {
  TagBelief::Knowledge kn;
  kn.preferred_actions = true;
  const TagBelief pref(Tag::Params{}, kn);
  const TagBelief legal;
  const TagKnowledge knowledge;
  const Tag::State s{3, 9, 0};
  for (const auto o : {Tag::Observation{3 * 2}, Tag::Observation{3 * 2 + 1}, Tag::Observation{20 * 2}}) {
    const auto d = pref.child_data(pref.root_data(), Tag::kNorth, o);
    ActionList a;
    ActionList b;
    ActionList c;
    pref.node_actions(d, s, a);
    knowledge.node_actions(static_cast<TagKnowledge::NodeData>(o + 1U), s, b);
    legal.node_actions(d, s, c);
    EXPECT_EQ(std::vector<pomdp::Action>(a.begin(), a.end()), std::vector<pomdp::Action>(b.begin(), b.end()));
    EXPECT_EQ(c.size(), 5U);
  }
}

}  // namespace
}  // namespace ctp::problems
