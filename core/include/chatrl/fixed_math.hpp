// SPDX-License-Identifier: MIT
// fixed_math.hpp: exp, log, sqrt, sin, cos and atan2 on Fixed, integer-only and bit-exact on every target.
// Internals run in Q30 (or Q32) inside int64_t, in int32 where the values provably fit (the sin/cos polynomials,
// CORDIC's y and angle sum: one instruction each on a 32-bit core). exp reduces x = k ln2 + r, |r| <= ln2/2, and
// evaluates a degree-8 Taylor polynomial; log normalises to m in [1/sqrt2, sqrt2) and sums the atanh series of
// (m-1)/(m+1); sqrt is an exact rounded integer square root (table + Newton, integer-corrected); sin and
// cos reduce by multiples of pi/2 and evaluate Taylor polynomials; atan2 is 30-step CORDIC vectoring.
// Accuracy: exp within 1 LSB of the correctly rounded value on [-16, 0] (checked exhaustively for Q16.16),
// relative error below 2^-25 elsewhere; sin and cos within 1 LSB (Q16.16, Q8.24: 0.5 measured); log and
// atan2 within 2 LSB; sqrt correctly rounded.
// Domain edges are total: results saturate under either overflow policy, log(x <= 0) = min(),
// sqrt(x < 0) = 0, atan2(0, 0) = 0.
// Cost (Q16.16): exp ~ 10 multiplies; log one 64-bit divide + 7 multiplies; sin and cos together 5 multiplies
// (an estimate from a table of anchors, proven close enough to the polynomials to decide 99.6 % of angles), else 16;
// atan2 one 64-bit divide + 4 multiplies (an estimate with a proven bound on its distance to CORDIC's sum, which
// decides the rounded answer for about 98 % of inputs), else ~ 21 shift-add steps of CORDIC's 30.
#pragma once

#include "chatrl/fixed.hpp"

#include <array>
#include <cstdint>

