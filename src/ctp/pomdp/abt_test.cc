#include "ctp/pomdp/abt.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <map>
#include <new>
#include <tuple>
#include <vector>

#include "ctp/common/error.h"
#include "ctp/pomdp/testing/abt_inspector.h"
#include "ctp/pomdp/testing/corridor_model.h"

// Counts heap allocations made while `g_counting` is set (to check the search loop's arenas).
namespace {
bool g_counting = false;
long g_allocations = 0;
}  // namespace
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"  // false positive on replaced operators
void* operator new(std::size_t n) {
  if (g_counting) ++g_allocations;
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t /*n*/) noexcept { std::free(p); }
#pragma GCC diagnostic pop

namespace ctp::pomdp {
namespace {

using testing::Corridor;
using testing::insert_history;
using testing::inspect;
using Solver = Abt<Corridor>;
using Inspector = testing::AbtInspector<Corridor>;
using Snapshot = Inspector::Snapshot;

double tol(double x) { return 1e-9 * (1.0 + std::abs(x)); }

void expect_same_statistics(const Snapshot& a, const Snapshot& b) {
  ASSERT_EQ(a.size(), b.size());
  auto ib = b.begin();
  for (auto ia = a.begin(); ia != a.end(); ++ia, ++ib) {
    ASSERT_EQ(ia->first, ib->first);
    const auto& x = ia->second;
    const auto& y = ib->second;
    EXPECT_EQ(x.visits, y.visits);
    EXPECT_EQ(x.leaf_count, y.leaf_count);
    EXPECT_NEAR(x.leaf_sum, y.leaf_sum, tol(x.leaf_sum));
    EXPECT_NEAR(x.value, y.value, tol(x.value));
    ASSERT_EQ(x.actions.size(), y.actions.size());
    for (std::size_t k = 0; k < x.actions.size(); ++k) {
      EXPECT_EQ(x.actions[k].action, y.actions[k].action);
      EXPECT_EQ(x.actions[k].visits, y.actions[k].visits);
      EXPECT_NEAR(x.actions[k].total, y.actions[k].total, tol(x.actions[k].total));
    }
  }
}

AbtParams small_params() {
  AbtParams p;
  p.ucb_c = 5.0;
  p.max_depth = 12;
  p.min_particles = 200;
  return p;
}

TEST(SearchTypes, NamesRoundTrip) {
  for (ValueEstimator e : {ValueEstimator::kMax, ValueEstimator::kMean})
    EXPECT_EQ(parse_value_estimator(to_string(e)), e);
  for (Recommendation r : {Recommendation::kBestMean, Recommendation::kMostVisited}) {
    EXPECT_EQ(parse_recommendation(to_string(r)), r);
  }
  EXPECT_EQ(to_string(ValueEstimator::kMean), "mean");
  EXPECT_EQ(to_string(Recommendation::kMostVisited), "most-visited");
  EXPECT_FALSE(parse_value_estimator("median"));
  EXPECT_FALSE(parse_value_estimator("Max"));
  EXPECT_FALSE(parse_recommendation("best_mean"));
  // The statuses' names, as the planner's fallback reasons and the reports spell them.
  EXPECT_EQ(to_string(SearchStatus::kNoLegalActions), "no_legal_actions");
  EXPECT_EQ(to_string(BeliefStatus::kLowParticles), "low_particles");
  EXPECT_EQ(to_string(ArenaPages::kSmall), "small");
  EXPECT_EQ(find_named<BeliefStatus>("depleted"), BeliefStatus::kDepleted);
}

TEST(Abt, IterationBudgetIsExactAndRootVisitsCountIterations) {
  Corridor model;
  Solver abt(model, small_params(), 1);
  const Decision d = abt.search(Budget{1234, 0.0});
  ASSERT_EQ(d.status, SearchStatus::kOk);
  EXPECT_EQ(d.stats.iterations, 1234U);
  std::uint64_t visits = 0;
  for (const auto& av : d.stats.root_actions) visits += av.visits;
  EXPECT_EQ(visits, 1234U);
  EXPECT_EQ(d.stats.root_actions.size(), 3U);
  EXPECT_GT(d.stats.tree_nodes, 1U);
  EXPECT_GT(d.stats.history_steps, 1234U);
  EXPECT_GT(d.stats.max_depth, 1U);
  EXPECT_GT(d.stats.memory_bytes, 0U);
  // Values are discounted sums of rewards in [-5, 10].
  for (const auto& av : d.stats.root_actions) {
    EXPECT_LE(av.q, 10.0 / (1 - 0.95));
    EXPECT_GE(av.q, -5.0 / (1 - 0.95));
  }
  // The recommendation is the best mean Q.
  const auto best = std::max_element(d.stats.root_actions.begin(), d.stats.root_actions.end(),
                                     [](const ActionValue& a, const ActionValue& b) { return a.q < b.q; });
  EXPECT_EQ(d.action, best->action);
}

TEST(Abt, SameSeedAndIterationBudgetGiveBitIdenticalResults) {
  auto run = [](std::uint64_t seed) {
    Corridor model;
    Solver abt(model, small_params(), seed);
    Rng env(77);
    auto s = model.sample_initial(env);
    std::vector<double> trace;
    for (int t = 0; t < 6; ++t) {
      const Decision d = abt.search(Budget{800, 0.0});
      trace.push_back(static_cast<double>(d.action));
      for (const auto& av : d.stats.root_actions) {
        trace.push_back(av.q);
        trace.push_back(static_cast<double>(av.visits));
      }
      const auto st = model.step(s, d.action, env);
      if (st.terminal) break;
      abt.update(d.action, st.observation);
      s = st.next;
    }
    return trace;
  };
  const auto a = run(3);
  const auto b = run(3);
  const auto c = run(4);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i], b[i]) << i;  // bit for bit
  EXPECT_NE(a, c);
}

