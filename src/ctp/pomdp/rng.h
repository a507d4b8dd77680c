#pragma once
/// Random numbers for the solvers and models: a small, fast generator that is always passed in
/// explicitly and seeded by the caller (there is no global generator anywhere in ctp_pomdp).

#include <cstdint>
#include <limits>

namespace ctp::pomdp {

/// SplitMix64 step (Steele, Lea & Flood 2014): used to expand one seed into a full state.
constexpr std::uint64_t splitmix64(std::uint64_t& x) noexcept {
  std::uint64_t z = (x += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30U)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27U)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31U);
}

/// xoshiro256** (Blackman & Vigna 2018). Satisfies std::uniform_random_bit_generator, but the
/// helpers below are preferred: they give the same numbers on every standard library, so the same
/// seed gives bit-identical results everywhere.
class Rng {
 public:
  using result_type = std::uint64_t;

  /// Any seed is valid (including 0); equal seeds give equal sequences.
  explicit constexpr Rng(std::uint64_t seed = 0) noexcept { reseed(seed); }

  constexpr void reseed(std::uint64_t seed) noexcept {
    std::uint64_t x = seed;
    for (auto& w : s_) w = splitmix64(x);
  }

  static constexpr result_type min() noexcept { return 0; }
  static constexpr result_type max() noexcept { return std::numeric_limits<result_type>::max(); }

  constexpr result_type operator()() noexcept {
    const std::uint64_t result = rotl(s_[1] * 5U, 7) * 9U;
    const std::uint64_t t = s_[1] << 17U;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }

  /// Uniform double in [0, 1) with 53 random bits.
  constexpr double uniform() noexcept { return static_cast<double>((*this)() >> 11U) * 0x1.0p-53; }

  /// Uniform integer in [0, n). Precondition: n > 0. Unbiased (Lemire's multiply-and-reject).
  constexpr std::uint32_t below(std::uint32_t n) noexcept {
    std::uint64_t m = ((*this)() >> 32U) * n;
    auto low = static_cast<std::uint32_t>(m);
    if (low < n) {
      const std::uint32_t threshold = (0U - n) % n;
      while (low < threshold) {
        m = ((*this)() >> 32U) * n;
        low = static_cast<std::uint32_t>(m);
      }
    }
    return static_cast<std::uint32_t>(m >> 32U);
  }

  /// True with probability p (p <= 0: never, p >= 1: always).
  constexpr bool bernoulli(double p) noexcept { return uniform() < p; }

  /// A new generator whose stream is derived from (and independent in practice of) this one.
  constexpr Rng split() noexcept { return Rng((*this)()); }

 private:
  static constexpr std::uint64_t rotl(std::uint64_t x, int k) noexcept {
    return (x << static_cast<unsigned>(k)) | (x >> static_cast<unsigned>(64 - k));
  }
  std::uint64_t s_[4]{};
};

}  // namespace ctp::pomdp
