#pragma once
/// ABT, the Adaptive Belief Tree (Kurniawati & Yadav, ISRR 2013), over any `Model` (model.h).
///
/// How the histories, belief nodes and values are stored: abt_tree.h.
///
/// Search. Sample a start state from the root's particles (the initial belief before the first
/// real step), descend with UCB1 (ucb.h: untried actions first, in random order), extend one new
/// step past the tree, evaluate the new leaf (rollout.h: heuristic or unstored rollout), back the
/// values up.
///
/// Between real steps the tree is kept (update, abt_update.h): the matching child becomes the
/// root, its particles are replenished (model generator, else bounded rejection sampling), and the
/// unreachable rest is reclaimed (AbtParams::prune, abt_prune.h: by default a bounded share per
/// step into free lists, and the oldest live histories moved so that the entry chunks they leave
/// can be freed; or compacted all at once). `repair` (abt_repair.h) revises only the histories
/// whose states a model change affects.
///
/// Tests look inside through testing/abt_inspector.h.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <utility>
#include <vector>

#include "ctp/pomdp/abt_prune.h"
#include "ctp/pomdp/abt_tree.h"
#include "ctp/pomdp/arena_allocator.h"
#include "ctp/pomdp/belief_update.h"
#include "ctp/pomdp/model.h"
#include "ctp/pomdp/rng.h"
#include "ctp/pomdp/rollout.h"
#include "ctp/pomdp/search_types.h"
#include "ctp/pomdp/ucb.h"

namespace ctp::pomdp {

namespace testing {
template <Model M>
class AbtInspector;
}  // namespace testing

/// What a call to Abt::repair did.
struct RepairStats {
  std::uint64_t histories_checked = 0;    ///< histories below the root examined
  std::uint64_t histories_affected = 0;   ///< histories with at least one flagged state
  std::uint64_t histories_truncated = 0;  ///< histories whose branch or next state changed (tail re-simulated)
  std::uint64_t entries_revised = 0;      ///< entries whose reward, leaf value or branch was recomputed
};

/// The ABT solver over the model `M` (see the file comment): search, then update after each real
/// step, and repair after a change of the model.
template <Model M>
class Abt {
 public:
  using State = typename M::State;
  using Observation = typename M::Observation;
  using NodeData = typename NodeDataOf<M>::type;

  /// `model` must outlive the solver; a model change is made on it by the caller, then `repair`.
  /// Throws InvalidInputError naming the field on bad parameters or a discount outside (0, 1].
  Abt(const M& model, AbtParams params, std::uint64_t seed)
      : model_(&model),
        params_(validated(params)),
        gamma_(checked_discount(model.discount())),
        rng_(seed),
        start_rng_(start_stream_seed(seed)),
        tree_(model, params_.estimator, gamma_),
        leaf_(model, params_.max_depth, params_.leaf, gamma_) {}

  /// Reserves arena space for `history_steps` stored entries (and proportionally for nodes), so
  /// that searches with a deadline do not pay for reallocations.
  void reserve(std::size_t history_steps) { tree_.reserve(history_steps); }

  /// Forgets everything: the root is the initial belief again. The generator is not reseeded.
  void reset() { tree_.reset(); }

  /// Runs one search from the current root within `budget` and recommends an action.
  /// Throws InvalidInputError on a bad budget.
  Decision search(const Budget& budget) {
    budget.validate();
    Deadline clock(budget.time_ms);
    Decision d;
    // The start states are the root's particles as they are when the search begins: the histories
    // it adds are not drawn from. They are read where they are stored, not copied first (a copy
    // cost time in proportion to the particles, about 1 s for 716,000 left-turn states, before
    // the first iteration).
    const auto particles = static_cast<std::uint32_t>(tree_.root_initial ? 0 : tree_.root_entries.size());
    if (!tree_.root_initial && particles == 0) {
      d.status = SearchStatus::kNoParticles;
      fill_stats(d.stats, 0, clock.elapsed_ms());
      return d;
    }
    {
      const State probe =
          tree_.root_initial ? model_->sample_initial(rng_) : tree_.entries[tree_.root_entries.front().first].state;
      if (!tree_.expand(tree_.root, probe)) {
        d.status = SearchStatus::kNoLegalActions;
        fill_stats(d.stats, 0, clock.elapsed_ms());
        return d;
      }
    }
    max_depth_seen_ = 0;
    const std::uint64_t it = tree_.root_initial ? search_from_initial_belief(budget, clock)
                                                : search_from_particles(budget, clock, particles);
    d.action = recommend();
    fill_stats(d.stats, it, clock.elapsed_ms());
    return d;
  }

