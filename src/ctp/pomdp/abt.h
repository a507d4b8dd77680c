#pragma once
/// ABT, the Adaptive Belief Tree (Kurniawati & Yadav, ISRR 2013), over any `Model` (model.h).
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
/// the parent's total is re-credited by gamma * count(edge) * dV, up the history.
///
/// Search. Sample a start state from the root's particles (the initial belief before the first
/// real step), descend with UCB1 (untried actions first, in random order), extend one new step
/// past the tree, evaluate the new leaf (heuristic or unstored rollout), back the values up.
///
/// Between real steps the tree is kept: the matching child becomes the root, its particles are
/// replenished (model generator, else bounded rejection sampling), and the unreachable rest is
/// reclaimed (AbtParams::prune: by default a bounded share per step into free lists, and the
/// oldest live histories moved so that the entry chunks they leave can be freed; or compacted
/// all at once). `repair` revises only the histories whose states a model change affects.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "ctp/common/error.h"
#include "ctp/pomdp/arena_allocator.h"
#include "ctp/pomdp/belief_update.h"
#include "ctp/pomdp/model.h"
#include "ctp/pomdp/rng.h"
#include "ctp/pomdp/search_types.h"

namespace ctp::pomdp {

/// What a call to Abt::repair did.
struct RepairStats {
  std::uint64_t histories_checked = 0;    ///< histories below the root examined
  std::uint64_t histories_affected = 0;   ///< histories with at least one flagged state
  std::uint64_t histories_truncated = 0;  ///< histories whose branch or next state changed (tail re-simulated)
  std::uint64_t entries_revised = 0;      ///< entries whose reward, leaf value or branch was recomputed
};

template <Model M>
class Abt {
 public:
  using State = typename M::State;
  using Observation = typename M::Observation;
  using NodeData = typename NodeDataOf<M>::type;

  static constexpr std::uint32_t kNone = 0xffffffffU;
  static constexpr std::uint16_t kNoSlot = 0xffffU;
  /// PruneMode::kIncremental: a full compaction renumbers the entries once their index passes
  /// this (2^31; they are 32-bit); the least work per step (nodes walked, entries moved).
  static constexpr std::size_t kIndexLimit = std::size_t{1} << 31U;
  static constexpr std::size_t kMinNodeWalk = 4096;
  static constexpr std::size_t kMinEntryMove = 65536;

  /// One step of a stored history.
  struct Entry {
    double value;         ///< reward of the step; for the last entry, its leaf value
    std::uint32_t node;   ///< belief node holding `state` (kNone for a terminal end)
    std::uint32_t edge;   ///< observation edge taken (kNone: last entry, or next state terminal)
    std::uint16_t slot;   ///< index of the action among the node's legal actions (kNoSlot: last)
    std::uint8_t flags;   ///< kLast, kDead, kParticle, kTerminalEnd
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

  /// Per-node statistics as seen by tests and tools (see snapshot()).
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

  /// `model` must outlive the solver; a model change is made on it by the caller, then `repair`.
  Abt(const M& model, AbtParams params, std::uint64_t seed)
      : model_(&model), params_(params), rng_(seed), start_rng_(start_stream_seed(seed)) {
    params_.validate();
    const double g = model.discount();
    if (!(g > 0.0 && g <= 1.0)) throw InvalidInputError("model.discount() must be in (0, 1], got " + std::to_string(g));
    gamma_ = g;
    reset();
  }

  /// Reserves arena space for `history_steps` stored entries (and proportionally for nodes), so
  /// that searches with a deadline do not pay for reallocations.
  void reserve(std::size_t history_steps) {
    entries_.reserve(history_steps);
    nodes_.reserve(history_steps / 4);
    if constexpr (HasNodeData<M>) data_.reserve(history_steps / 4);
    actions_.reserve(history_steps / 2);
    edges_.reserve(history_steps / 4);
  }

  /// Forgets everything: the root is the initial belief again. The generator is not reseeded.
  void reset() {
    entries_.clear();
    nodes_.clear();
    actions_.clear();
    action_ids_.clear();
    edges_.clear();
    root_entries_.clear();
    data_.clear();
    clear_free_lists();
    nodes_.push_back(Node{});
    if constexpr (HasNodeData<M>) data_.push_back(model_->root_data());
    last_pruned_size_ = 0;
    live_entries_ = 0;
    nodes_made_ = 0;
    entries_at_update_ = 0;
    root_ = 0;
    root_initial_ = true;
  }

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
    const auto particles = static_cast<std::uint32_t>(root_initial_ ? 0 : root_entries_.size());
    if (!root_initial_ && particles == 0) {
      d.status = SearchStatus::kNoParticles;
      fill_stats(d.stats, 0, clock.elapsed_ms());
      return d;
    }
    {
      const State probe = root_initial_ ? model_->sample_initial(rng_) : entries_[root_entries_.front().first].state;
      if (!expand(root_, probe)) {
        d.status = SearchStatus::kNoLegalActions;
        fill_stats(d.stats, 0, clock.elapsed_ms());
        return d;
      }
    }
    max_depth_seen_ = 0;
    std::uint64_t it = 0;
    if (root_initial_) {
      while ((budget.iterations == 0 || it < budget.iterations) && !clock.expired()) {
        const auto first = static_cast<std::uint32_t>(entries_.size());
        simulate_from(model_->sample_initial(rng_), root_, 0);
        add_run(first);
        ++it;
      }
    } else {
      // The start particles are drawn from a stream of their own, two iterations ahead, so that
      // the root entry a start is read from (far from the others in the arena: a cache miss) is
      // already in the cache when its iteration begins: its place in root_entries_ is prefetched
      // two iterations ahead, the entry itself one iteration ahead.
      std::uint32_t cur = start_rng_.below(particles);
      std::uint32_t nxt = start_rng_.below(particles);
      prefetch_entry(root_entries_[cur].first);
#if defined(__GNUC__)
      __builtin_prefetch(&root_entries_[nxt]);
#endif
      while ((budget.iterations == 0 || it < budget.iterations) && !clock.expired()) {
        const std::uint32_t start = root_entries_[cur].first;
        const std::uint32_t after = start_rng_.below(particles);
#if defined(__GNUC__)
        __builtin_prefetch(&root_entries_[after]);
#endif
        prefetch_entry(root_entries_[nxt].first);
        const auto first = static_cast<std::uint32_t>(entries_.size());
        simulate_from(entries_[start].state, root_, 0);
        add_run(first);
        ++it;
        cur = nxt;
        nxt = after;
      }
    }
    d.action = recommend();
    fill_stats(d.stats, it, clock.elapsed_ms());
    return d;
  }

