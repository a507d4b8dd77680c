#pragma once
/// The storage of ABT (abt.h): the stored histories, the belief tree over them, and the node
/// statistics that must stay equal to what the histories through each node say.
///
/// Storage. Every simulated episode (history) is kept: a contiguous run of entries
/// (state, action, reward, observation edge) in one arena. A belief node's particles are the
/// history entries that pass through it; each entry holds its state by value, so "the entries
/// that use a state" is the entry itself and a model change is found by scanning the entries
/// below the root. Belief nodes, per-action statistics and observation edges are arenas
/// (std::vector addressed by 32-bit index): the search loop allocates nothing per simulated step
/// beyond amortised vector growth.
///
/// Values. For action a at node b, Q(b, a) = total(b, a) / n(b, a) with
///   total(b, a) = sum over entries through (b, a) of r + gamma * V(child of the entry)
/// (terminal next states contribute r only), and V(b) from the estimator (max over visited
/// actions, or the visit-weighted mean). A node with no visited action has V = the mean of the
/// leaf values of the histories that end there (heuristic or rollout). When V(child) changes,
/// the parent's total is re-credited by gamma * count(edge) * dV, up the history (backup).
///
/// What the unreachable part of the tree costs and how it is given back: abt_prune.h.

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <utility>

#include "ctp/common/error.h"
#include "ctp/pomdp/arena_allocator.h"
#include "ctp/pomdp/model.h"
#include "ctp/pomdp/search_types.h"

namespace ctp::pomdp {

/// One ABT solver's histories and tree. Its arenas are public: the solver's search, update and
/// repair (abt.h) and the pruning (abt_prune.h) read and write them directly; the members below
/// are the operations that must keep histories, nodes and statistics consistent.
template <Model M>
class AbtTree {
 public:
  static constexpr std::uint32_t kNone = 0xffffffffU;
  static constexpr std::uint16_t kNoSlot = 0xffffU;
  using State = typename M::State;
  using Observation = typename M::Observation;
  using NodeData = typename NodeDataOf<M>::type;

  /// One step of a stored history.
  struct Entry {
    double value;        ///< reward of the step; for the last entry, its leaf value
    std::uint32_t node;  ///< belief node holding `state` (kNone for a terminal end)
    std::uint32_t edge;  ///< observation edge taken (kNone: last entry, or next state terminal)
    std::uint16_t slot;  ///< index of the action among the node's legal actions (kNoSlot: last)
    std::uint8_t flags;  ///< kLast, kDead, kParticle, kTerminalEnd
    State state;
  };
  static constexpr std::uint8_t kLast = 1;         ///< last entry of its history
  static constexpr std::uint8_t kDead = 2;         ///< replaced by a repair, dropped by the next prune
  static constexpr std::uint8_t kParticle = 4;     ///< a replenished particle (a one-entry history, no statistics)
  static constexpr std::uint8_t kTerminalEnd = 8;  ///< the entry's state is terminal (not in any node)

  /// The stored part of one history below the root: entries first..last (last has kLast).
  struct Run {
    std::uint32_t first;
    std::uint32_t last;
  };
  struct Node {
    double value = 0.0;
    double leaf_sum = 0.0;
    std::uint32_t leaf_count = 0;
    std::uint32_t visits = 0;
    std::uint32_t first_action = kNone;
    std::uint32_t num_actions = 0;
  };
  struct ActionStat {  // 16 bytes; the action id is in the parallel arena action_ids
    double total = 0.0;
    std::uint32_t n = 0;
    std::uint32_t first_edge = kNone;
  };
  struct Edge {
    std::uint64_t key;
    std::uint32_t child;
    std::uint32_t next;
    std::uint32_t count;
  };

  /// An empty tree whose root is the initial belief. `model` must outlive the tree; `discount` is
  /// the model's, checked by the caller.
  AbtTree(const M& model, ValueEstimator estimator, double discount)
      : model_(&model), estimator_(estimator), gamma_(discount) {
    reset();
  }

  /// Reserves arena space for `history_steps` stored entries (and proportionally for nodes).
  void reserve(std::size_t history_steps) {
    entries.reserve(history_steps);
    nodes.reserve(history_steps / 4);
    if constexpr (HasNodeData<M>) data.reserve(history_steps / 4);
    actions.reserve(history_steps / 2);
    edges.reserve(history_steps / 4);
  }