TEST(Abt, TreeReuseKeepsTheChildStatistics) {
  for (const PruneMode prune :
       {PruneMode::kIncremental, PruneMode::kAmortised, PruneMode::kEveryStep, PruneMode::kNever}) {
    SCOPED_TRACE(std::string(to_string(prune)));
    Corridor model;
    AbtParams p = small_params();
    p.min_particles = 1;
    p.prune = prune;
    Solver abt(model, p, 5);
    abt.search(Budget{5000, 0.0});
    const Snapshot before = inspect(abt).snapshot();
    // The most visited child of (Right, o).
    std::uint64_t key = 0;
    std::uint32_t best = 0;
    for (const auto& [path, sum] : before) {
      if (path.size() == 1 && path[0].first == Corridor::kRight && sum.visits >= best) {
        best = sum.visits;
        key = path[0].second;
      }
    }
    ASSERT_GT(best, 0U);
    const UpdateStats us = abt.update(Corridor::kRight, static_cast<Corridor::Observation>(key));
    EXPECT_TRUE(us.reused_child);
    EXPECT_EQ(us.status, BeliefStatus::kOk);
    Snapshot expected;
    for (const auto& [path, sum] : before) {
      if (!path.empty() && path[0] == std::make_pair(Action{Corridor::kRight}, key)) {
        expected.emplace(Inspector::Path(path.begin() + 1, path.end()), sum);
      }
    }
    const Snapshot after = inspect(abt).snapshot();
    ASSERT_EQ(expected.size(), after.size());
    auto ia = after.begin();
    for (auto ie = expected.begin(); ie != expected.end(); ++ie, ++ia) {
      ASSERT_EQ(ie->first, ia->first);
      EXPECT_EQ(ie->second.visits, ia->second.visits);
      EXPECT_EQ(ie->second.value, ia->second.value);  // exactly: nothing is recomputed
      ASSERT_EQ(ie->second.actions.size(), ia->second.actions.size());
      for (std::size_t k = 0; k < ie->second.actions.size(); ++k) {
        EXPECT_EQ(ie->second.actions[k].total, ia->second.actions[k].total);
      }
    }
    // Particles of the new root: the states of the histories through (Right, o).
    EXPECT_EQ(inspect(abt).root_particle_count(),
              expected.begin()->second.visits + expected.begin()->second.leaf_count);
    // Searching on from the reused root works.
    EXPECT_EQ(abt.search(Budget{500, 0.0}).status, SearchStatus::kOk);
  }
}