  /// Moves the root after the real action `a` and observation `obs`: the matching child (with its
  /// statistics) becomes the root, its particles are replenished up to min_particles, and the
  /// unreachable rest of the tree is reclaimed as params.prune says (PruneMode).
  UpdateStats update(Action a, const Observation& obs) {
    Deadline clock(0.0);
    UpdateStats us;
    const std::uint64_t key = model_->obs_key(obs);
    std::uint32_t edge = kNone;
    std::uint32_t child = kNone;
    const Node& r = nodes_[root_];
    if (r.first_action != kNone) {
      for (std::uint32_t k = 0; k < r.num_actions; ++k) {
        if (action_ids_[r.first_action + k] != a) continue;
        for (std::uint32_t e = actions_[r.first_action + k].first_edge; e != kNone; e = edges_[e].next) {
          if (edges_[e].key == key) {
            edge = e;
            child = edges_[e].child;
            break;
          }
        }
        break;
      }
    }
    scratch_index_.clear();
    std::size_t kept_entries = 0;
    if (edge != kNone) {
      for_each_root_entry([&](const Run& run) {
        const Entry& e = entries_[run.first];
        if ((e.flags & (kLast | kDead)) == 0 && e.edge == edge) {
          scratch_index_.push_back(Run{run.first + 1, run.last});
          kept_entries += run.last - run.first;
        }
      });
    }
    const std::uint32_t old_root = root_;
    // The parent belief is needed only if the child's particles must be replenished.
    parent_states_.clear();
    if (scratch_index_.size() < params_.min_particles) {
      if (root_initial_) {
        for (std::uint32_t i = 0; i < params_.min_particles; ++i) parent_states_.push_back(model_->sample_initial(rng_));
      } else {
        for_each_root_entry([&](const Run& run) { parent_states_.push_back(entries_[run.first].state); });
      }
    }
    if (child == kNone) {
      child = new_node(root_, a, obs);
    } else {
      us.reused_child = true;
    }
    root_ = child;
    root_initial_ = false;
    root_entries_.swap(scratch_index_);
    live_entries_ = kept_entries;
    if (root_entries_.size() < params_.min_particles) {
      scratch_states_.clear();
      const std::size_t need = params_.min_particles - root_entries_.size();
      replenish_particles(*model_, std::span<const State>(parent_states_), a, obs, need,
                          params_.max_replenish_attempts, rng_, scratch_states_);
      for (auto& s : scratch_states_) {
        const auto idx = static_cast<std::uint32_t>(entries_.size());
        root_entries_.push_back(Run{idx, idx});
        entries_.push_back(Entry{0.0, root_, kNone, kNoSlot, static_cast<std::uint8_t>(kLast | kParticle), s});
        ++live_entries_;
      }
      us.added_particles = scratch_states_.size();
    }
    bool evicted = false;
    if (params_.max_root_histories > 0 && root_entries_.size() > params_.max_root_histories) {
      // Drop the histories stored longest ago (lowest entries; a move by reclaim() stores one
      // anew): remove them from the statistics first.
      sort_runs();
      const std::size_t drop = root_entries_.size() - params_.max_root_histories;
      for (std::size_t i = 0; i < drop; ++i) {
        const Run& run = root_entries_[i];
        if ((entries_[run.first].flags & kParticle) == 0) backup(run.first, run.last, -1);
        live_entries_ -= run.last - run.first + 1;
      }
      root_entries_.erase(root_entries_.begin(), root_entries_.begin() + static_cast<std::ptrdiff_t>(drop));
      evicted = true;
    }
    us.particles = root_entries_.size();
    if (root_entries_.empty()) {
      us.status = BeliefStatus::kDepleted;
    } else if (root_entries_.size() < params_.min_particles) {
      us.status = BeliefStatus::kLowParticles;
    } else {
      us.status = us.added_particles > 0 ? BeliefStatus::kReplenished : BeliefStatus::kOk;
    }
    switch (params_.prune) {
      case PruneMode::kIncremental:
        if (entries_.size() > kIndexLimit) {
          prune();  // indices near their 32-bit limit: renumber
        } else {
          reclaim(old_root, child, us);  // evicted histories are dead entries like any other
        }
        break;
      case PruneMode::kEveryStep:
        prune();
        break;
      case PruneMode::kAmortised:
        if (evicted) {
          prune();
        } else if (entries_.size() >= 2 * std::max<std::size_t>(last_pruned_size_, 1024)) {
          // Compact only if a good part of the arena has become unreachable.
          if (reachable_entries_estimate() < entries_.size() - entries_.size() / 4) {
            prune();
          } else {
            last_pruned_size_ = entries_.size();
          }
        }
        break;
      case PruneMode::kNever:
        break;
    }
    nodes_made_ = 0;
    entries_at_update_ = entries_.size();
    us.time_ms = clock.elapsed_ms();
    return us;
  }

