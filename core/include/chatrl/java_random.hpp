// SPDX-License-Identifier: MIT
// java_random.hpp: java.util.Random bit for bit, for reproducing Java programs' random streams exactly (MarioAI's
// level generator, Weka's EM). Header-only, no heap, integer arithmetic only. chatrl's own randomness is Pcg32
// (rng.hpp); this is for compatibility with a Java reference.
#pragma once

#include <cstdint>

namespace chatrl {

/// java.util.Random, bit for bit (research notes 6.1): the 48-bit LCG with multiplier 0x5DEECE66D and
/// addend 0xB, the scrambled seed, nextInt(n) with its power-of-two and rejection branches, nextBoolean, and
/// the integer part of nextGaussian (the polar method with its cached second value). Integers only (no
/// floating point, so it runs on the MCU path): Mario's level generator uses it so that level seed s is MarioAI's
/// level s, and chat-train's Weka EM port (tools/train/include/chatrl/train/em.hpp) adds nextDouble on top of it.
class JavaRandom {
 public:
  constexpr explicit JavaRandom(std::uint64_t seed = 0) noexcept { set_seed(seed); }
  constexpr void set_seed(std::uint64_t seed) noexcept {
    state_ = (seed ^ MULTIPLIER) & MASK;
    have_gaussian_ = false;
  }
  /// Random.next(bits): the top bits of the 48-bit state, as Java's signed int.
  constexpr std::int32_t next(std::int32_t bits) noexcept {
    state_ = (state_ * MULTIPLIER + ADDEND) & MASK;
    const std::uint64_t v = state_ >> static_cast<unsigned>(48 - bits);
    const std::uint32_t u = static_cast<std::uint32_t>(v);
    return u >= 0x80000000U ? static_cast<std::int32_t>(static_cast<std::int64_t>(u) - 0x100000000LL)
                            : static_cast<std::int32_t>(u);
  }
  /// Random.nextInt(bound), bound > 0.
  constexpr std::int32_t next_int(std::int32_t bound) noexcept {
    if ((bound & -bound) == bound)
      return static_cast<std::int32_t>((static_cast<std::int64_t>(bound) * next(31)) >> 31);
    std::int32_t bits = 0, val = 0;
    do {
      bits = next(31);
      val = bits % bound;
    } while (static_cast<std::int64_t>(bits) - val + (bound - 1) > 0x7fffffffLL);  // Java's int overflow test
    return val;
  }
  constexpr std::int32_t next_int() noexcept { return next(32); }
  constexpr bool next_boolean() noexcept { return next(1) != 0; }
  /// The 53 random bits of nextDouble (and of nextGaussian's draws): next(26) << 27 + next(27).
  constexpr std::int64_t next_53() noexcept {
    return (static_cast<std::int64_t>(next(26)) << 27) + static_cast<std::int64_t>(next(27));
  }
  /// (int) nextGaussian(), in integers only. The polar method draws v1, v2 = X / 2^52 - 1 (X of 53 bits)
  /// until s = v1^2 + v2^2 is in (0, 1) and returns v1 * m, caching v2 * m, with m = sqrt(-2 ln s / s). Their
  /// integer parts are k = max{k : k^2 <= 2 (v^2 / s) (-ln s)}, evaluated here in 64-bit fixed point (error
  /// about 2^-55, so a level differs from Java's only if a draw falls that close to an integer). The test
  /// 0 < s < 1 uses the exact s (Java's is the rounded double: they differ only within 2^-53 of 1).
  constexpr std::int32_t next_gaussian_int() noexcept {
    if (have_gaussian_) {
      have_gaussian_ = false;
      return cached_gaussian_;
    }
    U128 a2{}, b2{}, sum{};
    bool a_negative = false, b_negative = false;
    for (;;) {
      const std::int64_t a = next_53() - (std::int64_t{1} << 52), b = next_53() - (std::int64_t{1} << 52);
      a_negative = a < 0;
      b_negative = b < 0;
      a2 = square(a);
      b2 = square(b);
      sum = add(a2, b2);
      if (sum.hi >= (std::uint64_t{1} << 40) || (sum.hi == 0 && sum.lo == 0)) continue;  // s >= 1 or s == 0
      break;
    }
    const std::int32_t n = bit_length(sum);  // s = sum / 2^104, sum in [2^(n-1), 2^n)
    const std::uint64_t f = top64(sum, n);   // f / 2^63 = sum / 2^(n-1), in [1, 2)
    // -ln s = (105 - n) ln 2 - ln(f / 2^63), in Q56.
    const std::uint64_t minus_ln_s =
        static_cast<std::uint64_t>(105 - n) * LN2_Q56 - (ln_mantissa_q62(f) >> 6U);
    cached_gaussian_ = gaussian_part(b2, sum, n, minus_ln_s, b_negative);
    have_gaussian_ = true;
    return gaussian_part(a2, sum, n, minus_ln_s, a_negative);
  }

 private:
  static constexpr std::uint64_t MULTIPLIER = 0x5DEECE66DULL, ADDEND = 0xBULL, MASK = (std::uint64_t{1} << 48) - 1;
  static constexpr std::uint64_t LN2_Q56 = 49946518145322873ULL;  // ln 2 * 2^56