// A model whose every particle is told apart by its id, which never changes: one action, one
// observation, no reward. What a search's histories start from is then seen in the root's
// particles after it.
struct Tagged {
  struct State {
    std::uint32_t id = 0;
  };
  using Observation = std::uint8_t;
  State sample_initial(Rng& rng) const { return State{static_cast<std::uint32_t>(rng())}; }
  StepResult<State, Observation> step(const State& s, Action /*a*/, Rng& /*rng*/) const { return {s, 0, 0.0, false}; }
  void legal_actions(const State& /*s*/, ActionList& out) const { out.push_back(0); }
  [[nodiscard]] double discount() const { return 0.95; }
  [[nodiscard]] std::uint64_t obs_key(Observation o) const { return o; }
};

TEST(Abt, SearchStartsAreDrawnUniformlyFromTheParticlesTheRootHadWhenItBegan) {
  constexpr std::uint32_t kParticles = 400;
  constexpr std::uint32_t kDraws = 20 * kParticles;
  for (const std::uint64_t seed : {1ULL, 2ULL, 3ULL}) {
    SCOPED_TRACE(seed);
    AbtParams p = small_params();
    p.min_particles = 1;
    const Tagged model;
    Abt<Tagged> abt(model, p, seed);
    abt.search(Budget{kParticles, 0.0});
    ASSERT_EQ(abt.update(0, 0).status, BeliefStatus::kOk);
    const auto before = inspect(abt).root_particles();
    ASSERT_EQ(before.size(), kParticles);
    std::map<std::uint32_t, std::uint32_t> drawn;  // id -> times drawn
    for (const auto& s : before) drawn[s.id] = 0;
    ASSERT_EQ(drawn.size(), kParticles);  // distinct ids
    abt.search(Budget{kDraws, 0.0});
    const auto after = inspect(abt).root_particles();
    ASSERT_EQ(after.size(), kParticles + kDraws);
    for (std::size_t i = 0; i < kParticles; ++i) EXPECT_EQ(after[i].id, before[i].id);
    for (std::size_t i = kParticles; i < after.size(); ++i) {
      const auto it = drawn.find(after[i].id);
      ASSERT_NE(it, drawn.end()) << "history " << i << " started from a state the root did not have";
      ++it->second;
    }
    // Uniform draws with replacement: counts about Poisson(20), so the dispersion statistic is
    // about kParticles +- sqrt(2 kParticles) (28). Drawing from the histories the search adds
    // as well (a Polya urn) would make it about 20 times larger.
    const double mean = static_cast<double>(kDraws) / kParticles;
    double chi2 = 0.0;
    for (const auto& [id, n] : drawn) chi2 += (n - mean) * (n - mean) / mean;
    EXPECT_LT(std::abs(chi2 - kParticles), 6.0 * std::sqrt(2.0 * kParticles)) << "chi2 " << chi2;
  }
}

TEST(Abt, ReplenishesTheRootBeliefWithConsistentParticles) {
  Corridor model;
  AbtParams p = small_params();
  p.min_particles = 3000;
  Solver abt(model, p, 8);
  abt.search(Budget{200, 0.0});
  const UpdateStats us = abt.update(Corridor::kRight, 1);
  EXPECT_EQ(us.status, BeliefStatus::kReplenished);
  EXPECT_GT(us.added_particles, 0U);
  ASSERT_EQ(inspect(abt).root_particle_count(), 3000U);
  for (const auto& s : inspect(abt).root_particles()) {
    EXPECT_EQ(model.sensor[static_cast<std::size_t>(s.pos)], 1);
    EXPECT_EQ(s.done, 0);
  }
  EXPECT_EQ(abt.search(Budget{300, 0.0}).status, SearchStatus::kOk);
}

