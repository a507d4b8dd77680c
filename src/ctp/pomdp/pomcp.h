#pragma once
/// POMCP (Silver & Veness, NIPS 2010) over any `Model` (model.h).
///
/// A search tree of belief nodes (histories) with UCB1 action selection, Monte Carlo returns
/// (Q(b, a) is the running mean of the discounted returns of the simulations through (b, a)),
/// a rollout (or the model's heuristic, if asked) from each new node, and unweighted particle
/// beliefs: every simulation adds its state to the particles of the depth-1 node it passes
/// through (only those nodes can become the next root, so deeper nodes keep no particles).
/// After a real step the matching child becomes the root (tree reuse), its particles are
/// reinvigorated up to min_particles (model generator, else bounded rejection sampling), and the
/// rest of the tree is dropped. Nodes, action statistics, edges and particles are arenas.
/// UCB1 and the recommendation are those of ucb.h, the leaf values those of rollout.h, as in ABT.
/// Tests look inside through testing/pomcp_inspector.h.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "ctp/common/error.h"
#include "ctp/pomdp/belief_update.h"
#include "ctp/pomdp/model.h"
#include "ctp/pomdp/rng.h"
#include "ctp/pomdp/rollout.h"
#include "ctp/pomdp/search_types.h"
#include "ctp/pomdp/ucb.h"

namespace ctp::pomdp {

namespace testing {
template <Model M>
class PomcpInspector;
}  // namespace testing

/// The POMCP solver over the model `M` (see the file comment): search, then update after each
/// real step.
template <Model M>
class Pomcp {
 public:
  using State = typename M::State;
  using Observation = typename M::Observation;
  static constexpr std::uint32_t kNone = 0xffffffffU;

  /// `model` must outlive the solver. Throws InvalidInputError naming the field on bad parameters
  /// or a discount outside (0, 1].
  Pomcp(const M& model, PomcpParams params, std::uint64_t seed)
      : model_(&model),
        params_(validated(params)),
        gamma_(checked_discount(model.discount())),
        rng_(seed),
        leaf_(model, params_.max_depth, params_.leaf, gamma_) {
    reset();
  }

  /// Forgets everything: the root is the initial belief again.
  void reset() {
    nodes_.clear();
    actions_.clear();
    edges_.clear();
    particles_.clear();
    nodes_.push_back(Node{});
    root_ = 0;
    root_initial_ = true;
  }

  /// Runs one search within `budget` and recommends an action. Throws InvalidInputError on a bad budget.
  Decision search(const Budget& budget) {
    budget.validate();
    Deadline clock(budget.time_ms);
    Decision d;
    root_particles_.clear();
    if (!root_initial_) {
      for (std::uint32_t p = nodes_[root_].first_particle; p != kNone; p = particles_[p].next) {
        root_particles_.push_back(particles_[p].state);
      }
      if (root_particles_.empty()) {
        d.status = SearchStatus::kNoParticles;
        fill_stats(d.stats, 0, clock.elapsed_ms());
        return d;
      }
    }
    {
      const State probe = root_initial_ ? model_->sample_initial(rng_) : root_particles_.front();
      if (!expand(root_, probe)) {
        d.status = SearchStatus::kNoLegalActions;
        fill_stats(d.stats, 0, clock.elapsed_ms());
        return d;
      }
    }
    max_depth_seen_ = 0;
    std::uint64_t it = 0;
    while ((budget.iterations == 0 || it < budget.iterations) && !clock.expired()) {
      if (root_initial_) {
        simulate(model_->sample_initial(rng_));
      } else {
        simulate(root_particles_[rng_.below(static_cast<std::uint32_t>(root_particles_.size()))]);
      }
      ++it;
    }
    d.action = recommend();
    fill_stats(d.stats, it, clock.elapsed_ms());
    return d;
  }

  /// Moves the root to the child of (a, obs), keeping its subtree and particles; reinvigorates
  /// the particles up to min_particles; drops the rest of the tree.
  UpdateStats update(Action a, const Observation& obs) {
    Deadline clock(0.0);
    UpdateStats us;
    const std::uint64_t key = model_->obs_key(obs);
    std::uint32_t child = kNone;
    const Node& r = nodes_[root_];
    if (r.first_action != kNone) {
      for (std::uint32_t k = 0; k < r.num_actions; ++k) {
        if (actions_[r.first_action + k].action != a) continue;
        for (std::uint32_t e = actions_[r.first_action + k].first_edge; e != kNone; e = edges_[e].next) {
          if (edges_[e].key == key) {
            child = edges_[e].child;
            break;
          }
        }
        break;
      }
    }
    parent_states_.clear();
    if (child == kNone || nodes_[child].num_particles < params_.min_particles) {  // needed to replenish
      if (root_initial_) {
        for (std::uint32_t i = 0; i < params_.min_particles; ++i) parent_states_.push_back(model_->sample_initial(rng_));
      } else {
        for (std::uint32_t p = nodes_[root_].first_particle; p != kNone; p = particles_[p].next) {
          parent_states_.push_back(particles_[p].state);
        }
      }
    }
    if (child == kNone) {
      child = static_cast<std::uint32_t>(nodes_.size());
      nodes_.push_back(Node{});
    } else {
      us.reused_child = true;
    }
    root_ = child;
    root_initial_ = false;
    compact();
    const std::uint32_t have = nodes_[root_].num_particles;
    if (have < params_.min_particles) {
      scratch_states_.clear();
      replenish_particles(*model_, std::span<const State>(parent_states_), a, obs, params_.min_particles - have,
                          params_.max_replenish_attempts, rng_, scratch_states_);
      for (auto& s : scratch_states_) add_particle(root_, s);
      us.added_particles = scratch_states_.size();
    }
    us.particles = nodes_[root_].num_particles;
    us.status = belief_status(us.particles, params_.min_particles, us.added_particles);
    us.time_ms = clock.elapsed_ms();
    return us;
  }

