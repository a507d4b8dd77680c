#pragma once
/// Abt::update (abt.h), the move from one real step's belief to the next, in named steps.
/// Implementation header of abt.h, which includes it at its end: include abt.h.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <span>

#include "ctp/pomdp/abt.h"

namespace ctp::pomdp {

template <Model M>
UpdateStats Abt<M>::update(Action a, const Observation& obs) {
  Deadline clock(0.0);
  UpdateStats us;
  const std::uint32_t edge = root_edge(a, model_->obs_key(obs));
  std::uint32_t child = edge == kNone ? kNone : tree_.edges[edge].child;
  const std::size_t kept_entries = keep_histories_through(edge);
  const std::uint32_t old_root = tree_.root;
  collect_parent_states();
  if (child == kNone) {
    child = tree_.new_node(tree_.root, a, obs);
  } else {
    us.reused_child = true;
  }
  tree_.root = child;
  tree_.root_initial = false;
  tree_.root_entries.swap(scratch_index_);
  tree_.live_entries = kept_entries;
  us.added_particles = replenish_root(a, obs);
  const bool evicted = evict_oldest_histories();
  us.particles = tree_.root_entries.size();
  us.status = belief_status(us.particles, params_.min_particles, us.added_particles);
  prune_after_update(old_root, child, evicted, us);
  tree_.nodes_made = 0;
  tree_.entries_at_update = tree_.entries.size();
  us.time_ms = clock.elapsed_ms();
  return us;
}

/// The root's observation edge of action `a` with observation key `key`, or kNone.
template <Model M>
std::uint32_t Abt<M>::root_edge(Action a, std::uint64_t key) const {
  const std::uint16_t slot = tree_.slot_of(tree_.root, a);
  if (slot == kNoSlot) return kNone;
  const std::uint32_t ai = tree_.nodes[tree_.root].first_action + slot;
  for (std::uint32_t e = tree_.actions[ai].first_edge; e != kNone; e = tree_.edges[e].next) {
    if (tree_.edges[e].key == key) return e;
  }
  return kNone;
}

/// Puts in scratch_index_ the suffixes, from the child on, of the root's histories through
/// `edge` (none if kNone). Returns the number of their entries.
template <Model M>
std::size_t Abt<M>::keep_histories_through(std::uint32_t edge) {
  scratch_index_.clear();
  if (edge == kNone) return 0;
  std::size_t kept_entries = 0;
  tree_.for_each_root_entry([&](const Run& run) {
    const Entry& e = tree_.entries[run.first];
    if ((e.flags & (kLast | kDead)) == 0 && e.edge == edge) {
      scratch_index_.push_back(Run{run.first + 1, run.last});
      kept_entries += run.last - run.first;
    }
  });
  return kept_entries;
}

/// The (old) root's belief, into parent_states_: needed only if the child's histories are fewer
/// than min_particles, to replenish them.
template <Model M>
void Abt<M>::collect_parent_states() {
  parent_states_.clear();
  if (scratch_index_.size() >= params_.min_particles) return;
  if (tree_.root_initial) {
    for (std::uint32_t i = 0; i < params_.min_particles; ++i) parent_states_.push_back(model_->sample_initial(rng_));
  } else {
    tree_.for_each_root_entry([&](const Run& run) { parent_states_.push_back(tree_.entries[run.first].state); });
  }
}

/// Adds one-entry particle histories at the new root up to min_particles, from parent_states_
/// after (a, obs). Returns the number added.
template <Model M>
std::size_t Abt<M>::replenish_root(Action a, const Observation& obs) {
  if (tree_.root_entries.size() >= params_.min_particles) return 0;
  scratch_states_.clear();
  const std::size_t need = params_.min_particles - tree_.root_entries.size();
  replenish_particles(*model_, std::span<const State>(parent_states_), a, obs, need, params_.max_replenish_attempts,
                      rng_, scratch_states_);
  for (auto& s : scratch_states_) {
    const auto idx = static_cast<std::uint32_t>(tree_.entries.size());
    tree_.root_entries.push_back(Run{idx, idx});
    tree_.entries.push_back(Entry{0.0, tree_.root, kNone, kNoSlot, static_cast<std::uint8_t>(kLast | kParticle), s});
    ++tree_.live_entries;
  }
  return scratch_states_.size();
}

/// AbtParams::max_root_histories: drops the histories stored longest ago beyond the bound
/// (lowest entries; a move by the reclaimer stores one anew), removing them from the statistics
/// first. True if any was dropped.
template <Model M>
bool Abt<M>::evict_oldest_histories() {
  auto& runs = tree_.root_entries;
  if (params_.max_root_histories == 0 || runs.size() <= params_.max_root_histories) return false;
  tree_.sort_runs();
  const std::size_t drop = runs.size() - params_.max_root_histories;
  for (std::size_t i = 0; i < drop; ++i) {
    const Run& run = runs[i];
    if ((tree_.entries[run.first].flags & kParticle) == 0) tree_.backup(run.first, run.last, -1);
    tree_.live_entries -= run.last - run.first + 1;
  }
  runs.erase(runs.begin(), runs.begin() + static_cast<std::ptrdiff_t>(drop));
  return true;
}

/// Gives back what the new root cannot reach, as params_.prune says (PruneMode).
template <Model M>
void Abt<M>::prune_after_update(std::uint32_t old_root, std::uint32_t new_root, bool evicted, UpdateStats& us) {
  const std::size_t size = tree_.entries.size();
  switch (params_.prune) {
    case PruneMode::kIncremental:
      if (size > kAbtIndexLimit) {
        prune();  // indices near their 32-bit limit: renumber
      } else {
        reclaim_unreachable(tree_, old_root, new_root, us);  // evicted histories are dead entries like any other
      }
      break;
    case PruneMode::kEveryStep:
      prune();
      break;
    case PruneMode::kAmortised:
      if (evicted) {
        prune();
      } else if (size >= 2 * std::max<std::size_t>(tree_.last_pruned_size, 1024)) {
        // Compact only if a good part of the arena has become unreachable.
        if (reachable_entries_estimate(tree_) < size - size / 4) {
          prune();
        } else {
          tree_.last_pruned_size = size;
        }
      }
      break;
    case PruneMode::kNever:
      break;
  }
}

}  // namespace ctp::pomdp