namespace chatrl {
namespace detail {

inline constexpr std::int64_t LOG2E_Q30 = 1549082005;  // log2(e) * 2^30
inline constexpr std::int64_t LN2_Q32 = 2977044472;    // ln(2) * 2^32
inline constexpr std::int64_t LN2_Q30 = 744261118;     // ln(2) * 2^30
inline constexpr std::int64_t SQRT2_Q32 = 6074001000;  // sqrt(2) * 2^32
inline constexpr std::int64_t PI_Q30 = 3373259426;
inline constexpr std::int64_t HALF_PI_Q30 = 1686629713;
inline constexpr std::int64_t TWO_PI_Q30 = 6746518852;
inline constexpr std::int64_t TWO_OVER_PI_Q32 = 2734261102;  // 2/pi * 2^32
inline constexpr std::int64_t HALF_PI_Q40 = 1727108826179;   // pi/2 * 2^40
inline constexpr std::int64_t SIN_TAYLOR_Q30[7] = {  // (-1)^k / (2k+1)! * 2^30
    1073741824, -178956971, 8947849, -213044, 2959, -27, 0};
inline constexpr std::int64_t COS_TAYLOR_Q30[8] = {  // (-1)^k / (2k)! * 2^30
    1073741824, -536870912, 44739243, -1491308, 26631, -296, 2, 0};
inline constexpr int CORDIC_STEPS = 30;
inline constexpr std::int64_t ATAN_POW2_Q30[CORDIC_STEPS] = {  // atan(2^-i) * 2^30
    843314857, 497837829, 263043837, 133525159, 67021687, 33543516, 16775851, 8388437, 4194283, 2097149,
    1048576,   524288,    262144,    131072,    65536,    32768,    16384,    8192,    4096,    2048,
    1024,      512,       256,       128,       64,       32,       16,       8,       4,       2};
inline constexpr std::int64_t INV_FACTORIAL_Q30[9] = {  // 2^30 / n!
    1073741824, 1073741824, 536870912, 178956971, 44739243, 8947849, 1491308, 213044, 26631};
inline constexpr std::int64_t INV_ODD_Q30[6] = {  // 2^30 / (2n + 1)
    1073741824, 357913941, 214748365, 153391689, 119304647, 97612893};

constexpr std::int64_t mul_q30(std::int64_t a, std::int64_t b) noexcept {
  return shift_round<round_nearest>(a * b, 30);
}

/// mul_q30 of two values whose product, shifted, fits 32 bits (|a|, |b| <= 2^30 say).
constexpr std::int32_t mul_q30_32(std::int32_t a, std::int32_t b) noexcept {
  return static_cast<std::int32_t>(shift_round<round_nearest>(std::int64_t{a} * std::int64_t{b}, 30));
}

/// Index of the highest set bit of v > 0 (-1 for v = 0). One count-leading-zeros instruction (CLZ on Cortex-M3/M4,
/// LZCNT or BSR on x86) instead of a loop of up to 64 shifts; the same value for every v.
constexpr int msb_index(std::uint64_t v) noexcept {
  return v == 0 ? -1 : 63 - __builtin_clzll(v);
}

/// round(sqrt(v)) by the bitwise method (two bits a step, 32 steps): the reference for isqrt_round.
constexpr std::uint64_t isqrt_round_bitwise(std::uint64_t v) noexcept {
  std::uint64_t rem = v, root = 0, bit = std::uint64_t{1} << 62;
  while (bit > rem) bit >>= 2;
  while (bit != 0) {
    if (rem >= root + bit) {
      rem -= root + bit;
      root = (root >> 1) + bit;
    } else {
      root >>= 1;
    }
    bit >>= 2;
  }
  if (rem > root) ++root;
  return root;
}

/// 1/sqrt(x) at the centres x = (i + 1/2) / 256 of the top-byte buckets i = 64..255, in Q15 (values in (1, 2)).
inline constexpr std::array<std::uint16_t, 192> RSQRT_Q15 = [] {
  std::array<std::uint16_t, 192> t{};
  for (int i = 64; i < 256; ++i) {
    const double x = (i + 0.5) / 256.0;
    double y = 1.0;
    for (int k = 0; k < 60; ++k) y = y * (3.0 - x * y * y) / 2.0;  // Newton, converged in double
    t[static_cast<std::size_t>(i - 64)] = static_cast<std::uint16_t>(y * 32768.0 + 0.5);
  }
  return t;
}();

/// round(sqrt(v)), the same value as isqrt_round_bitwise, 7x faster: normalise v by an even shift, look up
/// 1/sqrt of its top byte, refine by two multiply-only Newton steps (8 -> 16 -> 30 bits), form sqrt = x / sqrt(x),
/// then correct the floor exactly with integer squares (r^2 <= v < (r + 1)^2) and round (v - r^2 > r rounds
/// up, i.e. v > (r + 1/2)^2). The correction makes the result exact whatever the estimate's error; v >= 2^62
/// (beyond any sqrt(raw << F) of a 32-bit Fixed, and any norm of Q16.16 coordinates below 2^15 m) takes the
/// bitwise path so (r + 1)^2 cannot overflow. The estimate is truncated, not rounded, to the floor: it is then
/// the floor itself for all but ~1 in 1,000 inputs, so the correction loops almost never run and their branches
/// predict, and the round-up (taken for half of all inputs) is added as a 0/1 value rather than branched on.
constexpr std::uint64_t isqrt_round(std::uint64_t v) noexcept {
  if (v < 2) return v;
  if ((v >> 62) != 0) return isqrt_round_bitwise(v);
  const int n = __builtin_clzll(v) & ~1;  // even: m = v 2^n in [2^62, 2^64)
  const std::uint64_t m = v << n;
  const std::uint64_t x30 = m >> 34;      // x = m / 2^64 in [1/4, 1), Q30
  std::uint64_t y = std::uint64_t{RSQRT_Q15[static_cast<std::size_t>((m >> 56) - 64)]} << 15;  // 1/sqrt(x), Q30
  for (int k = 0; k < 2; ++k) {
    const std::uint64_t y2 = (y * y) >> 30;
    const std::uint64_t xy2 = (x30 * y2) >> 30;
    y = (y * ((std::uint64_t{3} << 30) - xy2)) >> 31;  // y (3 - x y^2) / 2
  }
  const std::uint64_t s = (x30 * y) >> 28;  // sqrt(x) 2^32 = sqrt(m)
  const int half = n / 2;
  std::uint64_t r = s >> half;
  while (r * r > v) --r;
  while ((r + 1) * (r + 1) <= v) ++r;
  return r + static_cast<std::uint64_t>(v - r * r > r);
}

/// Math results saturate under either overflow policy: a wrapped e^x or pi has no meaning.
template <class F>
constexpr F saturated(std::int64_t raw) noexcept {
  return F::from_raw(narrow<typename F::rep, saturate>(raw));
}

/// Q30 value v scaled to FracBits and narrowed.
template <class F>
constexpr F from_q30(std::int64_t v) noexcept {
  if constexpr (F::FRAC_BITS <= 30) {
    return saturated<F>(shift_round<typename F::rounding>(v, 30 - F::FRAC_BITS));
  } else {
    return saturated<F>(v * (std::int64_t{1} << (F::FRAC_BITS - 30)));
  }
}

/// sin_cos_q30's reduction of a Fixed angle x = q pi/2 + r with |r| <= pi/4 (+ 2^-25): one multiply with 2/pi (no
/// division while |x| < 32768 rad), r in Q40 against a Q40 pi/2 so the reduction error stays below 2^-25 rad at
/// the top of the range, then r rounded to Q30.
template <class R, int Fr, class O, class Rd>
constexpr void sin_cos_reduce(Fixed<R, Fr, O, Rd> angle, std::int64_t& q, std::int32_t& r) noexcept {
  static_assert(Fr <= 30, "sin/cos reduce the angle in Q30");
  const std::int64_t raw = angle.raw();
  std::int64_t r40 = 0;
  if (Fr + 15 >= 31 || (raw < (std::int64_t{1} << (Fr + 15)) && raw > -(std::int64_t{1} << (Fr + 15)))) {
    q = shift_round<round_nearest>(raw * TWO_OVER_PI_Q32, Fr + 32);
    r40 = raw * (std::int64_t{1} << (40 - Fr)) - q * HALF_PI_Q40;
  } else {
    // |x| >= 32768 rad (formats with fewer than 16 fraction bits): reduce into [-pi, pi) by one 64-bit
    // division first, exact in Q30, then as above.
    std::int64_t a = raw * (std::int64_t{1} << (30 - Fr));
    std::int64_t turns = (a + PI_Q30) / TWO_PI_Q30;
    if ((a + PI_Q30) % TWO_PI_Q30 != 0 && a + PI_Q30 < 0) --turns;
    a -= turns * TWO_PI_Q30;
    q = div_round<round_nearest>(a, HALF_PI_Q30);
    r40 = a * (std::int64_t{1} << 10) - q * HALF_PI_Q40;
  }
  r = static_cast<std::int32_t>(shift_round<round_nearest>(r40, 10));
}

/// sin and cos at x + q pi/2 from sr = sin(x) and cr = cos(x).
constexpr void sin_cos_quadrant(std::int64_t q, std::int64_t sr, std::int64_t cr, std::int64_t& s,
                                std::int64_t& c) noexcept {
  switch (q & 3) {
    case 0: s = sr; c = cr; break;
    case 1: s = cr; c = -sr; break;
    case 2: s = -sr; c = -cr; break;
    default: s = -cr; c = sr; break;
  }
}

/// sin and cos of r (Q30, |r| <= pi/4 + 2^-25) by Taylor polynomials of degree 11 (sin) and 12 (cos) in r^2, whose
/// truncation error at pi/4 is below 2^-29. Every value is below 2^30 in magnitude (the polynomials at most 1), so
/// the products are 32 x 32 -> 64 (one instruction on a 32-bit core) and the sums 32-bit: the same integers as int64.
constexpr void sin_cos_poly_q30(std::int32_t r, std::int32_t& s, std::int32_t& c) noexcept {
  const std::int32_t z = mul_q30_32(r, r);
  std::int32_t ps = SIN_TAYLOR_Q30[6];
  for (int k = 5; k >= 0; --k) ps = static_cast<std::int32_t>(SIN_TAYLOR_Q30[k]) + mul_q30_32(ps, z);
  std::int32_t pc = COS_TAYLOR_Q30[7];
  for (int k = 6; k >= 0; --k) pc = static_cast<std::int32_t>(COS_TAYLOR_Q30[k]) + mul_q30_32(pc, z);
  s = mul_q30_32(ps, r);
  c = pc;
}

/// sin and cos of a Fixed angle in radians, Q30: sin_cos_reduce, then sin_cos_poly_q30 and the quadrant.
template <class R, int Fr, class O, class Rd>
constexpr void sin_cos_q30(Fixed<R, Fr, O, Rd> angle, std::int64_t& s, std::int64_t& c) noexcept {
  std::int64_t q = 0;
  std::int32_t r = 0;
  sin_cos_reduce(angle, q, r);
  std::int32_t sr = 0, cr = 0;
  sin_cos_poly_q30(r, sr, cr);
  sin_cos_quadrant(q, sr, cr, s, c);
}

/// sin and cos of i / 256 rad, i = 0 .. 201 (201 / 256 >= pi/4 + 2^-25 - 2^-9), Q30, rounded: the anchors of
/// sin_cos_estimate_q30. Computed by the compiler (no floating point at run time; 1,616 B).
inline constexpr auto SIN_COS_ANCHOR_Q30 = [] {
  std::array<std::array<std::int32_t, 2>, 202> t{};
  constexpr double ONE = 1073741824.0;  // 2^30
  for (std::size_t i = 0; i < t.size(); ++i) {
    const double x = static_cast<double>(i) / 256.0, x2 = x * x;
    double sn = 0.0, cs = 0.0, ts = x, tc = 1.0;  // the Taylor series, converged far below 2^-30 by n = 30
    for (int n = 1; n < 30; n += 2) {
      sn += ts;
      cs += tc;
      ts *= -x2 / ((n + 1.0) * (n + 2.0));
      tc *= -x2 / (n * (n + 1.0));
    }
    t[i] = {static_cast<std::int32_t>(sn * ONE + 0.5), static_cast<std::int32_t>(cs * ONE + 0.5)};
  }
  return t;
}();

/// sin and cos of r (Q30, |r| <= pi/4 + 2^-25), estimated from the anchor a = i / 256 nearest |r| and h = |r| - a
/// (|h| <= 2^-9): sin = S (1 - h^2/2) + C h, cos = C (1 - h^2/2) - S h, for S, C = sin a, cos a. Within 3.4 Q30 LSB
/// of the true values: the anchors' rounding 0.51 (times cos h + sin h), the dropped C h^3/6 1.33, the rounded
/// h^2/2 0.5 and two rounded products 1.0; sin_cos_q30's polynomials are within 2.9 of them (the rounded
/// coefficients and Horner steps 2.6 summed as a geometric series in r^2 <= 0.62, r^2's own rounding 0.25), so the
/// estimate is within 6.3 of sin_cos_q30's values (tests/core/test_fixed_math.cpp measures it). Five 32 x 32
/// products instead of the polynomials' fifteen.
constexpr void sin_cos_estimate_q30(std::int32_t r, std::int32_t& s, std::int32_t& c) noexcept {
  const std::int32_t a = r < 0 ? -r : r;
  const auto i = static_cast<std::size_t>((a + (std::int32_t{1} << 21)) >> 22);
  const std::int32_t h = a - (static_cast<std::int32_t>(i) << 22);
  const auto hh = static_cast<std::int32_t>(shift_round<round_nearest>(std::int64_t{h} * h, 31));  // h^2 / 2
  const std::int32_t sa = SIN_COS_ANCHOR_Q30[i][0], ca = SIN_COS_ANCHOR_Q30[i][1];
  const std::int32_t sn = sa + mul_q30_32(ca, h) - mul_q30_32(sa, hh);
  c = ca - mul_q30_32(sa, h) - mul_q30_32(ca, hh);
  s = r < 0 ? -sn : sn;
}

/// The distance in Q30 LSB within which sin_cos_estimate_q30 holds sin_cos_q30's values: 16, above twice the 6.3
/// of the bound.
inline constexpr std::int64_t SIN_COS_ESTIMATE_BOUND_Q30 = 16;

/// sin and cos of a Fixed angle: from_q30 of sin_cos_q30's two values, the same results. Formats up to Q20 first
/// estimate them (sin_cos_estimate_q30): from_q30 is monotone, so when both ends of [e - 16, e + 16] give the same
/// value, so does sin_cos_q30's value inside; for Q16.16, whose outputs are 16,384 Q30 LSB apart, the polynomials
/// run for about 0.4 % of angles.
template <class Fx>
constexpr void sin_cos_rounded(Fx angle, Fx& s, Fx& c) noexcept {
  std::int64_t q = 0;
  std::int32_t r = 0;
  sin_cos_reduce(angle, q, r);
  if constexpr (Fx::FRAC_BITS <= 20) {
    std::int32_t se = 0, ce = 0;
    sin_cos_estimate_q30(r, se, ce);
    std::int64_t es = 0, ec = 0;
    sin_cos_quadrant(q, se, ce, es, ec);
    constexpr std::int64_t B = SIN_COS_ESTIMATE_BOUND_Q30;
    const Fx s_lo = from_q30<Fx>(es - B), c_lo = from_q30<Fx>(ec - B);
    if (s_lo.raw() == from_q30<Fx>(es + B).raw() && c_lo.raw() == from_q30<Fx>(ec + B).raw()) {
      s = s_lo;
      c = c_lo;
      return;
    }
  }
  std::int32_t sr = 0, cr = 0;  // sin_cos_q30 on the reduction above
  sin_cos_poly_q30(r, sr, cr);
  std::int64_t s30 = 0, c30 = 0;
  sin_cos_quadrant(q, sr, cr, s30, c30);
  s = from_q30<Fx>(s30);
  c = from_q30<Fx>(c30);
}

}  // namespace detail

/// e^x. Saturates to max() when the result does not fit, 0 when it is below half an LSB.
template <class R, int F, class O, class Rd>
constexpr Fixed<R, F, O, Rd> exp(Fixed<R, F, O, Rd> x) noexcept {
  using Fx = Fixed<R, F, O, Rd>;
  static_assert(F <= 30, "exp works in Q30 internally");
  const std::int64_t raw = x.raw();
  const std::int64_t k = detail::shift_round<round_nearest>(raw * detail::LOG2E_Q30, F + 30);
  if (k > Fx::INT_BITS) return Fx::max();  // e^x >= 2^(k - 1/2) > max
  if (k < -(F + 2)) return Fx{};           // e^x < 2^(-F - 3/2): rounds to 0
  // r = x - k ln2 in Q32, then Q30; |r| <= ln2/2 + 2^-F.
  const std::int64_t r32 = raw * (std::int64_t{1} << (32 - F)) - k * detail::LN2_Q32;
  const std::int64_t r = detail::shift_round<round_nearest>(r32, 2);
  std::int64_t p = detail::INV_FACTORIAL_Q30[8];
  for (int n = 7; n >= 0; --n) p = detail::INV_FACTORIAL_Q30[n] + detail::mul_q30(p, r);
  // result = p * 2^k, p in Q30.
  const std::int64_t shift = 30 - F - k;
  if (shift > 0) return detail::saturated<Fx>(detail::shift_round<Rd>(p, static_cast<int>(shift)));
  return detail::saturated<Fx>(p * (std::int64_t{1} << (-shift)));
}

/// Natural logarithm. log(x <= 0) saturates to min() (log 0 = -inf).
template <class R, int F, class O, class Rd>
constexpr Fixed<R, F, O, Rd> log(Fixed<R, F, O, Rd> x) noexcept {
  using Fx = Fixed<R, F, O, Rd>;
  static_assert(F <= 30, "log works in Q30 internally");
  if (x.raw() <= 0) return Fx::min();
  const auto raw = static_cast<std::uint64_t>(x.raw());
  const int p = detail::msb_index(raw);
  std::int64_t e = p - F;
  std::int64_t m32 = static_cast<std::int64_t>(raw << (32 - p));  // m in [1, 2), Q32 (low bits zero)
  if (m32 > detail::SQRT2_Q32) {
    m32 >>= 1;  // exact: raw << (32 - p) has at least two zero low bits
    ++e;
  }
  constexpr std::int64_t one32 = std::int64_t{1} << 32;
  const std::int64_t s = detail::div_round<round_nearest>((m32 - one32) * (std::int64_t{1} << 30), m32 + one32);
  const std::int64_t s2 = detail::mul_q30(s, s);
  std::int64_t q = detail::INV_ODD_Q30[5];
  for (int n = 4; n >= 0; --n) q = detail::INV_ODD_Q30[n] + detail::mul_q30(q, s2);
  const std::int64_t ln_m = 2 * detail::mul_q30(s, q);
  return detail::from_q30<Fx>(e * detail::LN2_Q30 + ln_m);
}

/// Square root, correctly rounded to nearest; sqrt(x < 0) = 0.
template <class R, int F, class O, class Rd>
constexpr Fixed<R, F, O, Rd> sqrt(Fixed<R, F, O, Rd> x) noexcept {
  using Fx = Fixed<R, F, O, Rd>;
  if (x.raw() <= 0) return Fx{};
  // sqrt(raw * 2^F) is the result's raw value.
  return detail::saturated<Fx>(static_cast<std::int64_t>(detail::isqrt_round(static_cast<std::uint64_t>(x.raw()) << F)));
}

/// Sine of an angle in radians.
template <class R, int F, class O, class Rd>
constexpr Fixed<R, F, O, Rd> sin(Fixed<R, F, O, Rd> angle) noexcept {
  Fixed<R, F, O, Rd> s{}, c{};
  detail::sin_cos_rounded(angle, s, c);
  return s;
}

/// Cosine of an angle in radians.
template <class R, int F, class O, class Rd>
constexpr Fixed<R, F, O, Rd> cos(Fixed<R, F, O, Rd> angle) noexcept {
  Fixed<R, F, O, Rd> s{}, c{};
  detail::sin_cos_rounded(angle, s, c);
  return c;
}

namespace detail {

/// atan2's CORDIC on raw values (vectoring mode): (x, y) reflected into the right half plane (z starts at
/// +-pi there) and scaled so the larger magnitude has its top bit at 30; then step(i) for i = 0 .. CORDIC_STEPS - 1
/// drives y to 0 and sums the angles (Q30). Only x needs 64 bits, so a 32-bit core does one 64-bit add a step:
/// - x >= 0 only grows, and stays below 2^33 (the start's norm is below 2^31.5 and CORDIC's gain is 1.65);
/// - x >> i is below 2^31 at every step (x < 2^31 at step 0, x < 2^32 at step 1, x < 2^33 after);
/// - |y| stays below 2^31: a step subtracts from y a value of at most x >> i and of y's sign, so |y| <= max(|y|, x >> i);
/// - the sum of the angles, acc, is at most the sum of all ATAN_POW2_Q30 (1.74 rad < 2 rad) in magnitude; z()
///   adds the start's +-pi in 64 bits.
/// The same integers as the 64-bit iteration (tests/core/test_fixed_math.cpp checks the bounds on it).
struct Cordic {
  std::int64_t x = 0;
  std::int32_t y = 0;
  std::int32_t acc = 0;
  std::int64_t base = 0;
  constexpr Cordic(std::int64_t x0, std::int64_t y0) noexcept {
    if (x0 < 0) {
      base = y0 >= 0 ? PI_Q30 : -PI_Q30;
      x0 = -x0;
      y0 = -y0;
    }
    const std::int64_t ay = y0 < 0 ? -y0 : y0;
    const int top = msb_index(static_cast<std::uint64_t>(x0 > ay ? x0 : ay));
    if (top < 30) {
      x0 *= std::int64_t{1} << (30 - top);
      y0 *= std::int64_t{1} << (30 - top);
    } else {
      x0 >>= (top - 30);
      y0 >>= (top - 30);
    }
    x = x0;
    y = static_cast<std::int32_t>(y0);  // |y0| < 2^31 after the scaling
  }
  /// Branch-free: the sign of y flips about every other step, so a branch on it mispredicts half the time
  /// (about 3x slower). neg is 0 where y > 0 (rotate clockwise: x += dx, y -= dy, acc += a) and -1 elsewhere, and
  /// (v ^ neg) - neg is v or -v: the same sums as the branches, exactly (no v here is -2^31).
  [[gnu::always_inline]] constexpr void step(int i) noexcept {
    const std::int32_t neg = -static_cast<std::int32_t>(y <= 0);
    const std::int32_t dx = y >> i;
    const auto dy = static_cast<std::int32_t>(x >> i);
    x += (dx ^ neg) - neg;
    y -= (dy ^ neg) - neg;
    acc += (static_cast<std::int32_t>(ATAN_POW2_Q30[i]) ^ neg) - neg;
  }
  /// The angle so far, Q30.
  constexpr std::int64_t z() const noexcept { return base + acc; }
};

/// z in (-pi, pi]: CORDIC's sum clamped at pi, and -pi as pi.
constexpr std::int64_t angle_in_pi(std::int64_t z) noexcept {
  if (z > PI_Q30) z = PI_Q30;
  if (z <= -PI_Q30) z = PI_Q30;
  return z;
}

/// ATAN_REST_Q30[n]: the most CORDIC's steps n .. CORDIC_STEPS - 1 can still move z (the sum of their angles).
inline constexpr auto ATAN_REST_Q30 = [] {
  std::array<std::int64_t, CORDIC_STEPS + 1> r{};
  for (int i = CORDIC_STEPS - 1; i >= 0; --i) r[static_cast<std::size_t>(i)] = r[static_cast<std::size_t>(i) + 1] + ATAN_POW2_Q30[i];
  return r;
}();

/// atan(k / 32) * 2^30, rounded, k = 0 .. 32: atan_ratio_q30's interval starts.
inline constexpr std::int32_t ATAN_K32_Q30[33] = {
    0,         33543516,  67021687,  100369930, 133525159, 166426484, 199015846, 231238569, 263043837,
    294385059, 325220151, 355511705, 385227074, 414338361, 442822340, 470660297, 497837829, 524344587,
    550173994, 575322936, 599791448, 623582386, 646701114, 669155185, 690954054, 712108791, 732631822,
    752536690, 771837835, 790550395, 808690030, 826272767, 843314857};

/// atan's Taylor coefficients at c = k / 32, Q30, rounded: 1 / (1 + c^2), -c / (1 + c^2)^2,
/// (3 c^2 - 1) / (3 (1 + c^2)^3), c (1 - c^2) / (1 + c^2)^4. Computed by the compiler (no floating point at run time).
inline constexpr auto ATAN_TAYLOR_Q30 = [] {
  std::array<std::array<std::int32_t, 4>, 32> t{};
  constexpr double ONE = 1073741824.0;  // 2^30
  auto rounded = [](double v) { return static_cast<std::int32_t>(v >= 0 ? v + 0.5 : v - 0.5); };
  for (std::size_t k = 0; k < 32; ++k) {
    const double c = static_cast<double>(k) / 32.0, q = 1.0 + c * c;
    t[k] = {rounded(ONE / q), rounded(-c / (q * q) * ONE), rounded((3.0 * c * c - 1.0) / (3.0 * q * q * q) * ONE),
            rounded(c * (1.0 - c * c) / (q * q * q * q) * ONE)};
  }
  return t;
}();

/// atan(n / d) * 2^30 for 0 <= n <= d, 0 < d <= 2^31, within 8.7 Q30 LSB (2^-26.9 rad): t = n / d in Q32 by one
/// division, then the degree-4 Taylor polynomial of atan at the start k / 32 of t's interval (remainder at most
/// 24 / 5! (1/32)^5 rad = 6.4 LSB, the floors and the rounded coefficients 1.6 LSB more; measured 7.5 LSB).
constexpr std::int64_t atan_ratio_q30(std::uint64_t n, std::uint64_t d) noexcept {
  const std::uint64_t t = (n << 32) / d;  // n <= 2^31: the shift fits
  const std::size_t k = static_cast<std::size_t>(t >> 27);
  if (k >= 32) return ATAN_K32_Q30[32];  // t = 1 (n = d)
  const auto u = static_cast<std::int32_t>(t & ((std::uint64_t{1} << 27) - 1));  // t - k / 32, Q32, below 2^27
  const std::array<std::int32_t, 4>& a = ATAN_TAYLOR_Q30[k];
  // Every p stays below 2^30.1 in magnitude: 32 x 32 -> 64 products (one instruction on a 32-bit core).
  const auto step = [u](std::int32_t c, std::int32_t p) {
    return static_cast<std::int32_t>(c + ((std::int64_t{p} * u) >> 32));
  };
  return step(ATAN_K32_Q30[k], step(a[0], step(a[1], step(a[2], a[3]))));
}

/// An estimate of CORDIC's final angle sum for (x, y) (raw values of at most 32 bits, not both 0), on the same
/// branch: for x < 0 CORDIC starts from +-pi and turns the reflected vector, so the estimate is that +-pi plus the
/// reflected vector's angle from atan_ratio_q30. |estimate - CORDIC's z| <= CORDIC_ESTIMATE_BOUND_Q30.
constexpr std::int64_t cordic_estimate_q30(std::int64_t x, std::int64_t y) noexcept {
  std::int64_t base = 0;
  if (x < 0) {
    base = y >= 0 ? PI_Q30 : -PI_Q30;
    x = -x;
    y = -y;
  }
  const auto ax = static_cast<std::uint64_t>(x), ay = static_cast<std::uint64_t>(y < 0 ? -y : y);
  const std::int64_t a = ay <= ax ? atan_ratio_q30(ay, ax) : HALF_PI_Q30 - atan_ratio_q30(ax, ay);
  return base + (y < 0 ? -a : a);
}
/// How far CORDIC's z can be from the true angle (Q30 LSB; measured at most 7.9 over 2 x 10^5 random inputs):
/// ATAN_POW2_Q30's rounding 3.5, each step's two floors at most sqrt(2) LSB of direction at a length of at least
/// 2^30 (42.4 over 30 steps), the last step's residual 2 and the start's one-bit shift 1: 49 LSB; with the estimate's
/// 8.7 (and HALF_PI_Q30's 0.5) 58.2 in all. The bound used is more than twice that.
inline constexpr std::int64_t CORDIC_ESTIMATE_BOUND_Q30 = 128;

/// rounded(angle_in_pi(z)) of the full CORDIC of (x, y), for a `rounded` monotone in z, with the steps stopped
/// once the answer is known. First the estimate: when every z within CORDIC_ESTIMATE_BOUND_Q30 of it rounds to one
/// value (all but about 2 % of Q16.16 atan2 calls), that is CORDIC's answer, without a step. Before step n (n = First, First + Stride, ... up to Last, below CORDIC_STEPS) the
/// steps left move z by at most ATAN_REST_Q30[n], and above -pi the clamp angle_in_pi is monotone too: when
/// z - rest and z + rest give one value, the full CORDIC gives it. The one early stop of atan2 and atan2_round.
template <int First, int Last, int Stride, bool UseEstimate, class Rounded>
[[gnu::always_inline]] constexpr auto cordic_rounded(std::int64_t x, std::int64_t y, Rounded rounded) noexcept {
  static_assert(First >= 0 && Stride > 0, "checks from step First on, every Stride steps");
  if constexpr (UseEstimate) {
    const std::int64_t e = cordic_estimate_q30(x, y);
    if (e - CORDIC_ESTIMATE_BOUND_Q30 > -PI_Q30) {
      const auto lo = rounded(angle_in_pi(e - CORDIC_ESTIMATE_BOUND_Q30));
      if (lo == rounded(angle_in_pi(e + CORDIC_ESTIMATE_BOUND_Q30))) return lo;
    }
  }
  Cordic c(x, y);
  constexpr int UNCHECKED = First < CORDIC_STEPS ? First : CORDIC_STEPS;
  int i = 0;
  for (; i < UNCHECKED; ++i) c.step(i);  // a constant count: the compiler unrolls it
  for (; i < CORDIC_STEPS; i += Stride) {
    if (i <= Last) {
      const std::int64_t rest = ATAN_REST_Q30[static_cast<std::size_t>(i)];
      const std::int64_t z = c.z();
      if (z - rest > -PI_Q30) {
        const auto lo = rounded(angle_in_pi(z - rest));
        if (lo == rounded(angle_in_pi(z + rest))) return lo;
      }
    }
    for (int k = 0; k < Stride && i + k < CORDIC_STEPS; ++k) c.step(i + k);
  }
  return rounded(angle_in_pi(c.z()));
}

}  // namespace detail

/// Angle of (x, y) in radians, in (-pi, pi]; atan2(0, 0) = 0.
/// The 30 CORDIC steps, stopped once the answer is known (detail::cordic_rounded; the same value as all 30 for
/// every input and format: tests/core/test_fixed_math.cpp): from_q30 (a rounding shift, then saturation) is
/// monotone. Formats up to Q20 first try cordic_estimate_q30 (no steps at all for about 98 % of Q16.16 inputs);
/// then Q16.16 checks after 20, 22, 24 and 26 steps, where the rest is under 1/8, 1/32, 1/128 and 1/512 LSB.
template <class R, int F, class O, class Rd>
constexpr Fixed<R, F, O, Rd> atan2(Fixed<R, F, O, Rd> y, Fixed<R, F, O, Rd> x) noexcept {
  using Fx = Fixed<R, F, O, Rd>;
  if (x.raw() == 0 && y.raw() == 0) return Fx{};
  // The estimate decides when its 2 x 128 Q30 LSB span are a small part of an output LSB (formats up to Q20).
  return detail::cordic_rounded<F + 4, F + 10, 2, (F <= 20)>(x.raw(), y.raw(),
                                                 [](std::int64_t z) { return detail::from_q30<Fx>(z); });
}

/// (atan2(y, x) * scale).round_to_int() for scale >= 0 (a heading in whole degrees, say), by atan2's own CORDIC
/// stopped as soon as the answer is known (detail::cordic_rounded): the conversion to Fixed, the saturating
/// product by scale >= 0 and the rounding are all monotone in z. The estimate (cordic_estimate_q30) decides almost
/// every input, whole degrees being about 2 x 10^7 Q30 LSB apart; else CORDIC, checked after 11, 15 and 19 steps.
/// The same value as the expression for every input (tests/core/test_fixed_math.cpp);
/// for wrapping Fixed, which is not monotone, the expression itself.
template <class R, int F, class O, class Rd>
constexpr std::int32_t atan2_round(Fixed<R, F, O, Rd> y, Fixed<R, F, O, Rd> x, Fixed<R, F, O, Rd> scale) noexcept {
  using Fx = Fixed<R, F, O, Rd>;
  if constexpr (!std::is_same_v<O, saturate>) {
    return (atan2(y, x) * scale).round_to_int();
  } else {
    if ((x.raw() == 0 && y.raw() == 0) || scale.raw() < 0) return (atan2(y, x) * scale).round_to_int();
    return detail::cordic_rounded<11, 19, 4, true>(x.raw(), y.raw(), [scale](std::int64_t z) {
      return (detail::from_q30<Fx>(z) * scale).round_to_int();
    });
  }
}

}  // namespace chatrl
