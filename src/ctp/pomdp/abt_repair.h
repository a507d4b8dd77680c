#pragma once
/// Abt::repair (abt.h), the revision of the stored histories after a model change, in named
/// steps. Implementation header of abt.h, which includes it at its end: include abt.h.

#include <cstddef>
#include <cstdint>
#include <utility>

#include "ctp/pomdp/abt.h"

namespace ctp::pomdp {

template <Model M>
template <class F>
  requires HasSplitStep<M>
RepairStats Abt<M>::repair(F&& affected) {
  RepairStats rs;
  bool moved = false;
  for (std::size_t r = 0; r < tree_.root_entries.size(); ++r) {
    const Run run = tree_.root_entries[r];
    if ((tree_.entries[run.first].flags & kParticle) != 0) continue;
    ++rs.histories_checked;
    if (flag_states(run, affected) == kChangeNone) continue;
    ++rs.histories_affected;
    tree_.backup(run.first, run.last, -1);
    const Cut cut = revise_history(run, rs);
    if (cut.at == kNone) {
      tree_.backup(run.first, run.last, +1);
      continue;
    }
    ++rs.histories_truncated;
    ++rs.entries_revised;
    tree_.root_entries[r] = resimulate_from_cut(run, cut);
    moved = true;
  }
  if (moved) tree_.sort_runs();  // the reclaimer relies on the runs being in storage order
  return rs;
}

/// What the change touches at each state of the history `run`, into masks_ (one per entry);
/// returns their union.
template <Model M>
template <class F>
ChangeMask Abt<M>::flag_states(const Run& run, F& affected) {
  masks_.clear();
  ChangeMask any = kChangeNone;
  for (std::uint32_t j = run.first; j <= run.last; ++j) {
    const ChangeMask m = affected(static_cast<const State&>(tree_.entries[j].state));
    masks_.push_back(m);
    any |= m;
  }
  return any;
}

/// Recomputes, in place, the flagged rewards and leaf value of the history `run` (its
/// statistics removed) up to the first step whose next state or observation key changes: where
/// the history must be cut (Cut::at == kNone: nowhere).
template <Model M>
typename Abt<M>::Cut Abt<M>::revise_history(const Run& run, RepairStats& rs) {
  Cut cut;
  for (std::uint32_t j = run.first; j <= run.last; ++j) {
    const std::uint32_t k = j - run.first;
    Entry& e = tree_.entries[j];
    if ((e.flags & kLast) != 0) {
      if ((e.flags & kTerminalEnd) == 0 && masks_[k] != kChangeNone) {
        e.value = evaluate_leaf(e.state, e.node, k);
        ++rs.entries_revised;
      }
      break;
    }
    const ChangeMask m = masks_[k] | masks_[k + 1];
    if (m == kChangeNone) continue;
    const Action a = tree_.action_of(e);
    const Entry& nx = tree_.entries[j + 1];
    const bool next_terminal = (nx.flags & kTerminalEnd) != 0;
    if ((m & kChangeTransition) != 0) {
      State s2 = model_->next_state(e.state, a, rng_);
      const bool t2 = model_->is_terminal(s2);
      if (!(s2 == nx.state) || t2 != next_terminal) {
        cut.at = j;
        cut.next = std::move(s2);
        cut.terminal = t2;
        return cut;
      }
    }
    if ((m & (kChangeObservation | kChangeTransition)) != 0 && !next_terminal) {
      Observation o2 = model_->observation(e.state, a, nx.state, rng_);
      const std::uint64_t k2 = model_->obs_key(o2);
      // The history leaves its branch only if the key differs; an unchanged key keeps it.
      if (k2 != tree_.edges[e.edge].key) {
        cut.at = j;
        cut.next = nx.state;
        cut.terminal = false;
        cut.key_known = true;
        cut.key = k2;
        cut.obs = std::move(o2);
        return cut;
      }
    }
    if ((m & (kChangeReward | kChangeTransition | kChangeObservation)) != 0) {
      e.value = model_->reward(e.state, a, nx.state);
      ++rs.entries_revised;
    }
  }
  return cut;
}

/// Replaces the history `run` (its statistics removed) by a copy of its entries up to the cut,
/// whose step gets the cut's outcome, continued by a new simulation; the old entries are marked
/// dead. Backs the new history up and returns its run.
template <Model M>
typename Abt<M>::Run Abt<M>::resimulate_from_cut(const Run& run, const Cut& cut) {
  auto& entries = tree_.entries;
  const auto new_first = static_cast<std::uint32_t>(entries.size());
  for (std::uint32_t j = run.first; j <= cut.at; ++j) {
    const Entry copy = entries[j];
    entries.push_back(copy);
  }
  for (std::uint32_t j = run.first; j <= run.last; ++j) {
    entries[j].flags = static_cast<std::uint8_t>(entries[j].flags | kDead);
  }
  const auto ci = static_cast<std::uint32_t>(entries.size() - 1);
  const Action a = tree_.action_of(entries[ci]);
  entries[ci].value = model_->reward(entries[ci].state, a, cut.next);
  entries[ci].flags = 0;
  const std::uint32_t depth = cut.at - run.first + 1;
  if (cut.terminal) {
    entries[ci].edge = kNone;
    tree_.push_terminal(cut.next);
  } else {
    const Observation cut_obs = cut.obs ? *cut.obs : model_->observation(entries[ci].state, a, cut.next, rng_);
    const std::uint64_t key = cut.key_known ? cut.key : model_->obs_key(cut_obs);
    const auto [e2, created] = tree_.child_edge(entries[ci].node, entries[ci].slot, key, cut_obs);
    entries[ci].edge = e2;
    const std::uint32_t c = tree_.edges[e2].child;
    if (created) {
      const double v = evaluate_leaf(cut.next, c, depth);
      tree_.push_last(cut.next, c, v);
    } else {
      simulate_from(cut.next, c, depth);
    }
  }
  const auto new_last = static_cast<std::uint32_t>(entries.size() - 1);
  tree_.backup(new_first, new_last, +1);
  tree_.live_entries = tree_.live_entries - (run.last - run.first + 1) + (new_last - new_first + 1);
  return Run{new_first, new_last};
}

}  // namespace ctp::pomdp
