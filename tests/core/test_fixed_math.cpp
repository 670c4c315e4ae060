// SPDX-License-Identifier: MIT
// Tests for core/include/chatrl/fixed_math.hpp: exp exhaustively on [-16, 0] against the correctly rounded
// value, log/sqrt/sin/cos/atan2 against long double libm with stated LSB bounds, and the domain edges; the
// speed-ups (clz msb_index, floor-estimate isqrt_round, branch-free CORDIC, fixed.hpp's branch-free rounding
// shift) against the code they replaced,
// kept here as the reference, bit for bit.
#include "chatrl/fixed_math.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>

#include "chatrl/rng.hpp"

using chatrl::Fixed;
using chatrl::Q16_16;

namespace {
template <class F>
long double lsb_error(F got, long double exact) {
  return std::fabs(static_cast<long double>(got.raw()) - exact * static_cast<long double>(F::ONE_RAW));
}

// The implementations the speed-ups replaced, verbatim but for their names (atan2's CORDIC split into its start
// and its steps, which the bound tests read).
namespace before {
constexpr int msb_index(std::uint64_t v) noexcept {
  int n = -1;
  while (v != 0) {
    v >>= 1;
    ++n;
  }
  return n;
}

constexpr std::uint64_t isqrt_round(std::uint64_t v) noexcept {
  using chatrl::detail::RSQRT_Q15;
  if (v < 2) return v;
  if ((v >> 62) != 0) return chatrl::detail::isqrt_round_bitwise(v);
  const int n = __builtin_clzll(v) & ~1;
  const std::uint64_t m = v << n;
  const std::uint64_t x30 = m >> 34;
  std::uint64_t y = std::uint64_t{RSQRT_Q15[static_cast<std::size_t>((m >> 56) - 64)]} << 15;
  for (int k = 0; k < 2; ++k) {
    const std::uint64_t y2 = (y * y) >> 30;
    const std::uint64_t xy2 = (x30 * y2) >> 30;
    y = (y * ((std::uint64_t{3} << 30) - xy2)) >> 31;
  }
  const std::uint64_t s = (x30 * y) >> 28;
  const int half = n / 2;
  std::uint64_t r = half > 0 ? (s + (std::uint64_t{1} << (half - 1))) >> half : s;
  while (r * r > v) --r;
  while ((r + 1) * (r + 1) <= v) ++r;
  if (v - r * r > r) ++r;
  return r;
}

/// atan2's CORDIC start in int64: (X, Y) reflected into the right half plane (z from +-pi there) and scaled so the
/// larger magnitude has its top bit at 30.
constexpr void cordic_start(std::int64_t& X, std::int64_t& Y, std::int64_t& z) noexcept {
  z = 0;
  if (X < 0) {
    z = Y >= 0 ? chatrl::detail::PI_Q30 : -chatrl::detail::PI_Q30;
    X = -X;
    Y = -Y;
  }
  const std::int64_t ax = X, ay = Y < 0 ? -Y : Y;
  const int top = msb_index(static_cast<std::uint64_t>(ax > ay ? ax : ay));
  if (top < 30) {
    X *= std::int64_t{1} << (30 - top);
    Y *= std::int64_t{1} << (30 - top);
  } else {
    X >>= (top - 30);
    Y >>= (top - 30);
  }
}
/// The 30 branching steps in int64 from the start; z before the clamp.
constexpr std::int64_t cordic_z(std::int64_t X, std::int64_t Y) noexcept {
  namespace detail = chatrl::detail;
  std::int64_t z = 0;
  cordic_start(X, Y, z);
  for (int i = 0; i < detail::CORDIC_STEPS; ++i) {
    const std::int64_t dx = Y >> i, dy = X >> i;
    if (Y > 0) {
      X += dx;
      Y -= dy;
      z += detail::ATAN_POW2_Q30[i];
    } else {
      X -= dx;
      Y += dy;
      z -= detail::ATAN_POW2_Q30[i];
    }
  }
  return z;
}
template <class R, int F, class O, class Rd>
constexpr Fixed<R, F, O, Rd> atan2(Fixed<R, F, O, Rd> y, Fixed<R, F, O, Rd> x) noexcept {
  namespace detail = chatrl::detail;
  using Fx = Fixed<R, F, O, Rd>;
  if (x.raw() == 0 && y.raw() == 0) return Fx{};
  std::int64_t z = cordic_z(x.raw(), y.raw());
  if (z > detail::PI_Q30) z = detail::PI_Q30;
  if (z <= -detail::PI_Q30) z = detail::PI_Q30;
  return detail::from_q30<Fx>(z);
}
/// fixed.hpp's shift_round<round_nearest> before the branch-free form (ties away from zero by sign).
constexpr std::int64_t shift_round_nearest(std::int64_t v, int shift) noexcept {
  if (shift <= 0) return v;
  const std::int64_t half = std::int64_t{1} << (shift - 1);
  return v >= 0 ? (v + half) >> shift : -((-v + half) >> shift);
}
/// sin_cos_q30 before its polynomial ran in 32 bits: every value in int64.
template <class R, int Fr, class O, class Rd>
constexpr void sin_cos_q30(Fixed<R, Fr, O, Rd> angle, std::int64_t& s, std::int64_t& c) noexcept {
  using namespace chatrl::detail;
  const std::int64_t raw = angle.raw();
  std::int64_t q = 0, r40 = 0;
  if (Fr + 15 >= 31 || (raw < (std::int64_t{1} << (Fr + 15)) && raw > -(std::int64_t{1} << (Fr + 15)))) {
    q = shift_round<chatrl::round_nearest>(raw * TWO_OVER_PI_Q32, Fr + 32);
    r40 = raw * (std::int64_t{1} << (40 - Fr)) - q * HALF_PI_Q40;
  } else {
    std::int64_t a = raw * (std::int64_t{1} << (30 - Fr));
    std::int64_t turns = (a + PI_Q30) / TWO_PI_Q30;
    if ((a + PI_Q30) % TWO_PI_Q30 != 0 && a + PI_Q30 < 0) --turns;
    a -= turns * TWO_PI_Q30;
    q = div_round<chatrl::round_nearest>(a, HALF_PI_Q30);
    r40 = a * (std::int64_t{1} << 10) - q * HALF_PI_Q40;
  }
  const std::int64_t r = shift_round<chatrl::round_nearest>(r40, 10);
  const std::int64_t z = mul_q30(r, r);
  std::int64_t ps = SIN_TAYLOR_Q30[6];
  for (int k = 5; k >= 0; --k) ps = SIN_TAYLOR_Q30[k] + mul_q30(ps, z);
  std::int64_t pc = COS_TAYLOR_Q30[7];
  for (int k = 6; k >= 0; --k) pc = COS_TAYLOR_Q30[k] + mul_q30(pc, z);
  const std::int64_t sr = mul_q30(ps, r), cr = pc;
  switch (q & 3) {
    case 0: s = sr; c = cr; break;
    case 1: s = cr; c = -sr; break;
    case 2: s = -sr; c = -cr; break;
    default: s = -cr; c = sr; break;
  }
}
}  // namespace before

/// atan2 against the branching CORDIC in format F: every pair of raws in [-R, R]^2, then random pairs whose
/// magnitudes spread over every octave of the 32-bit range.
template <class F>
void check_atan2_equals_before(std::int32_t range, int random_pairs, std::uint64_t seed) {
  for (std::int32_t y = -range; y <= range; ++y) {
    for (std::int32_t x = -range; x <= range; ++x) {
      const F fy = F::from_raw(y), fx = F::from_raw(x);
      if (chatrl::atan2(fy, fx) != before::atan2(fy, fx)) {
        CAPTURE(y, x);
        REQUIRE(chatrl::atan2(fy, fx) == before::atan2(fy, fx));
      }
    }
  }
  chatrl::Pcg32 rng(seed, 7);
  for (int i = 0; i < random_pairs; ++i) {
    const auto y = static_cast<std::int32_t>(rng.next_u32()) >> rng.below(32);
    const auto x = static_cast<std::int32_t>(rng.next_u32()) >> rng.below(32);
    const F fy = F::from_raw(y), fx = F::from_raw(x);
    if (chatrl::atan2(fy, fx) != before::atan2(fy, fx)) {
      CAPTURE(seed, y, x);
      REQUIRE(chatrl::atan2(fy, fx) == before::atan2(fy, fx));
    }
  }
  for (std::int32_t y : {INT32_MIN, INT32_MIN + 1, -1, 0, 1, INT32_MAX}) {
    for (std::int32_t x : {INT32_MIN, INT32_MIN + 1, -1, 0, 1, INT32_MAX}) {
      CAPTURE(y, x);
      REQUIRE(chatrl::atan2(F::from_raw(y), F::from_raw(x)) == before::atan2(F::from_raw(y), F::from_raw(x)));
    }
  }
}
/// The bounds detail::Cordic's 32-bit y and angle sum rest on, checked on the 64-bit iteration (before::atan2's)
/// from raw x, y (from before::cordic_start, in int64): X >= 0 and X < 2^33, X >> i < 2^31 and |Y| < 2^31 at every step, and |sum of the angles| < 2^31.
bool cordic_fits_32(std::int64_t x, std::int64_t y) {
  namespace detail = chatrl::detail;
  std::int64_t X = x, Y = y, z0 = 0;
  before::cordic_start(X, Y, z0);  // the reflected, scaled start, in int64
  constexpr std::int64_t LIM = std::int64_t{1} << 31;
  std::int64_t acc = 0;
  for (int i = 0; i < detail::CORDIC_STEPS; ++i) {
    if (X < 0 || X >= (std::int64_t{1} << 33) || (X >> i) >= LIM || Y >= LIM || Y <= -LIM) return false;
    const std::int64_t dx = Y >> i, dy = X >> i;
    if (Y > 0) {
      X += dx;
      Y -= dy;
      acc += detail::ATAN_POW2_Q30[i];
    } else {
      X -= dx;
      Y += dy;
      acc -= detail::ATAN_POW2_Q30[i];
    }
    if (acc >= LIM || acc <= -LIM) return false;
  }
  return X >= 0 && X < (std::int64_t{1} << 33) && Y < LIM && Y > -LIM;
}
}  // namespace