  /// Revises the stored histories after a change of the model (already made by the caller on the
  /// model object). `affected(state) -> ChangeMask` says what the change touches at a state; a
  /// transition s -> s' is revised if s or s' is flagged. Flagged rewards and leaf values are
  /// recomputed; a flagged transition is resampled and, if the next state changes, the history
  /// is cut there and re-simulated; a flagged observation is recomputed and the history moves to
  /// another branch only if the observation key changed. Statistics are removed before and added
  /// back after each revision, so they equal those of the revised histories.
  template <class F>
    requires HasSplitStep<M>
  RepairStats repair(F&& affected) {
    RepairStats rs;
    bool moved = false;
    for (std::size_t r = 0; r < root_entries_.size(); ++r) {
      const std::uint32_t first = root_entries_[r].first;
      if ((entries_[first].flags & kParticle) != 0) continue;
      ++rs.histories_checked;
      const std::uint32_t last = root_entries_[r].last;
      masks_.clear();
      ChangeMask any = kChangeNone;
      for (std::uint32_t j = first; j <= last; ++j) {
        const ChangeMask m = affected(static_cast<const State&>(entries_[j].state));
        masks_.push_back(m);
        any |= m;
      }
      if (any == kChangeNone) continue;
      ++rs.histories_affected;
      backup(first, last, -1);
      std::uint32_t cut = kNone;
      State cut_next{};
      bool cut_terminal = false;
      bool cut_key_known = false;
      std::optional<Observation> cut_obs_value;
      std::uint64_t cut_key = 0;
      for (std::uint32_t j = first; j <= last; ++j) {
        const std::uint32_t k = j - first;
        Entry& e = entries_[j];
        if ((e.flags & kLast) != 0) {
          if ((e.flags & kTerminalEnd) == 0 && masks_[k] != kChangeNone) {
            e.value = evaluate_leaf(e.state, e.node, k);
            ++rs.entries_revised;
          }
          break;
        }
        const ChangeMask m = masks_[k] | masks_[k + 1];
        if (m == kChangeNone) continue;
        const Action a = action_of(e);
        const Entry& nx = entries_[j + 1];
        const bool next_terminal = (nx.flags & kTerminalEnd) != 0;
        if ((m & kChangeTransition) != 0) {
          State s2 = model_->next_state(e.state, a, rng_);
          const bool t2 = model_->is_terminal(s2);
          if (!(s2 == nx.state) || t2 != next_terminal) {
            cut = j;
            cut_next = std::move(s2);
            cut_terminal = t2;
            break;
          }
        }
        if ((m & (kChangeObservation | kChangeTransition)) != 0 && !next_terminal) {
          Observation o2 = model_->observation(e.state, a, nx.state, rng_);
          const std::uint64_t k2 = model_->obs_key(o2);
          // The history leaves its branch only if the key differs; an unchanged key keeps it.
          if (k2 != edges_[e.edge].key) {
            cut = j;
            cut_next = nx.state;
            cut_terminal = false;
            cut_key_known = true;
            cut_key = k2;
            cut_obs_value = std::move(o2);
            break;
          }
        }
        if ((m & (kChangeReward | kChangeTransition | kChangeObservation)) != 0) {
          e.value = model_->reward(e.state, a, nx.state);
          ++rs.entries_revised;
        }
      }
      if (cut == kNone) {
        backup(first, last, +1);
        continue;
      }
      ++rs.histories_truncated;
      ++rs.entries_revised;
      const auto new_first = static_cast<std::uint32_t>(entries_.size());
      for (std::uint32_t j = first; j <= cut; ++j) {
        const Entry copy = entries_[j];
        entries_.push_back(copy);
      }
      for (std::uint32_t j = first; j <= last; ++j) entries_[j].flags = static_cast<std::uint8_t>(entries_[j].flags | kDead);
      const auto ci = static_cast<std::uint32_t>(entries_.size() - 1);
      const Action a = action_of(entries_[ci]);
      entries_[ci].value = model_->reward(entries_[ci].state, a, cut_next);
      entries_[ci].flags = 0;
      const std::uint32_t depth = cut - first + 1;
      if (cut_terminal) {
        entries_[ci].edge = kNone;
        push_terminal(cut_next);
      } else {
        const Observation cut_obs = cut_obs_value ? *cut_obs_value : model_->observation(entries_[ci].state, a, cut_next, rng_);
        if (!cut_key_known) cut_key = model_->obs_key(cut_obs);
        const auto [e2, created] = child_edge(entries_[ci].node, entries_[ci].slot, cut_key, cut_obs);
        entries_[ci].edge = e2;
        const std::uint32_t c = edges_[e2].child;
        if (created) {
          const double v = evaluate_leaf(cut_next, c, depth);
          push_last(cut_next, c, v);
        } else {
          simulate_from(cut_next, c, depth);
        }
      }
      const auto new_last = static_cast<std::uint32_t>(entries_.size() - 1);
      backup(new_first, new_last, +1);
      live_entries_ = live_entries_ - (last - first + 1) + (new_last - new_first + 1);
      root_entries_[r] = Run{new_first, new_last};
      moved = true;
    }
    if (moved) sort_runs();  // the reclaimer relies on the runs being in storage order
    return rs;
  }

  /// Adds one history given by its states and actions (states.size() == actions.size() + 1),
  /// computing rewards, observations and the leaf value with the model's split step. Used to
  /// build a tree "from scratch" from known histories (e.g. to check a repair).
  /// Throws InvalidInputError if an action is not legal at its node.
  void insert_history(std::span<const State> states, std::span<const Action> actions)
    requires HasSplitStep<M>
  {
    if (states.size() != actions.size() + 1) throw InvalidInputError("insert_history: need one more state than actions");
    const auto first = static_cast<std::uint32_t>(entries_.size());
    std::uint32_t node = root_;
    for (std::size_t j = 0; j < actions.size(); ++j) {
      const State& s = states[j];
      if (!expand(node, s)) throw InvalidInputError("insert_history: no legal action at depth " + std::to_string(j));
      const std::uint16_t slot = slot_of(node, actions[j]);
      if (slot == kNoSlot) throw InvalidInputError("insert_history: action not legal at depth " + std::to_string(j));
      const State& next = states[j + 1];
      const double r = model_->reward(s, actions[j], next);
      if (model_->is_terminal(next)) {
        push_step(s, node, slot, kNone, r);
        push_terminal(next);
        add_run(first);
        return;
      }
      const Observation o = model_->observation(s, actions[j], next, rng_);
      const auto [e, created] = child_edge(node, slot, model_->obs_key(o), o);
      (void)created;
      push_step(s, node, slot, e, r);
      node = edges_[e].child;
    }
    push_last(states.back(), node, evaluate_leaf(states.back(), node, static_cast<std::uint32_t>(actions.size())));
    add_run(first);
  }