 private:
  friend class testing::PomcpInspector<M>;

  struct Node {
    std::uint32_t visits = 0;
    std::uint32_t first_action = kNone;
    std::uint32_t num_actions = 0;
    std::uint32_t first_particle = kNone;
    std::uint32_t num_particles = 0;
  };
  struct ActionStat {
    double q = 0.0;
    std::uint32_t n = 0;
    std::uint32_t first_edge = kNone;
    Action action = kNoAction;
  };
  struct Edge {
    std::uint64_t key;
    std::uint32_t child;
    std::uint32_t next;
  };
  struct Particle {
    State state;
    std::uint32_t next;
  };
  struct PathStep {
    std::uint32_t ai;
    std::uint32_t node;
    double reward;
  };
  /// Q(b, a) of an action.
  struct MeanQ {
    double operator()(const ActionStat& s) const { return s.q; }
  };

  void add_particle(std::uint32_t node, const State& s) {
    particles_.push_back(Particle{s, nodes_[node].first_particle});
    nodes_[node].first_particle = static_cast<std::uint32_t>(particles_.size() - 1);
    ++nodes_[node].num_particles;
  }

  bool expand(std::uint32_t node, const State& s) {
    if (nodes_[node].first_action != kNone) return nodes_[node].num_actions > 0;
    legal_.clear();
    model_->legal_actions(s, legal_);
    if (legal_.overflowed()) throw Error("model gave more than kMaxActions legal actions");
    const auto first = static_cast<std::uint32_t>(actions_.size());
    for (Action a : legal_) actions_.push_back(ActionStat{0.0, 0, kNone, a});
    nodes_[node].first_action = first;
    nodes_[node].num_actions = static_cast<std::uint32_t>(legal_.size());
    return !legal_.empty();
  }

  std::uint32_t select(std::uint32_t node) {
    const Node& nd = nodes_[node];
    return select_ucb1(actions_.data() + nd.first_action, nd.num_actions, nd.visits, params_.ucb_c, rng_, MeanQ{});
  }

  std::pair<std::uint32_t, bool> child_of(std::uint32_t ai, std::uint64_t key) {
    for (std::uint32_t e = actions_[ai].first_edge; e != kNone; e = edges_[e].next) {
      if (edges_[e].key == key) return {edges_[e].child, false};
    }
    const auto child = static_cast<std::uint32_t>(nodes_.size());
    nodes_.push_back(Node{});
    edges_.push_back(Edge{key, child, actions_[ai].first_edge});
    actions_[ai].first_edge = static_cast<std::uint32_t>(edges_.size() - 1);
    return {child, true};
  }

  void simulate(State s) {
    path_.clear();
    std::uint32_t node = root_;
    std::uint32_t depth = 0;
    double leaf = 0.0;
    for (;;) {
      max_depth_seen_ = std::max(max_depth_seen_, depth);
      if (depth >= params_.max_depth || !expand(node, s)) break;
      const std::uint32_t ai = nodes_[node].first_action + select(node);
      auto st = model_->step(s, actions_[ai].action, rng_);
      path_.push_back(PathStep{ai, node, st.reward});
      if (st.terminal) break;
      const auto [child, created] = child_of(ai, model_->obs_key(st.observation));
      if (depth == 0) add_particle(child, st.next);
      if (created) {
        max_depth_seen_ = std::max(max_depth_seen_, depth + 1);
        leaf = leaf_(st.next, depth + 1, rng_);
        break;
      }
      s = std::move(st.next);
      node = child;
      ++depth;
    }
    double ret = leaf;
    for (std::size_t i = path_.size(); i-- > 0;) {
      ret = path_[i].reward + gamma_ * ret;
      ActionStat& as = actions_[path_[i].ai];
      ++as.n;
      ++nodes_[path_[i].node].visits;
      as.q += (ret - as.q) / static_cast<double>(as.n);
    }
  }

