#pragma once
/// The model interface of the online POMDP solvers (ABT and POMCP). A model is any type that
/// satisfies the concept `Model` below; the solvers are templates over it, so the inner loop makes
/// no virtual call. The solver library knows nothing of any particular problem.
///
/// Required:
///   using State = ...;                      // a small copyable value type
///   using Observation = ...;                // a copyable value type
///   State sample_initial(Rng&) const;       // a sample of the initial belief
///   StepResult<State, Observation> step(const State&, Action, Rng&) const;   // generative step
///   void legal_actions(const State&, ActionList& out) const;   // see below
///   double discount() const;                // in (0, 1]
///   std::uint64_t obs_key(const Observation&) const;   // branching key of an observation
///
/// `legal_actions` may depend only on the fully observed part of the state: a belief node asks it
/// once, with the first state that reaches the node, and uses the answer for every particle of the
/// node. It must produce between 1 and kMaxActions distinct action ids, each below kMaxActionId.
///
/// `obs_key` maps an observation to the key that selects the child belief node: exact for
/// discrete observations, a discretisation (cell index) for continuous ones. Two observations with
/// the same key are treated as the same branch.
///
/// Optional (detected at compile time, see the concepts below):
///   double heuristic(const State&) const;                // leaf value used instead of a rollout
///   Action rollout_action(const State&, Rng&) const;     // rollout policy (default: uniform legal)
///   void generate_particles(std::span<const State> parent, Action, const Observation&,
///                           std::size_t count, Rng&, std::vector<State>& out) const;
///       // appends up to `count` particles of the child belief after a real step (default:
///       // bounded rejection sampling from the parent's particles)
///   Per-node data (TAPIR's "historical data"), used by ABT:
///     using NodeData = ...;                               // small copyable value type
///     NodeData root_data() const;                         // data of the initial belief's node
///     NodeData child_data(const NodeData&, Action, const Observation&) const;
///   a deterministic summary of the action-observation history that leads to a node (e.g. the
///   posterior of what the agent cannot see). With it, optionally:
///     void node_actions(const NodeData&, const State&, ActionList& out) const;
///         // the actions searched at the node (instead of legal_actions), e.g. preferred actions
///     double node_heuristic(const State&, const NodeData&) const;
///         // leaf value that may depend on the history (instead of heuristic)
///   Split step, used by ABT to repair histories after a model change:
///     State next_state(const State&, Action, Rng&) const;
///     Observation observation(const State& s, Action, const State& next, Rng&) const;
///     double reward(const State& s, Action, const State& next) const;
///     bool is_terminal(const State&) const;
///   with `bool operator==(const State&, const State&)`. A model that has it must make `step`
///   the composition of these four, drawing random numbers in the same order.

#include <array>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "ctp/pomdp/rng.h"

namespace ctp::pomdp {

/// An action is a small integer id chosen by the model.
using Action = std::uint32_t;
/// Largest number of legal actions at one belief node, and bound on action ids.
inline constexpr std::size_t kMaxActions = 64;
inline constexpr Action kMaxActionId = 1U << 15U;
/// "No action" (e.g. the search could not run).
inline constexpr Action kNoAction = 0xffffffffU;

/// A fixed-capacity list of actions: no heap allocation.
class ActionList {
 public:
  /// Precondition: size() < kMaxActions (checked by the solvers when they consume the list).
  constexpr void push_back(Action a) noexcept {
    if (n_ < kMaxActions) a_[n_] = a;
    ++n_;
  }
  constexpr void clear() noexcept { n_ = 0; }
  /// Number of actions pushed (may exceed kMaxActions if the model broke the precondition).
  [[nodiscard]] constexpr std::size_t size() const noexcept { return n_; }
  [[nodiscard]] constexpr bool empty() const noexcept { return n_ == 0; }
  [[nodiscard]] constexpr bool overflowed() const noexcept { return n_ > kMaxActions; }
  constexpr Action operator[](std::size_t i) const noexcept { return a_[i]; }
  [[nodiscard]] constexpr const Action* begin() const noexcept { return a_.data(); }
  [[nodiscard]] constexpr const Action* end() const noexcept { return a_.data() + (n_ < kMaxActions ? n_ : kMaxActions); }
  [[nodiscard]] constexpr bool contains(Action a) const noexcept {
    for (Action b : *this) {
      if (b == a) return true;
    }
    return false;
  }