  /// Calls f(states, actions, ends_terminal) for every history below the root (particle-only
  /// histories excluded), from the root entry to its end, in storage order.
  template <class F>
  void for_each_history(F&& f) const {
    std::vector<State> states;
    std::vector<Action> acts;
    for (const Run& run : root_entries_) {
      const std::uint32_t first = run.first;
      if ((entries_[first].flags & kParticle) != 0) continue;
      states.clear();
      acts.clear();
      bool terminal = false;
      for (std::uint32_t j = first;; ++j) {
        const Entry& e = entries_[j];
        states.push_back(e.state);
        if ((e.flags & kLast) != 0) {
          terminal = (e.flags & kTerminalEnd) != 0;
          break;
        }
        acts.push_back(action_of(e));
      }
      f(std::as_const(states), std::as_const(acts), terminal);
    }
  }

  /// Statistics of every node below the root with at least one history, keyed by path.
  [[nodiscard]] std::map<Path, NodeSummary> snapshot() const {
    std::map<Path, NodeSummary> out;
    std::vector<std::pair<std::uint32_t, Path>> stack;
    stack.emplace_back(root_, Path{});
    while (!stack.empty()) {
      auto [id, path] = std::move(stack.back());
      stack.pop_back();
      const Node& nd = nodes_[id];
      if (nd.visits == 0 && nd.leaf_count == 0 && id != root_) continue;
      NodeSummary sum;
      sum.visits = nd.visits;
      sum.leaf_count = nd.leaf_count;
      sum.leaf_sum = nd.leaf_sum;
      sum.value = nd.value;
      if (nd.first_action != kNone) {
        for (std::uint32_t k = 0; k < nd.num_actions; ++k) {
          const ActionStat& as = actions_[nd.first_action + k];
          if (as.n > 0) sum.actions.push_back(ActionSummary{action_ids_[nd.first_action + k], as.n, as.total});
          for (std::uint32_t e = as.first_edge; e != kNone; e = edges_[e].next) {
            Path p = path;
            p.emplace_back(action_ids_[nd.first_action + k], edges_[e].key);
            stack.emplace_back(edges_[e].child, std::move(p));
          }
        }
      }
      out.emplace(std::move(path), std::move(sum));
    }
    return out;
  }

  /// Number of particles (history entries) of the current root belief (0 before the first step,
  /// when the root samples the model's initial belief directly).
  [[nodiscard]] std::size_t root_particle_count() const { return root_initial_ ? 0 : root_entries_.size(); }
  /// The states of the root belief's particles.
  [[nodiscard]] std::vector<State> root_particles() const {
    std::vector<State> out;
    for (const Run& run : root_entries_) out.push_back(entries_[run.first].state);
    return out;
  }
  [[nodiscard]] double root_value() const { return nodes_[root_].value; }
  /// The model's data of the root node (models with node data only).
  [[nodiscard]] const NodeData& root_node_data() const
    requires HasNodeData<M>
  {
    return data_[root_];
  }
  /// History entries held in memory (from the first chunk not yet given back).
  [[nodiscard]] std::size_t stored_entries() const { return entries_.size() - entries_.front(); }
  /// Entries the root reaches (its histories from the root entry on, replenished particles included).
  [[nodiscard]] std::size_t live_entries() const { return live_entries_; }
  /// Belief nodes held (not on the free list; unreachable ones still waiting to be freed count).
  [[nodiscard]] std::size_t node_count() const { return nodes_.size() - free_nodes_.size(); }
  /// Bytes held by the arenas (capacities, not sizes).
  [[nodiscard]] std::uint64_t memory_bytes() const {
    return entries_.held_capacity() * sizeof(Entry) + nodes_.capacity() * sizeof(Node) +
           actions_.capacity() * sizeof(ActionStat) + edges_.capacity() * sizeof(Edge) +
           (action_ids_.capacity() + spare_action_ids_.capacity()) * sizeof(std::uint16_t) +
           (root_entries_.capacity() + scratch_index_.capacity()) * sizeof(Run) +
           (free_nodes_.capacity() + free_edges_.capacity() + garbage_.capacity()) * sizeof(std::uint32_t) +
           free_blocks_bytes() +
           (parent_states_.capacity() + scratch_states_.capacity()) * sizeof(State) +
           masks_.capacity() * sizeof(ChangeMask) + spare_nodes_.capacity() * sizeof(Node) +
           spare_actions_.capacity() * sizeof(ActionStat) + spare_edges_.capacity() * sizeof(Edge) +
           (data_.capacity() + spare_data_.capacity()) * sizeof(NodeData) +
           (node_map_.capacity() + edge_map_.capacity() + order_.capacity()) * sizeof(std::uint32_t);
  }
  [[nodiscard]] const AbtParams& params() const { return params_; }