TEST_CASE("fixed_math: exp is within 1 LSB of the correctly rounded value on every Q16.16 input in [-16, 0]",
          "[fixed_math]") {
  std::int64_t worst = 0, at = 0, off_by_one = 0;
  for (std::int32_t raw = -16 * 65536; raw <= 0; ++raw) {
    const auto x = Q16_16::from_raw(raw);
    const long double exact = std::exp(static_cast<long double>(raw) / 65536.0L);
    const auto rounded = static_cast<std::int64_t>(std::llround(exact * 65536.0L));
    const std::int64_t err = std::abs(static_cast<std::int64_t>(chatrl::exp(x).raw()) - rounded);
    if (err > worst) {
      worst = err;
      at = raw;
    }
    if (err != 0) ++off_by_one;
  }
  CAPTURE(worst, at, off_by_one);
  REQUIRE(worst <= 1);
  // The polynomial is good to ~2^-27, so an error needs a value within 2^-11 LSB of a rounding tie.
  CHECK(off_by_one < 100);
}

TEST_CASE("fixed_math: exp saturates above the range and underflows to 0", "[fixed_math]") {
  CHECK(chatrl::exp(Q16_16::from_int(11)) == Q16_16::max());  // e^11 = 59874 > 32768
  CHECK(chatrl::exp(Q16_16::max()) == Q16_16::max());
  CHECK(chatrl::exp(Q16_16::from_int(-12)).raw() == 0);         // e^-12 * 65536 = 0.40
  CHECK(chatrl::exp(Q16_16::from_int(-11)).raw() == 1);         // 1.099
  CHECK(chatrl::exp(Q16_16::min()).raw() == 0);
  CHECK(chatrl::exp(Q16_16{}) == Q16_16::one());
  const auto e10 = chatrl::exp(Q16_16::from_int(10));  // relative accuracy holds for large results too
  CHECK(std::fabs(e10.to_double() - std::exp(10.0)) / std::exp(10.0) < 1e-6);
}