  struct U128 {
    std::uint64_t hi = 0, lo = 0;
  };
  static constexpr U128 mul(std::uint64_t x, std::uint64_t y) noexcept {
    const std::uint64_t x0 = x & 0xffffffffU, x1 = x >> 32U, y0 = y & 0xffffffffU, y1 = y >> 32U;
    const std::uint64_t p00 = x0 * y0, p01 = x0 * y1, p10 = x1 * y0, p11 = x1 * y1;
    const std::uint64_t mid = (p00 >> 32U) + (p01 & 0xffffffffU) + (p10 & 0xffffffffU);
    return U128{p11 + (p01 >> 32U) + (p10 >> 32U) + (mid >> 32U), (mid << 32U) | (p00 & 0xffffffffU)};
  }
  static constexpr U128 square(std::int64_t v) noexcept {
    const std::uint64_t m = v < 0 ? static_cast<std::uint64_t>(-v) : static_cast<std::uint64_t>(v);
    return mul(m, m);
  }
  static constexpr U128 add(U128 x, U128 y) noexcept {
    const std::uint64_t lo = x.lo + y.lo;
    return U128{x.hi + y.hi + (lo < x.lo ? 1U : 0U), lo};
  }
  static constexpr std::int32_t bit_length(U128 x) noexcept {
    std::int32_t n = 0;
    for (std::uint64_t w = x.hi; w != 0; w >>= 1U) ++n;
    if (n > 0) return n + 64;
    for (std::uint64_t w = x.lo; w != 0; w >>= 1U) ++n;
    return n;
  }
  /// The 64 bits of x below its top bit's position n - 1, as x * 2^(64 - n) (truncated).
  static constexpr std::uint64_t top64(U128 x, std::int32_t n) noexcept {
    if (n <= 64) return x.lo << static_cast<unsigned>(64 - n);
    const auto r = static_cast<unsigned>(n - 64);
    return (x.hi << (64U - r)) | (x.lo >> r);  // r in 1..40
  }
  /// floor(n * 2^bits / d) for n <= d, d > 0 (long division; 64-bit registers only).
  static constexpr std::uint64_t div_shift(std::uint64_t n, std::uint64_t d, std::int32_t bits) noexcept {
    if (n >= d) return std::uint64_t{1} << static_cast<unsigned>(bits);
    std::uint64_t q = 0, r = n;
    for (std::int32_t i = 0; i < bits; ++i) {
      const bool carry = (r >> 63U) != 0;
      r <<= 1U;
      q <<= 1U;
      if (carry || r >= d) {
        r -= d;
        q |= 1U;
      }
    }
    return q;
  }
  static constexpr std::uint64_t mul_shift62(std::uint64_t x, std::uint64_t y) noexcept {
    const U128 p = mul(x, y);
    return (p.hi << 2U) | (p.lo >> 62U);
  }
  /// ln(f / 2^63) for f in [2^63, 2^64), in Q62: 2 atanh z with z = (f - 2^63) / (f + 2^63) < 1/3.
  static constexpr std::uint64_t ln_mantissa_q62(std::uint64_t f) noexcept {
    const std::uint64_t z = div_shift((f - (std::uint64_t{1} << 63)) >> 1U, (f >> 1U) + (std::uint64_t{1} << 62), 62);
    const std::uint64_t z2 = mul_shift62(z, z);
    std::uint64_t term = z, sum = 0;
    for (std::uint64_t k = 1; term != 0; k += 2) {
      sum += term / k;
      term = mul_shift62(term, z2);
    }
    return 2 * sum;
  }
  /// trunc(v * m) from v^2 (as a 128-bit square of the 53-bit draw), the sum of both squares (bit length n)
  /// and -ln s in Q56: |k| = max{k : k^2 <= 2 (v^2 / sum) (-ln s)}.
  static constexpr std::int32_t gaussian_part(U128 v2, U128 sum, std::int32_t n, std::uint64_t minus_ln_s,
                                              bool negative) noexcept {
    const auto drop = static_cast<unsigned>(n > 64 ? n - 64 : 0);  // v2 <= sum: both fit 64 bits after this
    const std::uint64_t v = drop == 0 ? v2.lo : (v2.hi << (64U - drop)) | (v2.lo >> drop);
    const std::uint64_t d = drop == 0 ? sum.lo : (sum.hi << (64U - drop)) | (sum.lo >> drop);
    const std::uint64_t ratio = div_shift(v, d, 62);                  // v^2 / s in Q62, <= 1
    const std::uint64_t q = 2 * mul_shift62(ratio, minus_ln_s);       // v^2 (-2 ln s) / s in Q56, < 1.13 x 2^63 (unsigned: no overflow)
    std::int32_t k = 0;
    while (k < 12 && (static_cast<std::uint64_t>((k + 1) * (k + 1)) << 56U) <= q) ++k;
    return negative ? -k : k;
  }

  std::uint64_t state_ = 0;
  bool have_gaussian_ = false;
  std::int32_t cached_gaussian_ = 0;
};

}  // namespace chatrl