TEST(Abt, BoundedReplenishmentReportsLowParticlesAndDepletion) {
  Corridor model;
  AbtParams p = small_params();
  p.min_particles = 1000;
  p.max_replenish_attempts = 20;
  {
    Solver abt(model, p, 8);
    abt.search(Budget{200, 0.0});
    const UpdateStats us = abt.update(Corridor::kRight, 1);
    EXPECT_EQ(us.status, BeliefStatus::kLowParticles);
    EXPECT_GT(us.particles, 0U);
    EXPECT_LT(us.particles, 1000U);
  }
  {
    Solver abt(model, p, 8);
    abt.search(Budget{200, 0.0});
    const UpdateStats us = abt.update(Corridor::kRight, 7);  // no cell has sensor value 7
    EXPECT_EQ(us.status, BeliefStatus::kDepleted);
    EXPECT_EQ(us.particles, 0U);
    const Decision d = abt.search(Budget{100, 0.0});
    EXPECT_EQ(d.status, SearchStatus::kNoParticles);
    EXPECT_EQ(d.action, kNoAction);
  }
}

TEST(AbtRepair, StatisticsEqualThoseOfTheSameHistoriesSimulatedFromScratchUnderTheNewModel) {
  for (const bool moved : {false, true}) {
    Corridor model;
    Solver abt(model, small_params(), 11);
    abt.search(Budget{3000, 0.0});
    if (moved) {
      Rng env(5);
      const auto st = model.step(Corridor::State{3, 0}, Corridor::kRight, env);
      abt.update(Corridor::kRight, st.observation);
      abt.search(Budget{2000, 0.0});
    }
    // The change: the exit reward of cell 2, the sensor of cell 4, a wall in cell 6.
    model.exit_reward[2] = 20.0;
    model.sensor[4] = static_cast<std::uint8_t>((model.sensor[4] + 1) % 3);
    model.wall[6] = 1;
    const auto affected = [](const Corridor::State& s) {
      ChangeMask m = kChangeNone;
      if (s.pos == 2) m |= kChangeReward | kChangeHeuristic;
      if (s.pos == 4) m |= kChangeObservation;
      if (s.pos == 5 || s.pos == 7) m |= kChangeTransition;
      return m;
    };
    const RepairStats rs = abt.repair(affected);
    EXPECT_GT(rs.histories_checked, 0U);
    EXPECT_GT(rs.histories_affected, 0U);
    EXPECT_GT(rs.histories_truncated, 0U);
    EXPECT_LT(rs.histories_affected, rs.histories_checked);

    Solver scratch(model, small_params(), 99);
    std::size_t n = 0;
    inspect(abt).for_each_history(
        [&](const std::vector<Corridor::State>& states, const std::vector<Action>& actions, bool) {
          insert_history(scratch, states, actions);
          ++n;
        });
    EXPECT_EQ(n, rs.histories_checked);
    expect_same_statistics(inspect(abt).snapshot(), inspect(scratch).snapshot());
    // And the search goes on.
    EXPECT_EQ(abt.search(Budget{500, 0.0}).status, SearchStatus::kOk);
  }
}