TEST_CASE("fixed_math: exp in Q8.24 and Q1.30 formats", "[fixed_math]") {
  using Q8_24 = chatrl::Q8_24;
  for (int k = -40; k <= 40; ++k) {
    const auto x = Q8_24::from_ratio(k, 10);
    CAPTURE(k);
    CHECK(lsb_error(chatrl::exp(x), std::exp(static_cast<long double>(x.to_double()))) <= 1.0L);
  }
  using Q1_30 = Fixed<std::int32_t, 30>;
  const auto y = chatrl::exp(Q1_30::from_ratio(-1, 2));
  CHECK(lsb_error(y, std::exp(-0.5L)) <= 8.0L);  // Q30 output: the polynomial's own 2^-27 shows
}

TEST_CASE("fixed_math: log is within 2 LSB over the positive Q16.16 range", "[fixed_math]") {
  chatrl::Pcg32 rng(3, 3);
  long double worst = 0;
  for (int i = 0; i < 200000; ++i) {
    const auto raw = static_cast<std::int32_t>(rng.next_u32() >> (1 + rng.below(31)));
    if (raw <= 0) continue;
    const auto x = Q16_16::from_raw(raw);
    const long double err = lsb_error(chatrl::log(x), std::log(static_cast<long double>(raw) / 65536.0L));
    if (err > worst) worst = err;
  }
  CAPTURE(worst);
  CHECK(worst <= 2.0L);
  CHECK(chatrl::log(Q16_16{}) == Q16_16::min());
  CHECK(chatrl::log(Q16_16::from_int(-3)) == Q16_16::min());
  CHECK(chatrl::log(Q16_16::one()) == Q16_16{});
}