  /// Keeps only the subtree of the root (and the root's particles).
  void compact() {
    std::vector<Node> nn;
    std::vector<ActionStat> na;
    std::vector<Edge> ne;
    std::vector<Particle> np;
    std::vector<std::uint32_t> order{root_};
    nn.push_back(nodes_[root_]);
    for (std::size_t q = 0; q < order.size(); ++q) {
      const Node& od = nodes_[order[q]];
      nn[q].first_particle = kNone;
      nn[q].num_particles = 0;
      if (od.first_action == kNone) continue;
      nn[q].first_action = static_cast<std::uint32_t>(na.size());
      for (std::uint32_t k = 0; k < od.num_actions; ++k) {
        ActionStat as = actions_[od.first_action + k];
        const std::uint32_t old_first = as.first_edge;
        as.first_edge = kNone;
        const auto ai = static_cast<std::uint32_t>(na.size());
        na.push_back(as);
        std::uint32_t prev = kNone;
        for (std::uint32_t e = old_first; e != kNone; e = edges_[e].next) {
          const auto nei = static_cast<std::uint32_t>(ne.size());
          const auto nc = static_cast<std::uint32_t>(nn.size());
          order.push_back(edges_[e].child);
          nn.push_back(nodes_[edges_[e].child]);
          ne.push_back(Edge{edges_[e].key, nc, kNone});
          if (prev == kNone) {
            na[ai].first_edge = nei;
          } else {
            ne[prev].next = nei;
          }
          prev = nei;
        }
      }
    }
    // The root's particles, in their original order.
    std::uint32_t count = 0;
    for (std::uint32_t p = nodes_[root_].first_particle; p != kNone; p = particles_[p].next) {
      np.push_back(Particle{particles_[p].state, count == 0 ? kNone : count - 1});
      ++count;
    }
    nn[0].first_particle = count == 0 ? kNone : count - 1;
    nn[0].num_particles = count;
    nodes_.swap(nn);
    actions_.swap(na);
    edges_.swap(ne);
    particles_.swap(np);
    root_ = 0;
  }

  [[nodiscard]] Action recommend() const {
    const Node& nd = nodes_[root_];
    if (nd.first_action == kNone || nd.num_actions == 0) return kNoAction;
    const ActionStat* as = actions_.data() + nd.first_action;
    return as[recommended_index(as, nd.num_actions, params_.recommendation, MeanQ{})].action;
  }

  [[nodiscard]] double root_value() const {
    const Node& nd = nodes_[root_];
    double best = 0.0;
    bool any = false;
    for (std::uint32_t k = 0; nd.first_action != kNone && k < nd.num_actions; ++k) {
      const ActionStat& as = actions_[nd.first_action + k];
      if (as.n == 0) continue;
      if (!any || as.q > best) best = as.q;
      any = true;
    }
    return best;
  }
  /// Root action statistics: (action, visits, mean return).
  [[nodiscard]] std::vector<ActionValue> root_actions() const {
    std::vector<ActionValue> out;
    const Node& nd = nodes_[root_];
    for (std::uint32_t k = 0; nd.first_action != kNone && k < nd.num_actions; ++k) {
      const ActionStat& as = actions_[nd.first_action + k];
      out.push_back(ActionValue{as.action, as.n, as.q});
    }
    return out;
  }
  [[nodiscard]] std::uint64_t memory_bytes() const {
    return nodes_.capacity() * sizeof(Node) + actions_.capacity() * sizeof(ActionStat) +
           edges_.capacity() * sizeof(Edge) + particles_.capacity() * sizeof(Particle) +
           path_.capacity() * sizeof(PathStep) +
           (root_particles_.capacity() + parent_states_.capacity() + scratch_states_.capacity()) * sizeof(State);
  }

  void fill_stats(SearchStats& st, std::uint64_t iterations, double ms) const {
    // POMCP stores one tree step per node below the root (plus the depth-1 particles).
    fill_storage_stats(st, iterations, nodes_.size(), nodes_.size() + particles_.size(), memory_bytes());
    st.max_depth = max_depth_seen_;
    st.time_ms = ms;
    st.root_value = root_value();
    st.root_actions = root_actions();
  }

  const M* model_;
  PomcpParams params_;
  double gamma_;
  Rng rng_;
  LeafEvaluator<M> leaf_;
  std::vector<Node> nodes_;
  std::vector<ActionStat> actions_;
  std::vector<Edge> edges_;
  std::vector<Particle> particles_;
  std::vector<PathStep> path_;
  std::vector<State> root_particles_;
  std::vector<State> parent_states_;
  std::vector<State> scratch_states_;
  ActionList legal_;
  std::uint32_t root_ = 0;
  std::uint32_t max_depth_seen_ = 0;
  bool root_initial_ = true;
};

}  // namespace ctp::pomdp