TEST(Abt, BoundedHistoriesAfterAStepKeepConsistentStatistics) {
  Corridor model;
  AbtParams p = small_params();
  p.max_root_histories = 300;
  Solver abt(model, p, 31);
  abt.search(Budget{4000, 0.0});
  const UpdateStats us = abt.update(Corridor::kRight, 1);
  EXPECT_NE(us.status, BeliefStatus::kDepleted);
  EXPECT_LE(inspect(abt).root_particle_count(), 300U);
  // The statistics are those of the histories that were kept.
  Solver scratch(model, p, 99);
  std::size_t n = 0;
  inspect(abt).for_each_history(
      [&](const std::vector<Corridor::State>& states, const std::vector<Action>& actions, bool) {
        insert_history(scratch, states, actions);
        ++n;
      });
  EXPECT_GT(n, 0U);
  expect_same_statistics(inspect(abt).snapshot(), inspect(scratch).snapshot());
  p.max_root_histories = 10;  // below min_particles
  EXPECT_THROW(Solver(model, p, 1), InvalidInputError);
}

TEST(AbtRepair, AnUnchangedObservationKeepsItsBranch) {
  // The reference toolkit's check is inverted (an unchanged branch is treated as changed):
  // flagging every observation without changing the model must change nothing.
  Corridor model;
  Solver abt(model, small_params(), 12);
  abt.search(Budget{3000, 0.0});
  const Snapshot before = inspect(abt).snapshot();
  const RepairStats rs = abt.repair([](const Corridor::State&) { return ChangeMask{kChangeObservation}; });
  EXPECT_EQ(rs.histories_affected, rs.histories_checked);
  EXPECT_EQ(rs.histories_truncated, 0U);
  expect_same_statistics(before, inspect(abt).snapshot());
}

TEST(AbtRepair, AChangedObservationMovesTheHistoryToTheNewBranch) {
  Corridor model;
  Solver abt(model, small_params(), 13);
  abt.search(Budget{3000, 0.0});
  for (auto& s : model.sensor) s = 0;  // the sensor goes blind: every observation is 0 (exit: 9)
  const RepairStats rs = abt.repair([](const Corridor::State&) { return ChangeMask{kChangeObservation}; });
  EXPECT_GT(rs.histories_truncated, 0U);
  for (const auto& [path, sum] : inspect(abt).snapshot()) {
    for (const auto& [a, key] : path) EXPECT_TRUE(key == 0 || key == 9) << key;
  }
  Solver scratch(model, small_params(), 99);
  inspect(abt).for_each_history([&](const std::vector<Corridor::State>& states, const std::vector<Action>& actions,
                                    bool) { insert_history(scratch, states, actions); });
  expect_same_statistics(inspect(abt).snapshot(), inspect(scratch).snapshot());
}

TEST(Abt, NoHeapAllocationPerSimulatedStep) {
  Corridor model;
  Solver abt(model, small_params(), 21);
  abt.search(Budget{100, 0.0});
  g_allocations = 0;
  g_counting = true;
  const Decision d = abt.search(Budget{20000, 0.0});
  g_counting = false;
  // Arena growth is geometric: a few dozen reallocations for 20000 iterations (each of several
  // simulated steps), plus the result's vector.
  EXPECT_LT(g_allocations, 100) << "iterations " << d.stats.iterations << " entries " << d.stats.history_steps;
  EXPECT_GT(d.stats.history_steps, 40000U);
}

TEST(Abt, BadOptionsGiveClearErrors) {
  Corridor model;
  Solver abt(model, small_params(), 1);
  try {
    abt.search(Budget{});
    FAIL() << "a zero budget must throw";
  } catch (const InvalidInputError& e) {
    EXPECT_NE(std::string(e.what()).find("budget"), std::string::npos) << e.what();
  }
  EXPECT_THROW(abt.search(Budget{0, -1.0}), InvalidInputError);
  AbtParams p = small_params();
  p.max_depth = 0;
  try {
    Solver bad(model, p, 1);
    FAIL() << "max_depth 0 must throw";
  } catch (const InvalidInputError& e) {
    EXPECT_NE(std::string(e.what()).find("max_depth"), std::string::npos) << e.what();
  }
  p = small_params();
  p.ucb_c = -1.0;
  EXPECT_THROW(Solver(model, p, 1), InvalidInputError);
  p = small_params();
  p.min_particles = 0;
  EXPECT_THROW(Solver(model, p, 1), InvalidInputError);
}

