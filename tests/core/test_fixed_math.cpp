// SPDX-License-Identifier: MIT
// Tests for core/include/chatrl/fixed_math.hpp: exp exhaustively on [-16, 0] against the correctly rounded
// value, log/sqrt/sin/cos/atan2 against long double libm with stated LSB bounds, and the domain edges.
#include "chatrl/fixed_math.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>

#include "chatrl/rng.hpp"

using chatrl::Fixed;
using chatrl::Q16_16;

namespace {
template <class F>
long double lsb_error(F got, long double exact) {
  return std::fabs(static_cast<long double>(got.raw()) - exact * static_cast<long double>(F::ONE_RAW));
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