  /// Forgets everything: the root is the initial belief again.
  void reset() {
    entries.clear();
    nodes.clear();
    actions.clear();
    action_ids.clear();
    edges.clear();
    root_entries.clear();
    data.clear();
    clear_free_lists();
    nodes.push_back(Node{});
    if constexpr (HasNodeData<M>) data.push_back(model_->root_data());
    last_pruned_size = 0;
    live_entries = 0;
    nodes_made = 0;
    entries_at_update = 0;
    root = 0;
    root_initial = true;
  }

  /// Allocates the action statistics of `node`, if not done yet, from the legal actions at `s`
  /// (reusing a freed block of the same size). False if there are none.
  bool expand(std::uint32_t node, const State& s) {
    // Once per simulated step: the test of an expanded node stays small enough to be inlined.
    if (nodes[node].first_action != kNone) return nodes[node].num_actions > 0;
    return allocate_actions(node, s);
  }

  /// A new belief node, the child of `parent` after action `a` and observation `o`.
  std::uint32_t new_node(std::uint32_t parent, Action a, const Observation& o) {
    ++nodes_made;
    if (!free_nodes.empty()) {
      const std::uint32_t id = free_nodes.back();
      free_nodes.pop_back();
      nodes[id] = Node{};
      if constexpr (HasNodeData<M>) data[id] = model_->child_data(data[parent], a, o);
      return id;
    }
    const auto id = static_cast<std::uint32_t>(nodes.size());
    nodes.push_back(Node{});
    if constexpr (HasNodeData<M>) data.push_back(model_->child_data(data[parent], a, o));
    (void)parent;
    (void)a;
    (void)o;
    return id;
  }

  /// The edge of the action in `slot` at `node` with observation key `key`, created (with a new
  /// child node, whose data follows from the observation `o`) if missing; true if created.
  std::pair<std::uint32_t, bool> child_edge(std::uint32_t node, std::uint16_t slot, std::uint64_t key,
                                            const Observation& o) {
    const std::uint32_t ai = nodes[node].first_action + slot;
    for (std::uint32_t e = actions[ai].first_edge; e != kNone; e = edges[e].next) {
      if (edges[e].key == key) return {e, false};
    }
    const std::uint32_t child = new_node(node, Action{action_ids[ai]}, o);
    std::uint32_t e;
    if (!free_edges.empty()) {
      e = free_edges.back();
      free_edges.pop_back();
      edges[e] = Edge{key, child, actions[ai].first_edge, 0};
    } else {
      e = static_cast<std::uint32_t>(edges.size());
      edges.push_back(Edge{key, child, actions[ai].first_edge, 0});
    }
    actions[ai].first_edge = e;
    return {e, true};
  }

  /// Appends an entry: a step from `s` at `node` by the action in `slot`, reward `r`.
  void push_step(const State& s, std::uint32_t node, std::uint16_t slot, std::uint32_t edge, double r) {
    entries.push_back(Entry{r, node, edge, slot, 0, s});
  }
  /// Appends the last entry of a history that ends at `node` with leaf value `v`.
  void push_last(const State& s, std::uint32_t node, double v) {
    entries.push_back(Entry{v, node, kNone, kNoSlot, kLast, s});
  }
  /// Appends the last entry of a history that ends in the terminal state `s`.
  void push_terminal(const State& s) {
    entries.push_back(Entry{0.0, kNone, kNone, kNoSlot, static_cast<std::uint8_t>(kLast | kTerminalEnd), s});
  }

  /// Records the history stored from `first` to the last entry as one of the root's and backs it up.
  void add_run(std::uint32_t first) {
    const auto last = static_cast<std::uint32_t>(entries.size() - 1);
    root_entries.push_back(Run{first, last});
    live_entries += last - first + 1;
    backup(first, last, +1);
  }

  /// Adds (sign = +1) or removes (sign = -1) the contribution of the history stored in entries
  /// first..last.
  void backup(std::uint32_t first, std::uint32_t last, int sign) {
    double child_old = 0.0;
    double child_new = 0.0;
    const double s = static_cast<double>(sign);
    for (std::uint32_t j = last + 1; j-- > first;) {
      const Entry& e = entries[j];
      if ((e.flags & kLast) != 0) {
        if ((e.flags & kTerminalEnd) != 0) {
          child_old = child_new = 0.0;
          continue;
        }
        Node& nd = nodes[e.node];
        child_old = nd.value;
        nd.leaf_sum += s * e.value;
        add_count(nd.leaf_count, sign);
        if (nd.leaf_count == 0) nd.leaf_sum = 0.0;
        recompute(nd);
        child_new = nd.value;
        continue;
      }
      Node& nd = nodes[e.node];
      const double old = nd.value;
      ActionStat& as = actions[nd.first_action + e.slot];
      add_count(as.n, sign);
      add_count(nd.visits, sign);
      as.total += s * e.value;
      if (e.edge != kNone) {
        Edge& ed = edges[e.edge];
        const double c0 = static_cast<double>(ed.count);
        add_count(ed.count, sign);
        as.total += gamma_ * (static_cast<double>(ed.count) * child_new - c0 * child_old);
      }
      if (as.n == 0) as.total = 0.0;
      recompute(nd);
      child_old = old;
      child_new = nd.value;
    }
  }