  /// Drops everything not reachable from the root (histories are cut at the root entry) and
  /// compacts the arenas. Statistics below the root are unchanged.
  void prune() {
    // Nodes, action statistics and edges are rebuilt breadth-first into the spare arenas (which
    // keep their capacity from step to step); entries are compacted in place. Whatever the free
    // lists hold, and the unreachable nodes not yet freed, is simply not copied.
    clear_free_lists();
    Arena<Node>& nn = spare_nodes_;
    Arena<ActionStat>& na = spare_actions_;
    Arena<Edge>& ne = spare_edges_;
    Arena<std::uint16_t>& nids = spare_action_ids_;
    nn.clear();
    na.clear();
    nids.clear();
    ne.clear();
    node_map_.assign(nodes_.size(), kNone);
    edge_map_.assign(edges_.size(), kNone);
    order_.clear();
    order_.push_back(root_);
    node_map_[root_] = 0;
    nn.push_back(nodes_[root_]);
    if constexpr (HasNodeData<M>) {
      spare_data_.clear();
      spare_data_.push_back(data_[root_]);
    }
    for (std::size_t q = 0; q < order_.size(); ++q) {
      const Node& od = nodes_[order_[q]];
      if (od.first_action == kNone) continue;
      nn[q].first_action = static_cast<std::uint32_t>(na.size());
      for (std::uint32_t k = 0; k < od.num_actions; ++k) {
        ActionStat as = actions_[od.first_action + k];
        std::uint32_t prev = kNone;
        const std::uint32_t old_first = as.first_edge;
        as.first_edge = kNone;
        const auto ai = static_cast<std::uint32_t>(na.size());
        na.push_back(as);
        nids.push_back(action_ids_[od.first_action + k]);
        for (std::uint32_t e = old_first; e != kNone; e = edges_[e].next) {
          const auto nei = static_cast<std::uint32_t>(ne.size());
          edge_map_[e] = nei;
          const std::uint32_t oc = edges_[e].child;
          const auto nc = static_cast<std::uint32_t>(nn.size());
          node_map_[oc] = nc;
          order_.push_back(oc);
          nn.push_back(nodes_[oc]);
          if constexpr (HasNodeData<M>) spare_data_.push_back(data_[oc]);
          ne.push_back(Edge{edges_[e].key, nc, kNone, edges_[e].count});
          if (prev == kNone) {
            na[ai].first_edge = nei;
          } else {
            ne[prev].next = nei;
          }
          prev = nei;
        }
      }
    }
    // Histories are disjoint runs of entries: in increasing order of their root entry, each kept
    // suffix moves down (never up), so the compaction can be done in place.
    sort_runs();
    // Renumber past the chunks given back (PruneMode::kIncremental), so the compaction writes from 0.
    const auto shift = static_cast<std::uint32_t>(entries_.front());
    entries_.drop_front();
    for (Run& run : root_entries_) run = Run{run.first - shift, run.last - shift};
    std::size_t write = 0;
    for (Run& run : root_entries_) {
      const auto nf = static_cast<std::uint32_t>(write);
      for (std::uint32_t j = run.first; j <= run.last; ++j) {
        Entry e = entries_[j];
        e.node = e.node == kNone ? kNone : node_map_[e.node];
        e.edge = e.edge == kNone ? kNone : edge_map_[e.edge];
        entries_[write++] = std::move(e);
      }
      run = Run{nf, static_cast<std::uint32_t>(write - 1)};
    }
    entries_.resize(write);
    last_pruned_size_ = write;
    entries_at_update_ = write;
    nodes_.swap(nn);
    data_.swap(spare_data_);
    actions_.swap(na);
    action_ids_.swap(nids);
    edges_.swap(ne);
    root_ = 0;
    // Bound the memory held to a few times what is in use.
    shrink_if_oversized(entries_);
    shrink_if_oversized(nodes_);
    shrink_if_oversized(data_);
    shrink_if_oversized(actions_);
    shrink_if_oversized(action_ids_);
    shrink_if_oversized(edges_);
    shrink_if_oversized(root_entries_);
    for (auto* v : {&node_map_, &edge_map_, &order_}) {
      v->clear();
      v->shrink_to_fit();
    }
    if (spare_nodes_.capacity() > 2 * std::max<std::size_t>(nodes_.size(), 4096)) {
      spare_nodes_ = {};
      spare_data_ = {};
      spare_actions_ = {};
      spare_action_ids_ = {};
      spare_edges_ = {};
    }
  }

 private:
  /// The start-particle stream's seed: another SplitMix64 expansion of the solver's seed.
  static constexpr std::uint64_t start_stream_seed(std::uint64_t seed) noexcept {
    std::uint64_t x = seed ^ 0xa0761d6478bd642fULL;
    return splitmix64(x);
  }
  struct Node {
    double value = 0.0;
    double leaf_sum = 0.0;
    std::uint32_t leaf_count = 0;
    std::uint32_t visits = 0;
    std::uint32_t first_action = kNone;
    std::uint32_t num_actions = 0;
  };
  struct ActionStat {  // 16 bytes; the action id is in the parallel arena action_ids_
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

  /// Calls f(run) for every history at the root, in order. Their root entries are far apart in
  /// the arena: with millions of histories (Tag keeps almost all) the scan is a string of cache
  /// misses, so the entries a few places ahead are prefetched.
  template <class F>
  void for_each_root_entry(F&& f) const {
    constexpr std::size_t kAhead = 16;
    const std::size_t n = root_entries_.size();
    for (std::size_t i = 0; i < n; ++i) {
#if defined(__GNUC__)
      if (i + kAhead < n) __builtin_prefetch(&entries_[root_entries_[i + kAhead].first]);
#endif
      f(root_entries_[i]);
    }
  }

  void sort_runs() {
    std::sort(root_entries_.begin(), root_entries_.end(), [](const Run& a, const Run& b) { return a.first < b.first; });
  }

  /// Records the history stored from `first` to the last entry and backs it up.
  void add_run(std::uint32_t first) {
    const auto last = static_cast<std::uint32_t>(entries_.size() - 1);
    root_entries_.push_back(Run{first, last});
    live_entries_ += last - first + 1;
    backup(first, last, +1);
  }

  void clear_free_lists() {
    free_nodes_.clear();
    free_edges_.clear();
    garbage_.clear();
    for (auto& b : free_blocks_) b.clear();
  }
  [[nodiscard]] std::uint64_t free_blocks_bytes() const {
    std::uint64_t n = 0;
    for (const auto& b : free_blocks_) n += b.capacity() * sizeof(std::uint32_t);
    return n;
  }

