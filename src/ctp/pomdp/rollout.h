#pragma once
/// The value of a new leaf of a search tree, shared by ABT and POMCP: the model's heuristic where
/// it has one and LeafEvaluation::kHeuristic asks for it, else the discounted return of a rollout
/// (the model's rollout policy, or uniform legal actions) down to the search's depth limit.

#include <algorithm>
#include <cstdint>
#include <utility>

#include "ctp/pomdp/model.h"
#include "ctp/pomdp/rng.h"
#include "ctp/pomdp/search_types.h"

namespace ctp::pomdp {

template <Model M>
class LeafEvaluator {
 public:
  using State = typename M::State;

  /// `model` must outlive the evaluator; depths are counted below the search's root, and nothing
  /// at or below `max_depth` has any value. `discount` is the model's, in (0, 1].
  LeafEvaluator(const M& model, std::uint32_t max_depth, LeafEvaluation leaf, double discount)
      : model_(&model), max_depth_(max_depth), leaf_(leaf), gamma_(discount) {}

  /// The value of a leaf holding `s`, `depth` below the root.
  double operator()(const State& s, std::uint32_t depth, Rng& rng) {
    if (depth >= max_depth_) return 0.0;
    if constexpr (HasHeuristic<M>) {
      if (leaf_ == LeafEvaluation::kHeuristic) return model_->heuristic(s);
    }
    return rollout(s, depth, rng);
  }

  /// The same at a node whose history the model summarises as `data`: its node heuristic first.
  double operator()(const State& s, const typename NodeDataOf<M>::type& data, std::uint32_t depth,
                    Rng& rng)
    requires HasNodeHeuristic<M>
  {
    if (depth < max_depth_ && leaf_ == LeafEvaluation::kHeuristic) return model_->node_heuristic(s, data);
    return (*this)(s, depth, rng);
  }

  /// The discounted return of a rollout from `s`, `depth` below the root, to max_depth or a
  /// terminal state (or a state without legal actions).
  double rollout(State s, std::uint32_t depth, Rng& rng) {
    double ret = 0.0;
    double disc = 1.0;
    for (std::uint32_t d = depth; d < max_depth_; ++d) {
      Action a;
      if constexpr (HasRolloutPolicy<M>) {
        a = model_->rollout_action(s, rng);
      } else {
        legal_.clear();
        model_->legal_actions(s, legal_);
        if (legal_.empty()) break;
        a = legal_[rng.below(static_cast<std::uint32_t>(std::min(legal_.size(), kMaxActions)))];
      }
      auto st = model_->step(s, a, rng);
      ret += disc * st.reward;
      disc *= gamma_;
      if (st.terminal) break;
      s = std::move(st.next);
    }
    return ret;
  }

 private:
  const M* model_;
  std::uint32_t max_depth_;
  LeafEvaluation leaf_;
  double gamma_;
  ActionList legal_;
};

}  // namespace ctp::pomdp