  [[nodiscard]] Action action_of(const Entry& e) const { return action_ids[nodes[e.node].first_action + e.slot]; }

  /// The slot of action `a` among the actions of the expanded `node`, or kNoSlot.
  [[nodiscard]] std::uint16_t slot_of(std::uint32_t node, Action a) const {
    const Node& nd = nodes[node];
    for (std::uint32_t k = 0; k < nd.num_actions; ++k) {
      if (action_ids[nd.first_action + k] == a) return static_cast<std::uint16_t>(k);
    }
    return kNoSlot;
  }

  /// Calls f(run) for every history at the root, in order. Their root entries are far apart in
  /// the arena: with millions of histories (Tag keeps almost all) the scan is a string of cache
  /// misses, so the entries a few places ahead are prefetched.
  template <class F>
  void for_each_root_entry(F&& f) const {
    constexpr std::size_t kAhead = 16;
    const std::size_t n = root_entries.size();
    for (std::size_t i = 0; i < n; ++i) {
#if defined(__GNUC__)
      if (i + kAhead < n) __builtin_prefetch(&entries[root_entries[i + kAhead].first]);
#endif
      f(root_entries[i]);
    }
  }

  /// Puts the root's runs back in storage order (the reclaimer and the compaction rely on it).
  void sort_runs() {
    std::sort(root_entries.begin(), root_entries.end(), [](const Run& a, const Run& b) { return a.first < b.first; });
  }

  /// Asks the cache for the entry at `index` (all of its lines) ahead of its use.
  void prefetch_entry([[maybe_unused]] std::uint32_t index) const {
#if defined(__GNUC__)
    const auto* p = reinterpret_cast<const char*>(&entries[index]);
    for (std::size_t off = 0; off < sizeof(Entry); off += 64) __builtin_prefetch(p + off);
    __builtin_prefetch(p + sizeof(Entry) - 1);
#endif
  }

  void clear_free_lists() {
    free_nodes.clear();
    free_edges.clear();
    garbage.clear();
    for (auto& b : free_blocks) b.clear();
  }

  /// Puts `id`'s node, action block and edges on the free lists and its children other than
  /// `keep` on the list of unreachable subtrees still to be freed.
  void free_node(std::uint32_t id, std::uint32_t keep) {
    const Node& nd = nodes[id];
    if (nd.first_action != kNone && nd.num_actions > 0) {
      for (std::uint32_t k = 0; k < nd.num_actions; ++k) {
        for (std::uint32_t e = actions[nd.first_action + k].first_edge; e != kNone;) {
          const std::uint32_t next = edges[e].next;
          if (edges[e].child != keep) garbage.push_back(edges[e].child);
          free_edges.push_back(e);
          e = next;
        }
      }
      free_blocks[nd.num_actions].push_back(nd.first_action);
    }
    free_nodes.push_back(id);
  }

  /// History entries held in memory (from the first chunk not yet given back).
  [[nodiscard]] std::size_t stored_entries() const { return entries.size() - entries.front(); }
  /// Belief nodes held (not on the free list; unreachable ones still waiting to be freed count).
  [[nodiscard]] std::size_t node_count() const { return nodes.size() - free_nodes.size(); }
  /// Bytes held by the arenas (capacities, not sizes).
  [[nodiscard]] std::uint64_t memory_bytes() const {
    std::uint64_t blocks = 0;
    for (const auto& b : free_blocks) blocks += b.capacity() * sizeof(std::uint32_t);
    return entries.held_capacity() * sizeof(Entry) + nodes.capacity() * sizeof(Node) +
           actions.capacity() * sizeof(ActionStat) + edges.capacity() * sizeof(Edge) +
           (action_ids.capacity() + spare_action_ids.capacity()) * sizeof(std::uint16_t) +
           root_entries.capacity() * sizeof(Run) +
           (free_nodes.capacity() + free_edges.capacity() + garbage.capacity()) * sizeof(std::uint32_t) + blocks +
           spare_nodes.capacity() * sizeof(Node) + spare_actions.capacity() * sizeof(ActionStat) +
           spare_edges.capacity() * sizeof(Edge) + (data.capacity() + spare_data.capacity()) * sizeof(NodeData) +
           (node_map.capacity() + edge_map.capacity() + order.capacity()) * sizeof(std::uint32_t);
  }