  /// Puts `id`'s node, action block and edges on the free lists and its children other than
  /// `keep` on the list of unreachable subtrees still to be freed.
  void free_node(std::uint32_t id, std::uint32_t keep) {
    const Node& nd = nodes_[id];
    if (nd.first_action != kNone && nd.num_actions > 0) {
      for (std::uint32_t k = 0; k < nd.num_actions; ++k) {
        for (std::uint32_t e = actions_[nd.first_action + k].first_edge; e != kNone;) {
          const std::uint32_t next = edges_[e].next;
          if (edges_[e].child != keep) garbage_.push_back(edges_[e].child);
          free_edges_.push_back(e);
          e = next;
        }
      }
      free_blocks_[nd.num_actions].push_back(nd.first_action);
    }
    free_nodes_.push_back(id);
  }

  /// PruneMode::kIncremental, after the root moved from `old_root` to `new_root`: a bounded share
  /// of the work each step, so that no step pays for a pass over the whole tree.
  void reclaim(std::uint32_t old_root, std::uint32_t new_root, UpdateStats& us) {
    // Nodes: every node but the new root's subtree is unreachable; those not freed this step wait
    // on garbage_. Walk at most twice as many as the last search made (at least kMinNodeWalk),
    // so the backlog shrinks whenever the tree stops growing.
    free_node(old_root, new_root);
    const std::size_t walk = std::max<std::size_t>(kMinNodeWalk, 2 * nodes_made_);
    std::size_t i = 0;
    for (; i < walk && !garbage_.empty(); ++i) {
      const std::uint32_t id = garbage_.back();
      garbage_.pop_back();
      free_node(id, kNone);
    }
    us.freed_nodes = i + 1;
    // Entries: histories are runs in storage order; everything below the first run is dead. While
    // the runs' span is more than twice what they hold, move the oldest runs to the end (at most
    // as many entries as were stored since the last step, at least kMinEntryMove, give or take
    // the last run) and give back the chunks left below the first run.
    const std::size_t end = entries_.size();
    const std::size_t base = root_entries_.empty() ? end : root_entries_[0].first;
    if (end - base > 2 * live_entries_ + decltype(entries_)::kPerChunk) {
      const std::size_t stored = end > entries_at_update_ ? end - entries_at_update_ : 0;
      const std::size_t quota = std::max<std::size_t>(kMinEntryMove, stored);
      std::size_t moved = 0;
      std::size_t k = 0;
      const std::size_t n = root_entries_.size();
      for (; k < n && moved < quota; ++k) {
        Run& run = root_entries_[k];
        const auto nf = static_cast<std::uint32_t>(entries_.size());
        for (std::uint32_t j = run.first; j <= run.last; ++j) entries_.push_back(entries_[j]);
        moved += run.last - run.first + 1;
        run = Run{nf, static_cast<std::uint32_t>(entries_.size() - 1)};
      }
      std::rotate(root_entries_.begin(), root_entries_.begin() + static_cast<std::ptrdiff_t>(k), root_entries_.end());
      us.moved_entries = moved;
    }
    const std::size_t front = entries_.front();
    entries_.release_before(root_entries_.empty() ? entries_.size() : root_entries_[0].first);
    us.released_entries = entries_.front() - front;
  }

  /// Entries below the root, from the node statistics (terminal ends not counted).
  [[nodiscard]] std::size_t reachable_entries_estimate() {
    std::size_t n = 0;
    order_.clear();
    order_.push_back(root_);
    for (std::size_t q = 0; q < order_.size(); ++q) {
      const Node& nd = nodes_[order_[q]];
      n += nd.visits + nd.leaf_count;
      if (nd.first_action == kNone) continue;
      for (std::uint32_t k = 0; k < nd.num_actions; ++k) {
        for (std::uint32_t e = actions_[nd.first_action + k].first_edge; e != kNone; e = edges_[e].next) {
          order_.push_back(edges_[e].child);
        }
      }
    }
    return n;
  }