TEST(Abt, TimeBudgetEndsTheSearch) {
  Corridor model;
  Solver abt(model, small_params(), 2);
  const Decision d = abt.search(Budget{0, 5.0});
  EXPECT_EQ(d.status, SearchStatus::kOk);
  EXPECT_GT(d.stats.iterations, 0U);
  // Both limits: the iteration limit ends this one first.
  const Decision e = abt.search(Budget{10, 10000.0});
  EXPECT_EQ(e.stats.iterations, 10U);
}

// One real step of the corridor: the true state moves under `a` and gives the observation.
Corridor::Observation real_step(const Corridor& model, Corridor::State& truth, Action a, Rng& rng) {
  const auto st = model.step(truth, a, rng);
  truth = st.next;
  return st.observation;
}

TEST(Abt, EveryPruneModeGivesTheSameEpisode) {
  // How the unreachable part is given back must not change what the search does: with the
  // storage order untouched (trees small enough that no history is moved), the four modes make
  // the same decisions and statistics bit for bit, although the incremental one reuses freed
  // nodes, edges and action blocks for the new ones.
  Corridor model(12);
  struct Run {
    std::vector<Action> actions;
    std::vector<double> values;
    std::size_t nodes = 0;
  };
  std::vector<Run> runs;
  for (const PruneMode mode :
       {PruneMode::kIncremental, PruneMode::kAmortised, PruneMode::kEveryStep, PruneMode::kNever}) {
    AbtParams p = small_params();
    p.prune = mode;
    Solver abt(model, p, 77);
    Rng world(5);
    Corridor::State truth{0, 0};
    Run r;
    for (int step = 0; step < 10; ++step) {
      const Decision d = abt.search(Budget{1000, 0.0});
      ASSERT_EQ(d.status, SearchStatus::kOk);
      r.actions.push_back(d.action);
      for (const auto& av : d.stats.root_actions) r.values.push_back(av.q);
      const Action real = step % 3 == 2 ? Corridor::kLeft : Corridor::kRight;  // keep the episode going
      abt.update(real, real_step(model, truth, real, world));
    }
    r.nodes = inspect(abt).node_count();
    runs.push_back(std::move(r));
  }
  for (std::size_t m = 1; m < runs.size(); ++m) {
    EXPECT_EQ(runs[m].actions, runs[0].actions) << "mode " << m;
    EXPECT_EQ(runs[m].values, runs[0].values) << "mode " << m;  // exactly
  }
  EXPECT_LT(runs[0].nodes, runs[3].nodes);  // incremental holds fewer nodes than "never"
}

// A stored history as for_each_history gives it: states, actions, whether it ends terminal.
using History = std::tuple<std::vector<Corridor::State>, std::vector<Action>, bool>;

std::vector<History> histories(const Solver& s) {
  std::vector<History> out;
  inspect(s).for_each_history([&](const auto& states, const auto& acts, bool terminal) {
    out.emplace_back(std::vector<Corridor::State>(states.begin(), states.end()),
                     std::vector<Action>(acts.begin(), acts.end()), terminal);
  });
  return out;
}

// An order of histories, to compare two sets of them.
bool history_less(const History& x, const History& y) {
  const auto& [xs, xa, xt] = x;
  const auto& [ys, ya, yt] = y;
  auto key = [](const std::vector<Corridor::State>& v) {
    std::vector<int> k;
    for (const auto& st : v) k.push_back(st.pos * 2 + st.done);
    return k;
  };
  return std::tie(xa, xt) < std::tie(ya, yt) || (std::tie(xa, xt) == std::tie(ya, yt) && key(xs) < key(ys));
}