  ChunkedArena<Entry> entries;  ///< chunked: growth moves nothing (see arena_allocator.h)
  Arena<Node> nodes;
  Arena<NodeData> data;  ///< parallel to nodes if the model has node data, else empty
  Arena<ActionStat> actions;
  Arena<std::uint16_t> action_ids;  ///< parallel to actions
  Arena<Edge> edges;
  /// The histories at the root, in storage order (their entries there: the root belief's particles).
  ArenaVector<Run> root_entries;
  /// PruneMode::kIncremental: nodes, edges and action blocks to reuse.
  Arena<std::uint32_t> free_nodes;
  Arena<std::uint32_t> free_edges;
  std::array<Arena<std::uint32_t>, kMaxActions + 1> free_blocks;  ///< first action of free blocks, by block size
  Arena<std::uint32_t> garbage;                                   ///< roots of unreachable subtrees not yet freed
  // The compaction's (abt_prune.h) rebuilt arenas and maps, kept from step to step for their capacity.
  Arena<Node> spare_nodes;
  Arena<NodeData> spare_data;
  Arena<ActionStat> spare_actions;
  Arena<std::uint16_t> spare_action_ids;
  Arena<Edge> spare_edges;
  Arena<std::uint32_t> node_map;
  Arena<std::uint32_t> edge_map;
  Arena<std::uint32_t> order;
  std::uint32_t root = 0;
  bool root_initial = true;  ///< the root is the initial belief (no particles: sample the model)
  std::size_t last_pruned_size = 0;
  std::size_t live_entries = 0;       ///< entries of the runs at the root
  std::size_t nodes_made = 0;         ///< nodes created since the last update
  std::size_t entries_at_update = 0;  ///< entries.size() after the last update

 private:
  /// expand() of a node not expanded yet.
  bool allocate_actions(std::uint32_t node, const State& s) {
    legal_.clear();
    if constexpr (HasNodeActions<M>) {
      model_->node_actions(data[node], s, legal_);
    } else {
      model_->legal_actions(s, legal_);
    }
    if (legal_.overflowed()) throw Error("model gave more than kMaxActions legal actions");
    for (Action a : legal_) {
      if (a >= kMaxActionId) throw Error("model gave an action id >= kMaxActionId");
    }
    std::uint32_t first;
    auto& spare = free_blocks[legal_.size()];
    if (!spare.empty()) {
      first = spare.back();
      spare.pop_back();
      for (std::size_t k = 0; k < legal_.size(); ++k) {
        actions[first + k] = ActionStat{0.0, 0, kNone};
        action_ids[first + k] = static_cast<std::uint16_t>(legal_[k]);
      }
    } else {
      first = static_cast<std::uint32_t>(actions.size());
      for (Action a : legal_) {
        actions.push_back(ActionStat{0.0, 0, kNone});
        action_ids.push_back(static_cast<std::uint16_t>(a));
      }
    }
    nodes[node].first_action = first;
    nodes[node].num_actions = static_cast<std::uint32_t>(legal_.size());
    return !legal_.empty();
  }

  static void add_count(std::uint32_t& x, int sign) {
    x = static_cast<std::uint32_t>(static_cast<std::int64_t>(x) + sign);
  }

  void recompute(Node& nd) const {
    const ActionStat* as = nd.first_action == kNone ? nullptr : actions.data() + nd.first_action;
    if (estimator_ == ValueEstimator::kMax) {
      double best = -std::numeric_limits<double>::infinity();
      bool any = false;
      for (std::uint32_t k = 0; k < nd.num_actions; ++k) {
        if (as[k].n == 0) continue;
        const double q = as[k].total / static_cast<double>(as[k].n);
        if (!any || q > best) best = q;
        any = true;
      }
      if (any) {
        nd.value = best;
      } else {
        nd.value = nd.leaf_count > 0 ? nd.leaf_sum / static_cast<double>(nd.leaf_count) : 0.0;
      }
    } else {
      double tot = nd.leaf_sum;
      std::uint64_t cnt = nd.leaf_count;
      for (std::uint32_t k = 0; k < nd.num_actions; ++k) {
        tot += as[k].total;
        cnt += as[k].n;
      }
      nd.value = cnt > 0 ? tot / static_cast<double>(cnt) : 0.0;
    }
  }

  const M* model_;
  ValueEstimator estimator_;
  double gamma_;
  ActionList legal_;
};

}  // namespace ctp::pomdp