  template <class V>
  static void shrink_if_oversized(V& v) {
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

  static void add_count(std::uint32_t& x, int sign) {
    x = static_cast<std::uint32_t>(static_cast<std::int64_t>(x) + sign);
  }

  [[nodiscard]] Action action_of(const Entry& e) const { return action_ids_[nodes_[e.node].first_action + e.slot]; }

  [[nodiscard]] std::uint16_t slot_of(std::uint32_t node, Action a) const {
    const Node& nd = nodes_[node];
    for (std::uint32_t k = 0; k < nd.num_actions; ++k) {
      if (action_ids_[nd.first_action + k] == a) return static_cast<std::uint16_t>(k);
    }
    return kNoSlot;
  }

  /// Allocates the action statistics of `node` from the legal actions at `s`. False if none.
  bool expand(std::uint32_t node, const State& s) {
    if (nodes_[node].first_action != kNone) return nodes_[node].num_actions > 0;
    legal_.clear();
    if constexpr (HasNodeActions<M>) {
      model_->node_actions(data_[node], s, legal_);
    } else {
      model_->legal_actions(s, legal_);
    }
    if (legal_.overflowed()) throw Error("model gave more than kMaxActions legal actions");
    for (Action a : legal_) {
      if (a >= kMaxActionId) throw Error("model gave an action id >= kMaxActionId");
    }
    std::uint32_t first;
    auto& spare = free_blocks_[legal_.size()];
    if (!spare.empty()) {
      first = spare.back();
      spare.pop_back();
      for (std::size_t k = 0; k < legal_.size(); ++k) {
        actions_[first + k] = ActionStat{0.0, 0, kNone};
        action_ids_[first + k] = static_cast<std::uint16_t>(legal_[k]);
      }
    } else {
      first = static_cast<std::uint32_t>(actions_.size());
      for (Action a : legal_) {
        actions_.push_back(ActionStat{0.0, 0, kNone});
        action_ids_.push_back(static_cast<std::uint16_t>(a));
      }
    }
    nodes_[node].first_action = first;
    nodes_[node].num_actions = static_cast<std::uint32_t>(legal_.size());
    return !legal_.empty();
  }

  /// UCB1 with untried actions first, chosen uniformly at random.
  std::uint16_t select(std::uint32_t node) {
    const Node& nd = nodes_[node];
    const ActionStat* as = actions_.data() + nd.first_action;
    std::uint32_t untried = 0;
    for (std::uint32_t k = 0; k < nd.num_actions; ++k) untried += as[k].n == 0 ? 1U : 0U;
    if (untried > 0) {
      std::uint32_t pick = rng_.below(untried);
      for (std::uint32_t k = 0; k < nd.num_actions; ++k) {
        if (as[k].n == 0) {
          if (pick == 0) return static_cast<std::uint16_t>(k);
          --pick;
        }
      }
    }
    const double log_n = std::log(static_cast<double>(nd.visits));
    double best = -std::numeric_limits<double>::infinity();
    std::uint32_t best_k = 0;
    for (std::uint32_t k = 0; k < nd.num_actions; ++k) {
      const double n = static_cast<double>(as[k].n);
      const double u = as[k].total / n + params_.ucb_c * std::sqrt(log_n / n);
      if (u > best) {
        best = u;
        best_k = k;
      }
    }
    return static_cast<std::uint16_t>(best_k);
  }

  /// A new belief node, the child of `parent` after action `a` and observation `o`.
  std::uint32_t new_node(std::uint32_t parent, Action a, const Observation& o) {
    ++nodes_made_;
    if (!free_nodes_.empty()) {
      const std::uint32_t id = free_nodes_.back();
      free_nodes_.pop_back();
      nodes_[id] = Node{};
      if constexpr (HasNodeData<M>) data_[id] = model_->child_data(data_[parent], a, o);
      return id;
    }
    const auto id = static_cast<std::uint32_t>(nodes_.size());
    nodes_.push_back(Node{});
    if constexpr (HasNodeData<M>) data_.push_back(model_->child_data(data_[parent], a, o));
    (void)parent;
    (void)a;
    (void)o;
    return id;
  }

  /// The edge of the action in `slot` at `node` with observation key `key`, created (with a new
  /// child node, whose data follows from the observation `o`) if missing.
  std::pair<std::uint32_t, bool> child_edge(std::uint32_t node, std::uint16_t slot, std::uint64_t key,
                                            const Observation& o) {
    const std::uint32_t ai = nodes_[node].first_action + slot;
    for (std::uint32_t e = actions_[ai].first_edge; e != kNone; e = edges_[e].next) {
      if (edges_[e].key == key) return {e, false};
    }
    const std::uint32_t child = new_node(node, Action{action_ids_[ai]}, o);
    std::uint32_t e;
    if (!free_edges_.empty()) {
      e = free_edges_.back();
      free_edges_.pop_back();
      edges_[e] = Edge{key, child, actions_[ai].first_edge, 0};
    } else {
      e = static_cast<std::uint32_t>(edges_.size());
      edges_.push_back(Edge{key, child, actions_[ai].first_edge, 0});
    }
    actions_[ai].first_edge = e;
    return {e, true};
  }

  double evaluate_leaf(const State& s, std::uint32_t node, std::uint32_t depth) {
    if (depth >= params_.max_depth) return 0.0;
    if constexpr (HasNodeHeuristic<M>) {
      if (params_.leaf == LeafEvaluation::kHeuristic) return model_->node_heuristic(s, data_[node]);
    }
    (void)node;
    if constexpr (HasHeuristic<M>) {
      if (params_.leaf == LeafEvaluation::kHeuristic) return model_->heuristic(s);
    }
    return rollout(s, depth);
  }

  double rollout(State s, std::uint32_t depth) {
    double ret = 0.0;
    double disc = 1.0;
    for (std::uint32_t d = depth; d < params_.max_depth; ++d) {
      Action a;
      if constexpr (HasRolloutPolicy<M>) {
        a = model_->rollout_action(s, rng_);
      } else {
        legal_.clear();
        model_->legal_actions(s, legal_);
        if (legal_.empty()) break;
        a = legal_[rng_.below(static_cast<std::uint32_t>(std::min(legal_.size(), kMaxActions)))];
      }
      auto st = model_->step(s, a, rng_);
      ret += disc * st.reward;
      disc *= gamma_;
      if (st.terminal) break;
      s = std::move(st.next);
    }
    return ret;
  }

  void push_step(const State& s, std::uint32_t node, std::uint16_t slot, std::uint32_t edge, double r) {
    entries_.push_back(Entry{r, node, edge, slot, 0, s});
  }
  void push_last(const State& s, std::uint32_t node, double v) {
    entries_.push_back(Entry{v, node, kNone, kNoSlot, kLast, s});
  }
  void push_terminal(const State& s) {
    entries_.push_back(Entry{0.0, kNone, kNone, kNoSlot, static_cast<std::uint8_t>(kLast | kTerminalEnd), s});
  }

  /// Appends the entries of a history that continues from `s` at `node`, `depth` below the root.
  void simulate_from(State s, std::uint32_t node, std::uint32_t depth) {
    for (;;) {
      max_depth_seen_ = std::max(max_depth_seen_, depth);
      if (depth >= params_.max_depth || !expand(node, s)) {
        push_last(s, node, 0.0);
        return;
      }
      const std::uint16_t slot = select(node);
      const std::uint32_t ai = nodes_[node].first_action + slot;
      auto st = model_->step(s, Action{action_ids_[ai]}, rng_);
      if (st.terminal) {
        push_step(s, node, slot, kNone, st.reward);
        push_terminal(st.next);
        return;
      }
      const auto [e, created] = child_edge(node, slot, model_->obs_key(st.observation), st.observation);
      push_step(s, node, slot, e, st.reward);
      const std::uint32_t child = edges_[e].child;
      if (created) {
        max_depth_seen_ = std::max(max_depth_seen_, depth + 1);
        const double v = evaluate_leaf(st.next, child, depth + 1);
        push_last(st.next, child, v);
        return;
      }
      s = std::move(st.next);
      node = child;
      ++depth;
    }
  }

  /// Asks the cache for the entry at `index` (all of its lines) ahead of its use.
  void prefetch_entry([[maybe_unused]] std::uint32_t index) const {
#if defined(__GNUC__)
    const auto* p = reinterpret_cast<const char*>(&entries_[index]);
    for (std::size_t off = 0; off < sizeof(Entry); off += 64) __builtin_prefetch(p + off);
    __builtin_prefetch(p + sizeof(Entry) - 1);
#endif
  }

  void recompute(Node& nd) const {
    const ActionStat* as = nd.first_action == kNone ? nullptr : actions_.data() + nd.first_action;
    if (params_.estimator == ValueEstimator::kMax) {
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

  /// Adds (sign = +1) or removes (sign = -1) the contribution of the history stored in entries
  /// first..last.
  void backup(std::uint32_t first, std::uint32_t last, int sign) {
    double child_old = 0.0;
    double child_new = 0.0;
    const double s = static_cast<double>(sign);
    for (std::uint32_t j = last + 1; j-- > first;) {
      const Entry& e = entries_[j];
      if ((e.flags & kLast) != 0) {
        if ((e.flags & kTerminalEnd) != 0) {
          child_old = child_new = 0.0;
          continue;
        }
        Node& nd = nodes_[e.node];
        child_old = nd.value;
        nd.leaf_sum += s * e.value;
        add_count(nd.leaf_count, sign);
        if (nd.leaf_count == 0) nd.leaf_sum = 0.0;
        recompute(nd);
        child_new = nd.value;
        continue;
      }
      Node& nd = nodes_[e.node];
      const double old = nd.value;
      ActionStat& as = actions_[nd.first_action + e.slot];
      add_count(as.n, sign);
      add_count(nd.visits, sign);
      as.total += s * e.value;
      if (e.edge != kNone) {
        Edge& ed = edges_[e.edge];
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

  [[nodiscard]] Action recommend() const {
    const Node& nd = nodes_[root_];
    if (nd.first_action == kNone || nd.num_actions == 0) return kNoAction;
    const ActionStat* as = actions_.data() + nd.first_action;
    std::uint32_t best = kNone;
    for (std::uint32_t k = 0; k < nd.num_actions; ++k) {
      if (as[k].n == 0) continue;
      if (best == kNone) {
        best = k;
        continue;
      }
      const double q = as[k].total / static_cast<double>(as[k].n);
      const double qb = as[best].total / static_cast<double>(as[best].n);
      if (params_.recommendation == Recommendation::kBestMean) {
        if (q > qb) best = k;
      } else if (as[k].n > as[best].n || (as[k].n == as[best].n && q > qb)) {
        best = k;
      }
    }
    return action_ids_[nd.first_action + (best == kNone ? 0 : best)];
  }

  void fill_stats(SearchStats& st, std::uint64_t iterations, double ms) const {
    st.iterations = iterations;
    st.tree_nodes = node_count();
    st.history_steps = stored_entries();
    st.max_depth = max_depth_seen_;
    st.time_ms = ms;
    st.memory_bytes = memory_bytes();
    st.bytes_per_history_step =
        st.history_steps == 0 ? 0.0 : static_cast<double>(st.memory_bytes) / static_cast<double>(st.history_steps);
    const Node& nd = nodes_[root_];
    st.root_value = nd.value;
    st.root_actions.clear();
    if (nd.first_action != kNone) {
      for (std::uint32_t k = 0; k < nd.num_actions; ++k) {
        const ActionStat& as = actions_[nd.first_action + k];
        st.root_actions.push_back(
            ActionValue{action_ids_[nd.first_action + k], as.n, as.n > 0 ? as.total / static_cast<double>(as.n) : 0.0});
      }
    }
  }

  const M* model_;
  AbtParams params_;
  Rng rng_;
  Rng start_rng_;  ///< draws each search iteration's start particle from the root's (see search())
  double gamma_ = 1.0;
  ChunkedArena<Entry> entries_;  ///< chunked: growth moves nothing (see arena_allocator.h)
  Arena<Node> nodes_;
  Arena<NodeData> data_;  ///< parallel to nodes_ if the model has node data, else empty
  Arena<NodeData> spare_data_;
  Arena<ActionStat> actions_;
  Arena<std::uint16_t> action_ids_;  ///< parallel to actions_
  Arena<Edge> edges_;
  ArenaVector<Run> root_entries_;  ///< histories at the root (their entries there: the root belief's particles), in storage order
  ArenaVector<Run> scratch_index_;
  Arena<std::uint32_t> free_nodes_;  ///< PruneMode::kIncremental: nodes, edges and action blocks to reuse
  Arena<std::uint32_t> free_edges_;
  std::array<Arena<std::uint32_t>, kMaxActions + 1> free_blocks_;  ///< first action of free blocks, by block size
  Arena<std::uint32_t> garbage_;     ///< roots of unreachable subtrees not yet freed
  std::vector<State> parent_states_;
  std::vector<State> scratch_states_;
  std::vector<ChangeMask> masks_;
  Arena<Node> spare_nodes_;
  Arena<ActionStat> spare_actions_;
  Arena<std::uint16_t> spare_action_ids_;
  Arena<Edge> spare_edges_;
  Arena<std::uint32_t> node_map_;
  Arena<std::uint32_t> edge_map_;
  Arena<std::uint32_t> order_;
  ActionList legal_;
  std::size_t last_pruned_size_ = 0;
  std::size_t live_entries_ = 0;       ///< entries of the runs at the root
  std::size_t nodes_made_ = 0;         ///< nodes created since the last update
  std::size_t entries_at_update_ = 0;  ///< entries_.size() after the last update
  std::uint32_t root_ = 0;
  std::uint32_t max_depth_seen_ = 0;
  bool root_initial_ = true;
};

}  // namespace ctp::pomdp