TEST_CASE("fixed_math: sqrt is correctly rounded", "[fixed_math]") {
  for (std::int32_t raw = 0; raw < (1 << 20); ++raw) {
    const long double exact = std::sqrt(static_cast<long double>(raw) * 65536.0L);
    REQUIRE(static_cast<std::int64_t>(chatrl::sqrt(Q16_16::from_raw(raw)).raw()) == std::llround(exact));
  }
  chatrl::Pcg32 rng(5, 5);
  for (int i = 0; i < 100000; ++i) {
    const auto raw = static_cast<std::int32_t>(rng.next_u32() >> 1);
    const long double exact = std::sqrt(static_cast<long double>(raw) * 65536.0L);
    CAPTURE(raw);
    REQUIRE(static_cast<std::int64_t>(chatrl::sqrt(Q16_16::from_raw(raw)).raw()) == std::llround(exact));
  }
  CHECK(chatrl::sqrt(Q16_16::from_int(-4)) == Q16_16{});
}

TEST_CASE("fixed_math: sin and cos are within 1 LSB over the whole Q16.16 and Q8.24 ranges", "[fixed_math]") {
  auto worst = [](auto tag, std::int64_t step) {
    using F = decltype(tag);
    long double w = 0;
    for (std::int64_t raw = INT32_MIN; raw <= INT32_MAX; raw += step) {
      const auto x = F::from_raw(static_cast<std::int32_t>(raw));
      const long double a = static_cast<long double>(raw) / static_cast<long double>(F::ONE_RAW);
      w = std::fmax(w, lsb_error(chatrl::sin(x), std::sin(a)));
      w = std::fmax(w, lsb_error(chatrl::cos(x), std::cos(a)));
    }
    return w;
  };
  const long double q16 = worst(Q16_16{}, 4099), q24 = worst(chatrl::Q8_24{}, 4099);
  const long double q30 = worst(Fixed<std::int32_t, 30>{}, 4099), q4 = worst(Fixed<std::int32_t, 4>{}, 65537);
  CAPTURE(q16, q24, q30, q4);
  CHECK(q16 <= 1.0L);  // measured 0.50: the reduction and polynomials are good to ~2^-29
  CHECK(q24 <= 1.0L);
  CHECK(q30 <= 2.0L);  // Q30 output: the internal 2^-29 shows
  CHECK(q4 <= 1.0L);   // |x| up to 2^27 rad: the division path
}

TEST_CASE("fixed_math: atan2 is within 2 LSB in every quadrant", "[fixed_math]") {
  chatrl::Pcg32 rng(11, 2);
  long double worst = 0;
  for (int i = 0; i < 200000; ++i) {
    const auto y = Q16_16::from_raw(static_cast<std::int32_t>(rng.next_u32()) >> rng.below(24));
    const auto x = Q16_16::from_raw(static_cast<std::int32_t>(rng.next_u32()) >> rng.below(24));
    if (x.raw() == 0 && y.raw() == 0) continue;
    const long double exact = std::atan2(static_cast<long double>(y.raw()), static_cast<long double>(x.raw()));
    worst = std::fmax(worst, lsb_error(chatrl::atan2(y, x), exact));
  }
  CAPTURE(worst);
  CHECK(worst <= 2.0L);
  CHECK(chatrl::atan2(Q16_16{}, Q16_16{}) == Q16_16{});
  CHECK(std::fabs(chatrl::atan2(Q16_16{}, Q16_16::from_int(-1)).to_double() - M_PI) < 2.0 / 65536);
  CHECK(std::fabs(chatrl::atan2(Q16_16::from_int(-1), Q16_16{}).to_double() + M_PI / 2) < 2.0 / 65536);
}