  /// Moves the root after the real action `a` and observation `obs`: the matching child (with its
  /// statistics) becomes the root, its particles are replenished up to min_particles, and the
  /// unreachable rest of the tree is reclaimed as params.prune says (PruneMode). Defined in
  /// abt_update.h.
  UpdateStats update(Action a, const Observation& obs);

  /// Revises the stored histories after a change of the model (already made by the caller on the
  /// model object). `affected(state) -> ChangeMask` says what the change touches at a state; a
  /// transition s -> s' is revised if s or s' is flagged. Flagged rewards and leaf values are
  /// recomputed; a flagged transition is resampled and, if the next state changes, the history
  /// is cut there and re-simulated; a flagged observation is recomputed and the history moves to
  /// another branch only if the observation key changed. Statistics are removed before and added
  /// back after each revision, so they equal those of the revised histories. Defined in
  /// abt_repair.h.
  template <class F>
    requires HasSplitStep<M>
  RepairStats repair(F&& affected);

  /// Drops everything not reachable from the root (histories are cut at the root entry) and
  /// compacts the arenas. Statistics below the root are unchanged.
  void prune() { compact_tree(tree_); }

  [[nodiscard]] const AbtParams& params() const { return params_; }

 private:
  friend class testing::AbtInspector<M>;
  using Tree = AbtTree<M>;
  using Entry = typename Tree::Entry;
  using Run = typename Tree::Run;
  using Node = typename Tree::Node;
  using ActionStat = typename Tree::ActionStat;
  static constexpr std::uint32_t kNone = Tree::kNone;
  static constexpr std::uint16_t kNoSlot = Tree::kNoSlot;
  static constexpr std::uint8_t kLast = Tree::kLast;
  static constexpr std::uint8_t kDead = Tree::kDead;
  static constexpr std::uint8_t kParticle = Tree::kParticle;
  static constexpr std::uint8_t kTerminalEnd = Tree::kTerminalEnd;

  /// Q(b, a) of a visited action.
  struct MeanQ {
    double operator()(const ActionStat& s) const { return s.total / static_cast<double>(s.n); }
  };

  /// Where a repair cuts a history: the entry whose step changed, and the step's new outcome.
  struct Cut {
    std::uint32_t at = kNone;
    State next{};
    bool terminal = false;
    bool key_known = false;  ///< `key` (and `obs`) already computed
    std::uint64_t key = 0;
    std::optional<Observation> obs;
  };

  /// The start-particle stream's seed: another SplitMix64 expansion of the solver's seed.
  static constexpr std::uint64_t start_stream_seed(std::uint64_t seed) noexcept {
    std::uint64_t x = seed ^ 0xa0761d6478bd642fULL;
    return splitmix64(x);
  }

  /// The search loop before the first real step: each history starts from a sample of the
  /// model's initial belief. Returns the iterations run.
  std::uint64_t search_from_initial_belief(const Budget& budget, const Deadline& clock) {
    std::uint64_t it = 0;
    while ((budget.iterations == 0 || it < budget.iterations) && !clock.expired()) {
      const auto first = static_cast<std::uint32_t>(tree_.entries.size());
      simulate_from(model_->sample_initial(rng_), tree_.root, 0);
      tree_.add_run(first);
      ++it;
    }
    return it;
  }

  /// The search loop from the root's `particles` (> 0) particles. Returns the iterations run.
  std::uint64_t search_from_particles(const Budget& budget, const Deadline& clock, std::uint32_t particles) {
    // The start particles are drawn from a stream of their own, two iterations ahead, so that
    // the root entry a start is read from (far from the others in the arena: a cache miss) is
    // already in the cache when its iteration begins: its place in root_entries is prefetched
    // two iterations ahead, the entry itself one iteration ahead.
    const auto& runs = tree_.root_entries;
    std::uint64_t it = 0;
    std::uint32_t cur = start_rng_.below(particles);
    std::uint32_t nxt = start_rng_.below(particles);
    tree_.prefetch_entry(runs[cur].first);
#if defined(__GNUC__)
    __builtin_prefetch(&runs[nxt]);
#endif
    while ((budget.iterations == 0 || it < budget.iterations) && !clock.expired()) {
      const std::uint32_t start = runs[cur].first;
      const std::uint32_t after = start_rng_.below(particles);
#if defined(__GNUC__)
      __builtin_prefetch(&runs[after]);
#endif
      tree_.prefetch_entry(runs[nxt].first);
      const auto first = static_cast<std::uint32_t>(tree_.entries.size());
      simulate_from(tree_.entries[start].state, tree_.root, 0);
      tree_.add_run(first);
      ++it;
      cur = nxt;
      nxt = after;
    }
    return it;
  }

  /// UCB1 at `node` (expanded, with at least one action): the slot of the action to try.
  std::uint16_t select(std::uint32_t node) {
    const Node& nd = tree_.nodes[node];
    return static_cast<std::uint16_t>(
        select_ucb1(tree_.actions.data() + nd.first_action, nd.num_actions, nd.visits, params_.ucb_c, rng_, MeanQ{}));
  }

