#pragma once
/// Giving back the part of an ABT tree (abt_tree.h) that the root can no longer reach after a
/// real step (AbtParams::prune, PruneMode): all at once by a compaction (compact_tree), or a
/// bounded share per step (reclaim_unreachable): the unreachable nodes go to free lists that the
/// search reuses, and the oldest live histories are moved so that the entry chunks they leave can
/// be freed.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <utility>

#include "ctp/pomdp/abt_tree.h"
#include "ctp/pomdp/model.h"
#include "ctp/pomdp/search_types.h"

namespace ctp::pomdp {

/// PruneMode::kIncremental: a full compaction renumbers the entries once their index passes
/// this (2^31; they are 32-bit); the least work per step (nodes walked, entries moved).
inline constexpr std::size_t kAbtIndexLimit = std::size_t{1} << 31U;
inline constexpr std::size_t kAbtMinNodeWalk = 4096;
inline constexpr std::size_t kAbtMinEntryMove = 65536;

namespace abt_prune_detail {

template <class V>
void shrink_if_oversized(V& v) {
  if (v.capacity() > 2 * std::max<std::size_t>(v.size(), 4096)) {
    if constexpr (requires { v.shrink_to(std::size_t{0}); }) {
      v.shrink_to(v.size() + v.size() / 2);
    } else {
      V t;
      t.reserve(v.size() + v.size() / 2);
      t.assign(v.begin(), v.end());
      v.swap(t);
    }
  }
}

/// Copies the nodes, action statistics and edges the root reaches, breadth-first, into the spare
/// arenas (which keep their capacity from step to step), and maps the old indices to the new ones
/// (node_map, edge_map). Whatever the free lists hold, and the unreachable nodes not yet freed, is
/// simply not copied.
template <Model M>
void rebuild_reachable_nodes(AbtTree<M>& t) {
  using Tree = AbtTree<M>;
  constexpr std::uint32_t kNone = Tree::kNone;
  t.clear_free_lists();
  auto& nn = t.spare_nodes;
  auto& na = t.spare_actions;
  auto& ne = t.spare_edges;
  auto& nids = t.spare_action_ids;
  nn.clear();
  na.clear();
  nids.clear();
  ne.clear();
  t.node_map.assign(t.nodes.size(), kNone);
  t.edge_map.assign(t.edges.size(), kNone);
  t.order.clear();
  t.order.push_back(t.root);
  t.node_map[t.root] = 0;
  nn.push_back(t.nodes[t.root]);
  if constexpr (HasNodeData<M>) {
    t.spare_data.clear();
    t.spare_data.push_back(t.data[t.root]);
  }
  for (std::size_t q = 0; q < t.order.size(); ++q) {
    const typename Tree::Node& od = t.nodes[t.order[q]];
    if (od.first_action == kNone) continue;
    nn[q].first_action = static_cast<std::uint32_t>(na.size());
    for (std::uint32_t k = 0; k < od.num_actions; ++k) {
      typename Tree::ActionStat as = t.actions[od.first_action + k];
      std::uint32_t prev = kNone;
      const std::uint32_t old_first = as.first_edge;
      as.first_edge = kNone;
      const auto ai = static_cast<std::uint32_t>(na.size());
      na.push_back(as);
      nids.push_back(t.action_ids[od.first_action + k]);
      for (std::uint32_t e = old_first; e != kNone; e = t.edges[e].next) {
        const auto nei = static_cast<std::uint32_t>(ne.size());
        t.edge_map[e] = nei;
        const std::uint32_t oc = t.edges[e].child;
        const auto nc = static_cast<std::uint32_t>(nn.size());
        t.node_map[oc] = nc;
        t.order.push_back(oc);
        nn.push_back(t.nodes[oc]);
        if constexpr (HasNodeData<M>) t.spare_data.push_back(t.data[oc]);
        ne.push_back(typename Tree::Edge{t.edges[e].key, nc, kNone, t.edges[e].count});
        if (prev == kNone) {
          na[ai].first_edge = nei;
        } else {
          ne[prev].next = nei;
        }
        prev = nei;
      }
    }
  }
}

/// Moves the root's histories (from their root entry on) to the front of the entry arena, in
/// place, their node and edge indices mapped by node_map and edge_map.
template <Model M>
void compact_root_entries(AbtTree<M>& t) {
  constexpr std::uint32_t kNone = AbtTree<M>::kNone;
  // Histories are disjoint runs of entries: in increasing order of their root entry, each kept
  // suffix moves down (never up), so the compaction can be done in place.
  t.sort_runs();
  // Renumber past the chunks given back (PruneMode::kIncremental), so the compaction writes from 0.
  const auto shift = static_cast<std::uint32_t>(t.entries.front());
  t.entries.drop_front();
  for (auto& run : t.root_entries) run = {run.first - shift, run.last - shift};
  std::size_t write = 0;
  for (auto& run : t.root_entries) {
    const auto nf = static_cast<std::uint32_t>(write);
    for (std::uint32_t j = run.first; j <= run.last; ++j) {
      typename AbtTree<M>::Entry e = t.entries[j];
      e.node = e.node == kNone ? kNone : t.node_map[e.node];
      e.edge = e.edge == kNone ? kNone : t.edge_map[e.edge];
      t.entries[write++] = std::move(e);
    }
    run = {nf, static_cast<std::uint32_t>(write - 1)};
  }
  t.entries.resize(write);
  t.last_pruned_size = write;
  t.entries_at_update = write;
}

/// Makes the rebuilt arenas the tree's (the root is node 0 there) and bounds the memory held to a
/// few times what is in use.
template <Model M>
void adopt_rebuilt_nodes(AbtTree<M>& t) {
  t.nodes.swap(t.spare_nodes);
  t.data.swap(t.spare_data);
  t.actions.swap(t.spare_actions);
  t.action_ids.swap(t.spare_action_ids);
  t.edges.swap(t.spare_edges);
  t.root = 0;
  shrink_if_oversized(t.entries);
  shrink_if_oversized(t.nodes);
  shrink_if_oversized(t.data);
  shrink_if_oversized(t.actions);
  shrink_if_oversized(t.action_ids);
  shrink_if_oversized(t.edges);
  shrink_if_oversized(t.root_entries);
  for (auto* v : {&t.node_map, &t.edge_map, &t.order}) {
    v->clear();
    v->shrink_to_fit();
  }
  if (t.spare_nodes.capacity() > 2 * std::max<std::size_t>(t.nodes.size(), 4096)) {
    t.spare_nodes = {};
    t.spare_data = {};
    t.spare_actions = {};
    t.spare_action_ids = {};
    t.spare_edges = {};
  }
}

/// Frees the old root (its child `new_root` aside) and, at most twice as many as the last search
/// made (at least kAbtMinNodeWalk), of the unreachable nodes waiting on the garbage list; those
/// not freed wait for the next step, so the backlog shrinks whenever the tree stops growing.
/// Returns the number of nodes freed.
template <Model M>
std::size_t free_unreachable_nodes(AbtTree<M>& t, std::uint32_t old_root, std::uint32_t new_root) {
  t.free_node(old_root, new_root);
  const std::size_t walk = std::max<std::size_t>(kAbtMinNodeWalk, 2 * t.nodes_made);
  std::size_t i = 0;
  for (; i < walk && !t.garbage.empty(); ++i) {
    const std::uint32_t id = t.garbage.back();
    t.garbage.pop_back();
    t.free_node(id, AbtTree<M>::kNone);
  }
  return i + 1;
}

/// While the root's runs span more than twice the entries they hold, moves the oldest runs to the
/// end of the arena (at most as many entries as were stored since the last step, at least
/// kAbtMinEntryMove, give or take the last run), keeping the runs in storage order. Returns the
/// number of entries moved.
template <Model M>
std::size_t move_oldest_runs(AbtTree<M>& t) {
  const std::size_t end = t.entries.size();
  const std::size_t base = t.root_entries.empty() ? end : t.root_entries[0].first;
  if (end - base <= 2 * t.live_entries + decltype(t.entries)::kPerChunk) return 0;
  const std::size_t stored = end > t.entries_at_update ? end - t.entries_at_update : 0;
  const std::size_t quota = std::max<std::size_t>(kAbtMinEntryMove, stored);
  std::size_t moved = 0;
  std::size_t k = 0;
  const std::size_t n = t.root_entries.size();
  for (; k < n && moved < quota; ++k) {
    auto& run = t.root_entries[k];
    const auto nf = static_cast<std::uint32_t>(t.entries.size());
    for (std::uint32_t j = run.first; j <= run.last; ++j) t.entries.push_back(t.entries[j]);
    moved += run.last - run.first + 1;
    run = {nf, static_cast<std::uint32_t>(t.entries.size() - 1)};
  }
  std::rotate(t.root_entries.begin(), t.root_entries.begin() + static_cast<std::ptrdiff_t>(k), t.root_entries.end());
  return moved;
}

}  // namespace abt_prune_detail

/// Drops everything the root does not reach (histories are cut at the root entry) and compacts
/// the arenas; the root becomes node 0. Statistics below the root are unchanged.
template <Model M>
void compact_tree(AbtTree<M>& t) {
  abt_prune_detail::rebuild_reachable_nodes(t);
  abt_prune_detail::compact_root_entries(t);
  abt_prune_detail::adopt_rebuilt_nodes(t);
}

/// PruneMode::kIncremental, after the root moved from `old_root` to `new_root`: a bounded share
/// of the work each step, so that no step pays for a pass over the whole tree. Every node but the
/// new root's subtree is unreachable; everything below the first run of the root is dead, and the
/// chunks below it are given back. Records what it did in `us`.
template <Model M>
void reclaim_unreachable(AbtTree<M>& t, std::uint32_t old_root, std::uint32_t new_root, UpdateStats& us) {
  us.freed_nodes = abt_prune_detail::free_unreachable_nodes(t, old_root, new_root);
  us.moved_entries = abt_prune_detail::move_oldest_runs(t);
  const std::size_t front = t.entries.front();
  t.entries.release_before(t.root_entries.empty() ? t.entries.size() : t.root_entries[0].first);
  us.released_entries = t.entries.front() - front;
}

/// Entries below the root, from the node statistics (terminal ends not counted).
template <Model M>
[[nodiscard]] std::size_t reachable_entries_estimate(AbtTree<M>& t) {
  constexpr std::uint32_t kNone = AbtTree<M>::kNone;
  std::size_t n = 0;
  t.order.clear();
  t.order.push_back(t.root);
  for (std::size_t q = 0; q < t.order.size(); ++q) {
    const auto& nd = t.nodes[t.order[q]];
    n += nd.visits + nd.leaf_count;
    if (nd.first_action == kNone) continue;
    for (std::uint32_t k = 0; k < nd.num_actions; ++k) {
      for (std::uint32_t e = t.actions[nd.first_action + k].first_edge; e != kNone; e = t.edges[e].next) {
        t.order.push_back(t.edges[e].child);
      }
    }
  }
  return n;
}

}  // namespace ctp::pomdp