TEST_CASE("fixed_math: results saturate under the wrap policy too", "[fixed_math]") {
  using W = Fixed<std::int32_t, 16, chatrl::wrap, chatrl::truncate>;
  CHECK(chatrl::exp(W::from_double(10.5)) == W::max());  // e^10.5 = 36316 does not fit: no wrap to negative
  using W30 = Fixed<std::int32_t, 30, chatrl::wrap>;
  CHECK(chatrl::atan2(W30{}, W30::from_ratio(-1, 2)) == W30::max());  // pi > 2: saturates
}

TEST_CASE("fixed_math: msb_index by count-leading-zeros equals the shift loop", "[fixed_math]") {
  CHECK(chatrl::detail::msb_index(0) == -1);
  for (int k = 0; k < 64; ++k) {
    const std::uint64_t p = std::uint64_t{1} << k;
    for (std::uint64_t v : {p, p - 1, p + 1, p | (p >> 1), ~std::uint64_t{0} >> (63 - k)}) {
      CAPTURE(v);
      REQUIRE(chatrl::detail::msb_index(v) == before::msb_index(v));
    }
  }
  chatrl::Pcg32 rng(13, 1);
  for (int i = 0; i < 100000; ++i) {
    const std::uint64_t v = ((std::uint64_t{rng.next_u32()} << 32) | rng.next_u32()) >> rng.below(64);
    CAPTURE(v);
    REQUIRE(chatrl::detail::msb_index(v) == before::msb_index(v));
  }
}

TEST_CASE("fixed_math: isqrt_round from the floor estimate equals the rounded-estimate version", "[fixed_math]") {
  // Every v below 2^22, then squares, their neighbours and midpoints (the rounding ties) of every root width
  // up to 2^31, and random v in every octave up to 2^64.
  for (std::uint64_t v = 0; v < (std::uint64_t{1} << 22); ++v) {
    if (chatrl::detail::isqrt_round(v) != before::isqrt_round(v)) {
      CAPTURE(v);
      REQUIRE(chatrl::detail::isqrt_round(v) == before::isqrt_round(v));
    }
  }
  chatrl::Pcg32 rng(17, 3);
  for (int i = 0; i < 400000; ++i) {
    const std::uint64_t r = (std::uint64_t{rng.next_u32()} >> 1) >> rng.below(31);
    const std::uint64_t v = ((std::uint64_t{rng.next_u32()} << 32) | rng.next_u32()) >> rng.below(64);
    for (std::uint64_t w : {v, r * r - 1, r * r, r * r + 1, r * r + r - 1, r * r + r, r * r + r + 1}) {
      if (chatrl::detail::isqrt_round(w) != before::isqrt_round(w)) {
        CAPTURE(w);
        REQUIRE(chatrl::detail::isqrt_round(w) == before::isqrt_round(w));
      }
    }
  }
  CHECK(chatrl::detail::isqrt_round(~std::uint64_t{0}) == before::isqrt_round(~std::uint64_t{0}));
}

TEST_CASE("fixed_math: branch-free atan2 equals the branching CORDIC in every format", "[fixed_math]") {
  check_atan2_equals_before<Q16_16>(700, 2000000, 1);  // 1.96 M pairs exhaustively around the origin
  check_atan2_equals_before<chatrl::Q8_24>(64, 300000, 2);
  check_atan2_equals_before<Fixed<std::int32_t, 30, chatrl::wrap>>(64, 300000, 3);
  check_atan2_equals_before<Fixed<std::int32_t, 16, chatrl::wrap, chatrl::truncate>>(64, 300000, 4);
  check_atan2_equals_before<Fixed<std::int32_t, 4>>(64, 300000, 5);
}

