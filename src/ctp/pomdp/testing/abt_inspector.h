#pragma once
/// Test-only access to the inside of an Abt solver (abt.h): its node statistics, stored
/// histories, root particles and storage counters, and the building of a tree from given
/// histories. For tests and test tools only: not part of the library's interface.

#include <cstddef>
#include <cstdint>
#include <map>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "ctp/common/error.h"
#include "ctp/pomdp/abt.h"

namespace ctp::pomdp::testing {

template <Model M>
class AbtInspector {
 public:
  using State = typename M::State;
  using NodeData = typename Abt<M>::NodeData;

  /// Per-node statistics (see snapshot()).
  struct ActionSummary {
    Action action;
    std::uint32_t visits;
    double total;
  };
  struct NodeSummary {
    std::uint32_t visits = 0;      ///< sum of the action visit counts
    std::uint32_t leaf_count = 0;  ///< histories that end at this node with a leaf value
    double leaf_sum = 0.0;
    double value = 0.0;
    std::vector<ActionSummary> actions;  ///< visited actions only, in the model's order
  };
  using Path = std::vector<std::pair<Action, std::uint64_t>>;  ///< (action, observation key) from the root
  using Snapshot = std::map<Path, NodeSummary>;

  /// `abt` must outlive the inspector.
  explicit AbtInspector(const Abt<M>& abt) : abt_(&abt) {}

  /// Statistics of every node below the root with at least one history, keyed by path.
  [[nodiscard]] Snapshot snapshot() const {
    const auto& t = abt_->tree_;
    Snapshot out;
    std::vector<std::pair<std::uint32_t, Path>> stack;
    stack.emplace_back(t.root, Path{});
    while (!stack.empty()) {
      auto [id, path] = std::move(stack.back());
      stack.pop_back();
      const auto& nd = t.nodes[id];
      if (nd.visits == 0 && nd.leaf_count == 0 && id != t.root) continue;
      NodeSummary sum;
      sum.visits = nd.visits;
      sum.leaf_count = nd.leaf_count;
      sum.leaf_sum = nd.leaf_sum;
      sum.value = nd.value;
      if (nd.first_action != kNone) {
        for (std::uint32_t k = 0; k < nd.num_actions; ++k) {
          const auto& as = t.actions[nd.first_action + k];
          if (as.n > 0) sum.actions.push_back(ActionSummary{t.action_ids[nd.first_action + k], as.n, as.total});
          for (std::uint32_t e = as.first_edge; e != kNone; e = t.edges[e].next) {
            Path p = path;
            p.emplace_back(t.action_ids[nd.first_action + k], t.edges[e].key);
            stack.emplace_back(t.edges[e].child, std::move(p));
          }
        }
      }
      out.emplace(std::move(path), std::move(sum));
    }
    return out;
  }

  /// Calls f(states, actions, ends_terminal) for every history below the root (particle-only
  /// histories excluded), from the root entry to its end, in storage order.
  template <class F>
  void for_each_history(F&& f) const {
    const auto& t = abt_->tree_;
    std::vector<State> states;
    std::vector<Action> acts;
    for (const auto& run : t.root_entries) {
      const std::uint32_t first = run.first;
      if ((t.entries[first].flags & Tree::kParticle) != 0) continue;
      states.clear();
      acts.clear();
      bool terminal = false;
      for (std::uint32_t j = first;; ++j) {
        const auto& e = t.entries[j];
        states.push_back(e.state);
        if ((e.flags & Tree::kLast) != 0) {
          terminal = (e.flags & Tree::kTerminalEnd) != 0;
          break;
        }
        acts.push_back(t.action_of(e));
      }
      f(std::as_const(states), std::as_const(acts), terminal);
    }
  }

