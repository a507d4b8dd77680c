#pragma once
/// Particle replenishment after a real step, and the resulting belief status, shared by ABT and
/// POMCP.

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "ctp/pomdp/model.h"
#include "ctp/pomdp/rng.h"
#include "ctp/pomdp/search_types.h"

namespace ctp::pomdp {

/// Appends up to `count` particles of the belief that follows `parent` after action `a` and
/// observation `obs`: first from the model's particle generator (if it has one), then by
/// rejection sampling — draw a parent particle, step it, keep the next state if it is not
/// terminal and its observation has the same key — for at most `max_attempts` draws.
/// Returns the number of particles appended. `parent` must not be empty.
template <Model M>
std::size_t replenish_particles(const M& model, std::span<const typename M::State> parent, Action a,
                                const typename M::Observation& obs, std::size_t count,
                                std::uint32_t max_attempts, Rng& rng, std::vector<typename M::State>& out) {
  if (parent.empty() || count == 0) return 0;
  const std::size_t before = out.size();
  if constexpr (HasParticleGenerator<M>) {
    model.generate_particles(parent, a, obs, count, rng, out);
    if (out.size() - before > count) out.resize(before + count);
  }
  const std::uint64_t key = model.obs_key(obs);
  const auto n = static_cast<std::uint32_t>(parent.size());
  for (std::uint32_t attempt = 0; attempt < max_attempts && out.size() - before < count; ++attempt) {
    const auto& s = parent[rng.below(n)];
    auto st = model.step(s, a, rng);
    if (!st.terminal && model.obs_key(st.observation) == key) out.push_back(std::move(st.next));
  }
  return out.size() - before;
}

/// The status of a belief of `particles` particles after a step whose replenishment added `added`
/// of them, for a solver that replenishes up to `min_particles`.
[[nodiscard]] inline BeliefStatus belief_status(std::size_t particles, std::size_t min_particles, std::size_t added) {
  if (particles == 0) return BeliefStatus::kDepleted;
  if (particles < min_particles) return BeliefStatus::kLowParticles;
  return added > 0 ? BeliefStatus::kReplenished : BeliefStatus::kOk;
}

}  // namespace ctp::pomdp