TEST_CASE("fixed_math: CORDIC's 64-bit iteration fits the 32-bit y and angle sum of detail::Cordic", "[fixed_math]") {
  // The largest x: the largest start (both magnitudes at the top, at 45 degrees in each quadrant); then the raw
  // edges and random pairs over every octave and angle.
  const std::int64_t edges[] = {INT32_MIN, INT32_MIN + 1, -(std::int64_t{1} << 30), -1, 0, 1, std::int64_t{1} << 30,
                                INT32_MAX - 1, INT32_MAX};
  for (std::int64_t y : edges)
    for (std::int64_t x : edges) {
      CAPTURE(y, x);
      REQUIRE(cordic_fits_32(x, y));
    }
  chatrl::Pcg32 rng(11, 3);
  for (int i = 0; i < 2000000; ++i) {
    const std::int64_t y = static_cast<std::int32_t>(rng.next_u32()) >> rng.below(32);
    const std::int64_t x = static_cast<std::int32_t>(rng.next_u32()) >> rng.below(32);
    if (!cordic_fits_32(x, y)) {
      CAPTURE(y, x);
      REQUIRE(cordic_fits_32(x, y));
    }
  }
}

namespace {
/// same(angle) for every Q16.16 angle within 8 rad, then 10^6 random raws (every octave) in seven formats: Q16.16,
/// Q8.24, Q20 (the finest that estimates sin and cos), Q30, Q4 (reduced by a division first), Q16.16 truncating
/// and an int16 Q8.8; and the edges.
template <class Same>
void every_angle(Same same, std::uint64_t seed) {
  for (std::int32_t raw = -(1 << 19); raw <= (1 << 19); ++raw)
    if (!same(Q16_16::from_raw(raw))) {
      CAPTURE(raw);
      REQUIRE(same(Q16_16::from_raw(raw)));
    }
  chatrl::Pcg32 rng(seed, 5);
  for (int i = 0; i < 1000000; ++i) {
    const auto raw = static_cast<std::int32_t>(rng.next_u32()) >> rng.below(32);
    CAPTURE(raw);
    REQUIRE(same(Q16_16::from_raw(raw)));
    REQUIRE(same(chatrl::Q8_24::from_raw(raw)));
    REQUIRE(same(Fixed<std::int32_t, 20>::from_raw(raw)));
    REQUIRE(same(Fixed<std::int32_t, 30>::from_raw(raw)));
    REQUIRE(same(Fixed<std::int32_t, 4>::from_raw(raw)));
    REQUIRE(same(Fixed<std::int32_t, 16, chatrl::saturate, chatrl::truncate>::from_raw(raw)));
    REQUIRE(same(Fixed<std::int16_t, 8>::from_raw(static_cast<std::int16_t>(raw))));
  }
  for (std::int32_t raw : {INT32_MIN, INT32_MIN + 1, -1, 0, 1, INT32_MAX}) {
    CAPTURE(raw);
    REQUIRE(same(Q16_16::from_raw(raw)));
    REQUIRE(same(Fixed<std::int32_t, 4>::from_raw(raw)));
  }
}
}  // namespace

TEST_CASE("fixed_math: sin_cos_q30's 32-bit polynomial equals the 64-bit one", "[fixed_math]") {
  const auto same = [](auto angle) {
    std::int64_t s = 0, c = 0, s0 = 0, c0 = 0;
    chatrl::detail::sin_cos_q30(angle, s, c);
    before::sin_cos_q30(angle, s0, c0);
    return s == s0 && c == c0;
  };
  every_angle(same, 17);
}