  /// Number of particles (history entries) of the current root belief (0 before the first step,
  /// when the root samples the model's initial belief directly).
  [[nodiscard]] std::size_t root_particle_count() const {
    return abt_->tree_.root_initial ? 0 : abt_->tree_.root_entries.size();
  }
  /// The states of the root belief's particles.
  [[nodiscard]] std::vector<State> root_particles() const {
    const auto& t = abt_->tree_;
    std::vector<State> out;
    for (const auto& run : t.root_entries) out.push_back(t.entries[run.first].state);
    return out;
  }
  [[nodiscard]] double root_value() const { return abt_->tree_.nodes[abt_->tree_.root].value; }
  /// The model's data of the root node (models with node data only).
  [[nodiscard]] const NodeData& root_node_data() const
    requires HasNodeData<M>
  {
    return abt_->tree_.data[abt_->tree_.root];
  }
  /// History entries held in memory (from the first chunk not yet given back).
  [[nodiscard]] std::size_t stored_entries() const { return abt_->tree_.stored_entries(); }
  /// Entries the root reaches (its histories from the root entry on, replenished particles included).
  [[nodiscard]] std::size_t live_entries() const { return abt_->tree_.live_entries; }
  /// Belief nodes held (not on the free list; unreachable ones still waiting to be freed count).
  [[nodiscard]] std::size_t node_count() const { return abt_->tree_.node_count(); }
  /// Bytes held by the solver's arenas and scratch buffers (capacities, not sizes).
  [[nodiscard]] std::uint64_t memory_bytes() const { return abt_->memory_bytes(); }

  /// Adds to `abt` one history given by its states and actions (states.size() == actions.size() + 1),
  /// computing rewards, observations and the leaf value with the model's split step. Used to
  /// build a tree "from scratch" from known histories (e.g. to check a repair).
  /// Throws InvalidInputError if an action is not legal at its node.
  static void insert_history(Abt<M>& abt, std::span<const State> states, std::span<const Action> actions)
    requires HasSplitStep<M>
  {
    if (states.size() != actions.size() + 1) {
      throw InvalidInputError("insert_history: need one more state than actions");
    }
    auto& t = abt.tree_;
    const M& model = *abt.model_;
    const auto first = static_cast<std::uint32_t>(t.entries.size());
    std::uint32_t node = t.root;
    for (std::size_t j = 0; j < actions.size(); ++j) {
      const State& s = states[j];
      if (!t.expand(node, s)) throw InvalidInputError("insert_history: no legal action at depth " + std::to_string(j));
      const std::uint16_t slot = t.slot_of(node, actions[j]);
      if (slot == Tree::kNoSlot) {
        throw InvalidInputError("insert_history: action not legal at depth " + std::to_string(j));
      }
      const State& next = states[j + 1];
      const double r = model.reward(s, actions[j], next);
      if (model.is_terminal(next)) {
        t.push_step(s, node, slot, kNone, r);
        t.push_terminal(next);
        t.add_run(first);
        return;
      }
      const auto o = model.observation(s, actions[j], next, abt.rng_);
      const auto [e, created] = t.child_edge(node, slot, model.obs_key(o), o);
      (void)created;
      t.push_step(s, node, slot, e, r);
      node = t.edges[e].child;
    }
    const auto depth = static_cast<std::uint32_t>(actions.size());
    t.push_last(states.back(), node, abt.evaluate_leaf(states.back(), node, depth));
    t.add_run(first);
  }

 private:
  using Tree = AbtTree<M>;
  static constexpr std::uint32_t kNone = Tree::kNone;

  const Abt<M>* abt_;
};

/// An inspector of `abt` (which must outlive it).
template <Model M>
[[nodiscard]] AbtInspector<M> inspect(const Abt<M>& abt) {
  return AbtInspector<M>(abt);
}

/// AbtInspector::insert_history.
template <Model M>
  requires HasSplitStep<M>
void insert_history(Abt<M>& abt, std::span<const typename M::State> states, std::span<const Action> actions) {
  AbtInspector<M>::insert_history(abt, states, actions);
}

}  // namespace ctp::pomdp::testing
