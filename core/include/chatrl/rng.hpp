// SPDX-License-Identifier: MIT
// rng.hpp: PCG32 (O'Neill 2014, pcg32_random_r: 64-bit LCG state, XSH-RR output), the only source of
// randomness in chatrl. Specified to the bit, so every target draws the same stream for the same
// (seed, stream); the <random> distributions are not used because their output differs between
// standard libraries. below(n) is unbiased (Lemire's multiply-shift with rejection); uniform01 gives the
// top bits as a fraction in [0, 1). Cost: one 64-bit multiply-add per 32-bit draw; 16 bytes of state.
#pragma once

#include "chatrl/fixed.hpp"

#include <cstdint>
#include <type_traits>

namespace chatrl {

class Pcg32 {
 public:
  static constexpr std::uint64_t MULTIPLIER = 6364136223846793005ULL;

  /// Seeding as pcg32_srandom_r(seed, stream): distinct streams give independent sequences.
  constexpr explicit Pcg32(std::uint64_t seed = 0x853c49e6748fea9bULL, std::uint64_t stream = 0xda3e39cb94b95bdbULL) noexcept
      : state_(0), inc_((stream << 1) | 1U) {
    next_u32();
    state_ += seed;
    next_u32();
  }

  constexpr std::uint32_t next_u32() noexcept {
    const std::uint64_t old = state_;
    state_ = old * MULTIPLIER + inc_;
    const auto xorshifted = static_cast<std::uint32_t>(((old >> 18U) ^ old) >> 27U);
    const auto rot = static_cast<std::uint32_t>(old >> 59U);
    return (xorshifted >> rot) | (xorshifted << ((0U - rot) & 31U));
  }

  /// Uniform integer in [0, n), unbiased; n == 0 gives 0.
  constexpr std::uint32_t below(std::uint32_t n) noexcept {
    if (n == 0) return 0;
    std::uint64_t m = std::uint64_t{next_u32()} * n;
    auto low = static_cast<std::uint32_t>(m);
    if (low < n) {
      const std::uint32_t threshold = (0U - n) % n;
      while (low < threshold) {
        m = std::uint64_t{next_u32()} * n;
        low = static_cast<std::uint32_t>(m);
      }
    }
    return static_cast<std::uint32_t>(m >> 32U);
  }

  /// Uniform in [0, 1): for Fixed, the top FRAC_BITS bits of one draw; for other scalars, the top 24 bits
  /// (exact in float and double).
  template <class S>
  constexpr S uniform01() noexcept {
    const std::uint32_t u = next_u32();
    if constexpr (is_fixed_v<S>) {
      static_assert(S::FRAC_BITS <= 31 && S::INT_BITS >= 1, "uniform01 needs a format that holds 1");
      return S::from_raw(static_cast<typename S::rep>(u >> (32 - S::FRAC_BITS)));
    } else {
      return S::from_ratio(static_cast<std::int64_t>(u >> 8U), std::int64_t{1} << 24);
    }
  }

  /// Uniform in [lo, hi).
  template <class S>
  constexpr S uniform(S lo, S hi) noexcept {
    return lo + (hi - lo) * uniform01<S>();
  }

  /// True with probability p (p <= 0 never, p >= 1 always).
  template <class S>
  constexpr bool bernoulli(S p) noexcept {
    return uniform01<S>() < p;
  }

  constexpr std::uint64_t state() const noexcept { return state_; }

 private:
  std::uint64_t state_;
  std::uint64_t inc_;
};

}  // namespace chatrl