TEST_CASE("fixed_math: sin and cos by the anchored estimate equal from_q30 of the polynomials", "[fixed_math]") {
  namespace detail = chatrl::detail;
  // The anchors: within 0.5 LSB (plus double's rounding) of the true values.
  for (std::size_t i = 0; i < detail::SIN_COS_ANCHOR_Q30.size(); ++i) {
    const long double x = static_cast<long double>(i) / 256.0L, one = 1073741824.0L;
    CAPTURE(i);
    REQUIRE(std::fabs(detail::SIN_COS_ANCHOR_Q30[i][0] - std::sin(x) * one) <= 0.5001L);
    REQUIRE(std::fabs(detail::SIN_COS_ANCHOR_Q30[i][1] - std::cos(x) * one) <= 0.5001L);
  }
  // The estimate against sin_cos_q30's polynomials over r: every 61st Q30 value of [-pi/4 - 2^-25, pi/4 + 2^-25]
  // (27.6 million) and the ends. The bound in the code is 6.3 LSB; the window it is used with is 16.
  constexpr std::int32_t R_MAX = 843314857 + 32;
  std::int64_t worst = 0;
  const auto check = [&worst](std::int32_t r) {
    std::int32_t s = 0, c = 0;
    detail::sin_cos_poly_q30(r, s, c);
    std::int32_t se = 0, ce = 0;
    detail::sin_cos_estimate_q30(r, se, ce);
    const std::int64_t e = std::max(std::llabs(std::int64_t{se} - s), std::llabs(std::int64_t{ce} - c));
    if (e > worst) worst = e;
  };
  for (std::int32_t r = -R_MAX; r <= R_MAX - 61; r += 61) check(r);
  for (std::int32_t r : {-R_MAX, -1, 0, 1, R_MAX}) check(r);
  CAPTURE(worst);
  REQUIRE(worst <= 8);  // half the window: measured 3 (every 7th r)
  // Whole results: sin, cos and polar's pair equal from_q30 of sin_cos_q30 (the code before the estimate).
  const auto same = [](auto angle) {
    using Fx = decltype(angle);
    std::int64_t s30 = 0, c30 = 0;
    detail::sin_cos_q30(angle, s30, c30);
    Fx s{}, c{};
    detail::sin_cos_rounded(angle, s, c);
    return s == detail::from_q30<Fx>(s30) && c == detail::from_q30<Fx>(c30) && chatrl::sin(angle) == s &&
           chatrl::cos(angle) == c;
  };
  every_angle(same, 23);
}

TEST_CASE("fixed_math: atan2's estimate is within its bound of CORDIC's sum, and atan_ratio_q30 of atan", "[fixed_math]") {
  namespace detail = chatrl::detail;
  // CORDIC's sum, before its clamp, on the estimate's branch: the int64 reference (before::cordic_z).
  const auto cordic_z = [](std::int64_t x, std::int64_t y) { return before::cordic_z(x, y); };
  std::int64_t worst = 0;
  const auto check = [&](std::int64_t x, std::int64_t y) {
    if (x == 0 && y == 0) return;
    const std::int64_t d = detail::cordic_estimate_q30(x, y) - cordic_z(x, y);
    const std::int64_t m = d < 0 ? -d : d;
    if (m > worst) worst = m;
    if (m > detail::CORDIC_ESTIMATE_BOUND_Q30 / 2) {
      CAPTURE(x, y, d);
      REQUIRE(m <= detail::CORDIC_ESTIMATE_BOUND_Q30 / 2);  // half the bound used: a margin of 2
    }
  };
  const std::int64_t edges[] = {INT32_MIN, INT32_MIN + 1, -(std::int64_t{1} << 30), -1, 0, 1, std::int64_t{1} << 30,
                                INT32_MAX - 1, INT32_MAX};
  for (std::int64_t y : edges)
    for (std::int64_t x : edges) check(x, y);
  for (std::int32_t y = -300; y <= 300; ++y)
    for (std::int32_t x = -300; x <= 300; ++x) check(x, y);
  chatrl::Pcg32 rng(13, 9);
  for (int i = 0; i < 2000000; ++i)
    check(static_cast<std::int32_t>(rng.next_u32()) >> rng.below(32), static_cast<std::int32_t>(rng.next_u32()) >> rng.below(32));
  CAPTURE(worst);
  CHECK(worst <= 24);  // measured 15-16: the CORDIC's own error and the estimate's
  long double worst_ratio = 0;
  for (int i = 0; i < 1000000; ++i) {
    const std::uint64_t d = 1 + (std::uint64_t{rng.next_u32()} >> (1 + rng.below(31)));  // every octant up to 2^31
    const std::uint64_t n = (std::uint64_t{rng.next_u32()} * (d + 1)) >> 32;             // in [0, d]
    const long double exact = std::atan(static_cast<long double>(n) / static_cast<long double>(d)) * 1073741824.0L;
    const long double err = std::fabs(static_cast<long double>(detail::atan_ratio_q30(n, d)) - exact);
    if (err > worst_ratio) worst_ratio = err;
  }
  for (std::uint64_t d : {std::uint64_t{1}, std::uint64_t{3}, std::uint64_t{1} << 30, std::uint64_t{1} << 31})
    for (std::uint64_t n : {std::uint64_t{0}, d / 3, d / 2, d - 1, d}) {
      const long double exact = std::atan(static_cast<long double>(n) / static_cast<long double>(d)) * 1073741824.0L;
      const long double err = std::fabs(static_cast<long double>(detail::atan_ratio_q30(n, d)) - exact);
      if (err > worst_ratio) worst_ratio = err;
    }
  CAPTURE(worst_ratio);
  CHECK(worst_ratio <= 8.7L);  // the bound the estimate's error budget uses
}

