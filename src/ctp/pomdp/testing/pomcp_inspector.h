#pragma once
/// Test-only access to the inside of a Pomcp solver (pomcp.h): root and child statistics, root
/// particles and storage counters. For tests and test tools only: not part of the library's
/// interface.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "ctp/pomdp/pomcp.h"

namespace ctp::pomdp::testing {

template <Model M>
class PomcpInspector {
 public:
  /// `pomcp` must outlive the inspector.
  explicit PomcpInspector(const Pomcp<M>& pomcp) : p_(&pomcp) {}

  /// V(root): the largest mean return of a visited root action (0 if none).
  [[nodiscard]] double root_value() const { return p_->root_value(); }
  /// Root action statistics: (action, visits, mean return).
  [[nodiscard]] std::vector<ActionValue> root_actions() const { return p_->root_actions(); }
  /// Action statistics of the root's child reached by (a, key); empty if there is none.
  [[nodiscard]] std::vector<ActionValue> child_actions(Action a, std::uint64_t key) const {
    std::vector<ActionValue> out;
    const auto& r = p_->nodes_[p_->root_];
    for (std::uint32_t k = 0; r.first_action != kNone && k < r.num_actions; ++k) {
      if (p_->actions_[r.first_action + k].action != a) continue;
      for (std::uint32_t e = p_->actions_[r.first_action + k].first_edge; e != kNone; e = p_->edges_[e].next) {
        if (p_->edges_[e].key != key) continue;
        const auto& c = p_->nodes_[p_->edges_[e].child];
        for (std::uint32_t j = 0; c.first_action != kNone && j < c.num_actions; ++j) {
          const auto& as = p_->actions_[c.first_action + j];
          out.push_back(ActionValue{as.action, as.n, as.q});
        }
      }
    }
    return out;
  }
  /// Number of particles of the root belief (0 before the first step).
  [[nodiscard]] std::size_t root_particle_count() const {
    return p_->root_initial_ ? 0 : p_->nodes_[p_->root_].num_particles;
  }
  /// States of the root belief's particles.
  [[nodiscard]] std::vector<typename M::State> root_particles() const {
    std::vector<typename M::State> out;
    for (std::uint32_t q = p_->nodes_[p_->root_].first_particle; q != kNone; q = p_->particles_[q].next) {
      out.push_back(p_->particles_[q].state);
    }
    return out;
  }
  [[nodiscard]] std::size_t node_count() const { return p_->nodes_.size(); }
  /// Bytes held by the solver's arenas (capacities, not sizes).
  [[nodiscard]] std::uint64_t memory_bytes() const { return p_->memory_bytes(); }

 private:
  static constexpr std::uint32_t kNone = Pomcp<M>::kNone;

  const Pomcp<M>* p_;
};

/// An inspector of `pomcp` (which must outlive it).
template <Model M>
[[nodiscard]] PomcpInspector<M> inspect(const Pomcp<M>& pomcp) {
  return PomcpInspector<M>(pomcp);
}

}  // namespace ctp::pomdp::testing