  /// The value of a new leaf holding `s` at `node`, `depth` below the root.
  double evaluate_leaf(const State& s, std::uint32_t node, std::uint32_t depth) {
    if constexpr (HasNodeHeuristic<M>) {
      return leaf_(s, tree_.data[node], depth, rng_);
    } else {
      (void)node;
      return leaf_(s, depth, rng_);
    }
  }

  /// Appends the entries of a history that continues from `s` at `node`, `depth` below the root.
  void simulate_from(State s, std::uint32_t node, std::uint32_t depth) {
    for (;;) {
      max_depth_seen_ = std::max(max_depth_seen_, depth);
      if (depth >= params_.max_depth || !tree_.expand(node, s)) {
        tree_.push_last(s, node, 0.0);
        return;
      }
      const std::uint16_t slot = select(node);
      const std::uint32_t ai = tree_.nodes[node].first_action + slot;
      auto st = model_->step(s, Action{tree_.action_ids[ai]}, rng_);
      if (st.terminal) {
        tree_.push_step(s, node, slot, kNone, st.reward);
        tree_.push_terminal(st.next);
        return;
      }
      const auto [e, created] = tree_.child_edge(node, slot, model_->obs_key(st.observation), st.observation);
      tree_.push_step(s, node, slot, e, st.reward);
      const std::uint32_t child = tree_.edges[e].child;
      if (created) {
        max_depth_seen_ = std::max(max_depth_seen_, depth + 1);
        const double v = evaluate_leaf(st.next, child, depth + 1);
        tree_.push_last(st.next, child, v);
        return;
      }
      s = std::move(st.next);
      node = child;
      ++depth;
    }
  }

  [[nodiscard]] Action recommend() const {
    const Node& nd = tree_.nodes[tree_.root];
    if (nd.first_action == kNone || nd.num_actions == 0) return kNoAction;
    const std::uint32_t k =
        recommended_index(tree_.actions.data() + nd.first_action, nd.num_actions, params_.recommendation, MeanQ{});
    return tree_.action_ids[nd.first_action + k];
  }

  /// Bytes held by the arenas and the scratch buffers (capacities, not sizes).
  [[nodiscard]] std::uint64_t memory_bytes() const {
    return tree_.memory_bytes() + scratch_index_.capacity() * sizeof(Run) +
           (parent_states_.capacity() + scratch_states_.capacity()) * sizeof(State) +
           masks_.capacity() * sizeof(ChangeMask);
  }

  void fill_stats(SearchStats& st, std::uint64_t iterations, double ms) const {
    const Node& nd = tree_.nodes[tree_.root];
    fill_storage_stats(st, iterations, tree_.node_count(), tree_.stored_entries(), memory_bytes());
    st.max_depth = max_depth_seen_;
    st.time_ms = ms;
    st.root_value = nd.value;
    st.root_actions.clear();
    if (nd.first_action != kNone) {
      for (std::uint32_t k = 0; k < nd.num_actions; ++k) {
        const ActionStat& as = tree_.actions[nd.first_action + k];
        st.root_actions.push_back(ActionValue{tree_.action_ids[nd.first_action + k], as.n,
                                              as.n > 0 ? as.total / static_cast<double>(as.n) : 0.0});
      }
    }
  }

  // Steps of update (abt_update.h).
  [[nodiscard]] std::uint32_t root_edge(Action a, std::uint64_t key) const;
  std::size_t keep_histories_through(std::uint32_t edge);
  void collect_parent_states();
  std::size_t replenish_root(Action a, const Observation& obs);
  bool evict_oldest_histories();
  void prune_after_update(std::uint32_t old_root, std::uint32_t new_root, bool evicted, UpdateStats& us);

  // Steps of repair (abt_repair.h).
  template <class F>
  ChangeMask flag_states(const Run& run, F& affected);
  Cut revise_history(const Run& run, RepairStats& rs);
  Run resimulate_from_cut(const Run& run, const Cut& cut);

  const M* model_;
  AbtParams params_;
  double gamma_;
  Rng rng_;
  Rng start_rng_;  ///< draws each search iteration's start particle from the root's (see search())
  AbtTree<M> tree_;
  LeafEvaluator<M> leaf_;
  ArenaVector<Run> scratch_index_;  ///< update: the child's runs, then swapped with the root's
  std::vector<State> parent_states_;
  std::vector<State> scratch_states_;
  std::vector<ChangeMask> masks_;
  std::uint32_t max_depth_seen_ = 0;
};

}  // namespace ctp::pomdp

#include "ctp/pomdp/abt_repair.h"
#include "ctp/pomdp/abt_update.h"