TEST_CASE("fixed_math: the branch-free rounding shift equals the sign-branching one", "[fixed_math]") {
  auto check = [](std::int64_t v) {
    for (int shift = 0; shift <= 62; ++shift) {
      const std::int64_t half = shift > 0 ? std::int64_t{1} << (shift - 1) : 0;
      if (v > INT64_MAX - half) continue;                  // v + half overflows both
      if (v < 0 && (v == INT64_MIN || -v > INT64_MAX - half)) continue;  // -v + half overflows the old one
      CAPTURE(v, shift);
      REQUIRE(chatrl::detail::shift_round<chatrl::round_nearest>(v, shift) == before::shift_round_nearest(v, shift));
    }
  };
  for (std::int64_t v = -70000; v <= 70000; ++v) check(v);
  for (int e = 0; e < 63; ++e) {  // powers of two, their neighbours and the halves between multiples
    const std::int64_t p = std::int64_t{1} << e;
    for (std::int64_t d = -2; d <= 2; ++d) {
      check(p + d);
      check(-p + d);
      check(3 * (p >> 1) + d);
      check(-3 * (p >> 1) + d);
    }
  }
  chatrl::Pcg32 rng(9, 9);
  for (int i = 0; i < 200000; ++i) {
    const auto v = static_cast<std::int64_t>((std::uint64_t{rng.next_u32()} << 32) | rng.next_u32());
    check(v >> (i % 64));
  }
}

TEST_CASE("fixed_math: atan2_round equals (atan2 * scale).round_to_int() on every input tried", "[fixed_math]") {
  using F = Q16_16;
  const F deg = F::from_ratio(18000000, 314159265);  // degrees per radian, as near as Q16.16 has it
  const F scales[] = {deg, F::one(), F{}, F::from_int(1000), F::from_ratio(1, 3)};
  const auto check = [&](std::int32_t y, std::int32_t x) {
    const F fy = F::from_raw(y), fx = F::from_raw(x);
    for (const F s : scales) {
      if (chatrl::atan2_round(fy, fx, s) != (chatrl::atan2(fy, fx) * s).round_to_int()) {
        CAPTURE(y, x, s.raw());
        REQUIRE(chatrl::atan2_round(fy, fx, s) == (chatrl::atan2(fy, fx) * s).round_to_int());
      }
    }
  };
  for (std::int32_t y = -300; y <= 300; ++y)
    for (std::int32_t x = -300; x <= 300; ++x) check(y, x);
  chatrl::Pcg32 rng(41, 7);
  for (int i = 0; i < 400000; ++i) {
    check(static_cast<std::int32_t>(rng.next_u32()) >> rng.below(32), static_cast<std::int32_t>(rng.next_u32()) >> rng.below(32));
  }
  // Directions at and beside every half degree (where the early stop must not decide), at several lengths.
  for (int h = -360; h <= 360; ++h) {
    const double a = h * 0.5 * 3.14159265358979323846 / 180.0;
    for (double r : {1.0, 7.5, 20.0, 300.0}) {
      const auto x = static_cast<std::int32_t>(std::lround(r * std::cos(a) * 65536.0));
      const auto y = static_cast<std::int32_t>(std::lround(r * std::sin(a) * 65536.0));
      for (std::int32_t dy = -3; dy <= 3; ++dy)
        for (std::int32_t dx = -3; dx <= 3; ++dx) check(y + dy, x + dx);
    }
  }
  for (std::int32_t y : {INT32_MIN, INT32_MIN + 1, -1, 0, 1, INT32_MAX})
    for (std::int32_t x : {INT32_MIN, INT32_MIN + 1, -1, 0, 1, INT32_MAX}) check(y, x);
}