 private:
  std::array<Action, kMaxActions> a_{};
  std::size_t n_ = 0;
};

/// Result of one generative step.
template <class State, class Observation>
struct StepResult {
  State next;
  Observation observation;
  double reward = 0.0;
  bool terminal = false;
};

/// What a model change affects, per state (bit mask), for ABT's history repair.
enum ChangeFlag : std::uint32_t {
  kChangeNone = 0,
  kChangeReward = 1U << 0U,       ///< reward of transitions from or into the state
  kChangeTransition = 1U << 1U,   ///< next-state distribution from the state (or terminality)
  kChangeObservation = 1U << 2U,  ///< observation of transitions from or into the state
  kChangeHeuristic = 1U << 3U,    ///< leaf heuristic of the state
};
using ChangeMask = std::uint32_t;

template <class M>
concept Model = requires(const M& m, const typename M::State& s, Action a, Rng& rng,
                         const typename M::Observation& o, ActionList& out) {
  requires std::copyable<typename M::State>;
  requires std::copyable<typename M::Observation>;
  { m.sample_initial(rng) } -> std::same_as<typename M::State>;
  { m.step(s, a, rng) } -> std::same_as<StepResult<typename M::State, typename M::Observation>>;
  { m.legal_actions(s, out) } -> std::same_as<void>;
  { m.discount() } -> std::convertible_to<double>;
  { m.obs_key(o) } -> std::same_as<std::uint64_t>;
};

template <class M>
concept HasHeuristic = Model<M> && requires(const M& m, const typename M::State& s) {
  { m.heuristic(s) } -> std::convertible_to<double>;
};

template <class M>
concept HasRolloutPolicy = Model<M> && requires(const M& m, const typename M::State& s, Rng& rng) {
  { m.rollout_action(s, rng) } -> std::same_as<Action>;
};

template <class M>
concept HasParticleGenerator =
    Model<M> && requires(const M& m, std::span<const typename M::State> parent, Action a,
                         const typename M::Observation& o, std::size_t count, Rng& rng,
                         std::vector<typename M::State>& out) {
      { m.generate_particles(parent, a, o, count, rng, out) } -> std::same_as<void>;
    };

template <class M>
concept HasNodeData = Model<M> && requires(const M& m, const typename M::NodeData& d, Action a,
                                          const typename M::Observation& o) {
  requires std::copyable<typename M::NodeData>;
  { m.root_data() } -> std::same_as<typename M::NodeData>;
  { m.child_data(d, a, o) } -> std::same_as<typename M::NodeData>;
};

/// The model's per-node data type (HasNodeData), or an empty type.
struct NoNodeData {};
template <class M>
struct NodeDataOf {
  using type = NoNodeData;
};
template <HasNodeData M>
struct NodeDataOf<M> {
  using type = typename M::NodeData;
};

template <class M>
concept HasNodeActions = HasNodeData<M> && requires(const M& m, const typename M::NodeData& d,
                                                   const typename M::State& s, ActionList& out) {
  { m.node_actions(d, s, out) } -> std::same_as<void>;
};

template <class M>
concept HasNodeHeuristic = HasNodeData<M> && requires(const M& m, const typename M::NodeData& d,
                                                     const typename M::State& s) {
  { m.node_heuristic(s, d) } -> std::convertible_to<double>;
};

template <class M>
concept HasSplitStep = Model<M> && std::equality_comparable<typename M::State> &&
                       requires(const M& m, const typename M::State& s, Action a, Rng& rng) {
                         { m.next_state(s, a, rng) } -> std::same_as<typename M::State>;
                         { m.observation(s, a, s, rng) } -> std::same_as<typename M::Observation>;
                         { m.reward(s, a, s) } -> std::convertible_to<double>;
                         { m.is_terminal(s) } -> std::same_as<bool>;
                       };

}  // namespace ctp::pomdp