TEST(Abt, IncrementalReclaimKeepsEveryLiveHistoryAndGivesBackTheRest) {
  // Over an episode long enough for the oldest histories to be moved and the entry chunks below
  // them given back: after every real step the root's histories are exactly the suffixes of the
  // histories that went through (action, observation), the subtree's statistics are unchanged,
  // the live count is theirs, and less is held than by a solver that keeps everything.
  Corridor model(12);
  AbtParams p = small_params();
  p.max_depth = 30;
  p.min_particles = 1;
  p.prune = PruneMode::kIncremental;
  Solver abt(model, p, 3);
  AbtParams pn = p;
  pn.prune = PruneMode::kNever;
  Solver never(model, pn, 3);
  Rng world(9);
  Corridor::State truth{0, 0};
  bool gave_back = false;
  std::uint64_t moved = 0;
  std::uint64_t freed = 0;
  for (int step = 0; step < 14; ++step) {
    SCOPED_TRACE(step);
    ASSERT_EQ(abt.search(Budget{20000, 0.0}).status, SearchStatus::kOk);
    never.search(Budget{20000, 0.0});
    const Action real = step % 3 == 2 ? Corridor::kLeft : Corridor::kRight;
    const Corridor::Observation o = real_step(model, truth, real, world);
    // What the new root must hold: the suffixes of the histories through (real, o).
    std::vector<History> expected;
    Rng unused(1);
    for (auto& [states, acts, terminal] : histories(abt)) {
      if (acts.empty() || acts[0] != real || (terminal && states.size() == 2)) continue;
      if (model.observation(states[0], real, states[1], unused) != o) continue;
      expected.emplace_back(std::vector<Corridor::State>(states.begin() + 1, states.end()),
                            std::vector<Action>(acts.begin() + 1, acts.end()), terminal);
    }
    Snapshot sub;
    for (const auto& [path, sum] : inspect(abt).snapshot()) {
      if (!path.empty() && path[0] == std::make_pair(Action{real}, std::uint64_t{o})) {
        sub.emplace(Inspector::Path(path.begin() + 1, path.end()), sum);
      }
    }
    const std::size_t held_before = inspect(abt).stored_entries();
    const UpdateStats us = abt.update(real, o);
    never.update(real, o);
    moved += us.moved_entries;
    freed += us.freed_nodes;
    if (us.released_entries > 0) {
      gave_back = true;
      EXPECT_LT(inspect(abt).stored_entries(), held_before + us.moved_entries + 1);
    }
    std::vector<History> got = histories(abt);
    std::sort(expected.begin(), expected.end(), history_less);
    std::sort(got.begin(), got.end(), history_less);
    ASSERT_EQ(got.size(), expected.size());
    EXPECT_TRUE(got == expected);
    if (!expected.empty()) expect_same_statistics(inspect(abt).snapshot(), sub);
    std::size_t live = inspect(abt).root_particle_count() - got.size();  // replenished one-entry particles
    for (const auto& h : got) live += std::get<0>(h).size();
    EXPECT_EQ(inspect(abt).live_entries(), live);
  }
  EXPECT_TRUE(gave_back);
  EXPECT_GT(moved, 0U);
  EXPECT_GT(freed, 0U);
  EXPECT_LT(inspect(abt).stored_entries(), inspect(never).stored_entries());
  EXPECT_LT(inspect(abt).memory_bytes(), inspect(never).memory_bytes());
  // A full compaction after chunks were given back renumbers from 0 and keeps everything live.
  std::vector<History> before = histories(abt);
  const Snapshot stats = inspect(abt).snapshot();
  const std::size_t live = inspect(abt).live_entries();
  abt.prune();
  std::vector<History> after = histories(abt);
  std::sort(before.begin(), before.end(), history_less);
  std::sort(after.begin(), after.end(), history_less);
  EXPECT_TRUE(after == before);
  expect_same_statistics(inspect(abt).snapshot(), stats);
  EXPECT_EQ(inspect(abt).stored_entries(), live);
  EXPECT_EQ(abt.search(Budget{500, 0.0}).status, SearchStatus::kOk);
}

}  // namespace
}  // namespace ctp::pomdp
