// SPDX-License-Identifier: MIT
// Tests for core/include/chatrl/fixed.hpp: construction, rounding, saturation and wrap at the limits,
// division by zero, NaN/Inf conversion, and the fixed product against exact arithmetic.
#include "chatrl/fixed.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <limits>

#include "chatrl/rng.hpp"

using chatrl::Fixed;
using chatrl::Q16_16;

// Compile-time facts: a literal costs no run-time float.
static_assert(Q16_16::from_double(1.5).raw() == 98304, "1.5 in Q16.16 is 3 * 2^15");
static_assert(Q16_16::from_ratio(1, 3).raw() == 21845, "1/3 rounds to nearest: 65536 / 3 = 21845.33");
static_assert(Q16_16::from_ratio(-1, 3).raw() == -21845, "rounding is symmetric about zero");
static_assert(Q16_16::from_int(-2).raw() == -131072, "from_int scales by 2^16");
static_assert(Q16_16::INT_BITS == 15, "Q16.16 keeps 15 integer bits beside the sign");
static_assert((Q16_16::from_int(3) * Q16_16::from_ratio(1, 2)).raw() == 98304, "constexpr multiply");

TEST_CASE("fixed: addition and subtraction saturate at the limits", "[fixed]") {
  const auto mx = Q16_16::max(), mn = Q16_16::min(), one = Q16_16::lsb();
  CHECK((mx + one) == mx);
  CHECK((mn - one) == mn);
  CHECK((mx + mx) == mx);
  CHECK((mn + mn) == mn);
  CHECK((-mn) == mx);  // -(-2^31) does not fit: saturates to 2^31 - 1
  CHECK((mx - mn) == mx);
  CHECK((mn - mx) == mn);
}

static_assert((Q16_16::max() + Q16_16::lsb()) == Q16_16::max() && (Q16_16::min() - Q16_16::lsb()) == Q16_16::min(),
              "constexpr saturating add and subtract");

namespace {
/// a + b and a - b against the exact int64 sum and difference narrowed (the form before the overflow builtins).
template <class F>
bool add_sub_exact(typename F::rep a, typename F::rep b) {
  const F fa = F::from_raw(a), fb = F::from_raw(b);
  return (fa + fb) == F::from_wide_raw(std::int64_t{a} + std::int64_t{b}) &&
         (fa - fb) == F::from_wide_raw(std::int64_t{a} - std::int64_t{b});
}
}  // namespace

TEST_CASE("fixed: add and subtract equal the exact sum narrowed, for every Rep and policy", "[fixed]") {
  using Q4_int8 = Fixed<std::int8_t, 4>;
  using Q4_int8_wrap = Fixed<std::int8_t, 4, chatrl::wrap>;
  for (int a = -128; a <= 127; ++a)
    for (int b = -128; b <= 127; ++b) {
      CAPTURE(a, b);
      REQUIRE(add_sub_exact<Q4_int8>(static_cast<std::int8_t>(a), static_cast<std::int8_t>(b)));
      REQUIRE(add_sub_exact<Q4_int8_wrap>(static_cast<std::int8_t>(a), static_cast<std::int8_t>(b)));
    }
  chatrl::Pcg32 rng(5, 1);
  for (int i = 0; i < 1000000; ++i) {
    const auto a = static_cast<std::int32_t>(rng.next_u32()) >> rng.below(32);
    const auto b = static_cast<std::int32_t>(rng.next_u32()) >> rng.below(32);
    CAPTURE(a, b);
    REQUIRE(add_sub_exact<Q16_16>(a, b));
    REQUIRE(add_sub_exact<Fixed<std::int32_t, 16, chatrl::wrap>>(a, b));
    REQUIRE(add_sub_exact<Fixed<std::int16_t, 8>>(static_cast<std::int16_t>(a >> 16), static_cast<std::int16_t>(b)));
  }
  for (std::int32_t a : {INT32_MIN, INT32_MIN + 1, -1, 0, 1, INT32_MAX - 1, INT32_MAX})
    for (std::int32_t b : {INT32_MIN, INT32_MIN + 1, -1, 0, 1, INT32_MAX - 1, INT32_MAX}) {
      CAPTURE(a, b);
      REQUIRE(add_sub_exact<Q16_16>(a, b));
    }
}

TEST_CASE("fixed: multiplication saturates and rounds to nearest, ties away from zero", "[fixed]") {
  const auto mx = Q16_16::max(), mn = Q16_16::min();
  CHECK((mx * Q16_16::from_int(2)) == mx);
  CHECK((mn * Q16_16::from_int(2)) == mn);
  CHECK((mn * Q16_16::from_int(-1)) == mx);
  CHECK((mn * mn) == mx);
  const auto half = Q16_16::from_ratio(1, 2);
  CHECK((Q16_16::from_raw(1) * half).raw() == 1);    // 0.5 LSB rounds away from zero
  CHECK((Q16_16::from_raw(-1) * half).raw() == -1);
  CHECK((Q16_16::from_raw(3) * half).raw() == 2);    // 1.5 LSB
  using T = Fixed<std::int32_t, 16, chatrl::saturate, chatrl::truncate>;
  CHECK((T::from_raw(1) * T::from_ratio(1, 2)).raw() == 0);   // floor
  CHECK((T::from_raw(-1) * T::from_ratio(1, 2)).raw() == -1);  // floor, toward -inf
}

TEST_CASE("fixed: wrap policy keeps the low bits", "[fixed]") {
  using W = Fixed<std::int32_t, 16, chatrl::wrap>;
  CHECK((W::max() + W::lsb()) == W::min());
  CHECK((W::min() - W::lsb()) == W::max());
  using W16 = Fixed<std::int16_t, 8, chatrl::wrap>;
  CHECK((W16::from_int(127) + W16::from_int(1)).raw() == std::numeric_limits<std::int16_t>::min());
}

TEST_CASE("fixed: division by zero saturates toward the dividend's sign", "[fixed]") {
  const auto zero = Q16_16{};
  CHECK((Q16_16::from_int(1) / zero) == Q16_16::max());
  CHECK((Q16_16::from_int(-1) / zero) == Q16_16::min());
  CHECK((zero / zero) == zero);
  CHECK((Q16_16::from_int(5) / 0) == Q16_16::max());
  CHECK(Q16_16::from_ratio(1, 0) == Q16_16::max());
  CHECK(Q16_16::from_ratio(-7, 0) == Q16_16::min());
  CHECK((Q16_16::min() / Q16_16::from_int(-1)) == Q16_16::max());
  CHECK((Q16_16::from_int(1) / Q16_16::from_int(3)).raw() == 21845);
  CHECK((Q16_16::from_int(2) / Q16_16::from_int(3)).raw() == 43691);  // 43690.67 rounds up
}

TEST_CASE("fixed: conversion of NaN, infinities and out-of-range doubles is defined", "[fixed]") {
  CHECK(Q16_16::from_double(std::numeric_limits<double>::quiet_NaN()) == Q16_16{});
  CHECK(Q16_16::from_double(std::numeric_limits<double>::infinity()) == Q16_16::max());
  CHECK(Q16_16::from_double(-std::numeric_limits<double>::infinity()) == Q16_16::min());
  CHECK(Q16_16::from_double(1e300) == Q16_16::max());
  CHECK(Q16_16::from_double(-1e300) == Q16_16::min());
  CHECK(Q16_16::from_double(32767.99999) == Q16_16::max());
  CHECK(Q16_16::from_int(40000) == Q16_16::max());
  CHECK(Q16_16::from_int(INT64_MAX) == Q16_16::max());
  CHECK(Q16_16::from_int(INT64_MIN) == Q16_16::min());
  CHECK(Q16_16::from_double(-0.25).to_double() == -0.25);
  CHECK(Q16_16::from_double(2.7).to_int() == 2);
  CHECK(Q16_16::from_double(-2.7).to_int() == -3);  // floor
  CHECK(Q16_16::from_double(-2.5).round_to_int() == -3);
}

TEST_CASE("fixed: products and quotients are within half an LSB of exact arithmetic", "[fixed]") {
  chatrl::Pcg32 rng(7, 1);
  const double lsb = 1.0 / 65536.0;
  for (int i = 0; i < 100000; ++i) {
    const auto a = Q16_16::from_raw(static_cast<std::int32_t>(rng.next_u32()) >> 8);  // |a| < 128
    const auto b = Q16_16::from_raw(static_cast<std::int32_t>(rng.next_u32()) >> 8);
    CAPTURE(a.raw(), b.raw());
    const double exact = a.to_double() * b.to_double();
    REQUIRE(std::abs((a * b).to_double() - exact) <= 0.5 * lsb);
    if (b.raw() != 0) {
      const double q = a.to_double() / b.to_double();
      if (std::abs(q) < 32767) REQUIRE(std::abs((a / b).to_double() - q) <= 0.5 * lsb);
    }
  }
}

TEST_CASE("fixed: mixed-format product and conversion round once", "[fixed]") {
  using Q1_30 = chatrl::unit_t<Q16_16>;
  static_assert(Q1_30::FRAC_BITS == 30, "the unit format is Q1.30");
  const auto alpha = Q1_30::from_ratio(5, 100 * 416);  // keepaway: alpha / 416 tiles
  const auto delta = Q16_16::from_int(10);
  const auto step = chatrl::mul<Q16_16>(delta, alpha);
  CHECK(std::abs(step.to_double() - 10.0 * 0.05 / 416) <= 0.5 / 65536);
  CHECK(chatrl::convert<Q16_16>(Q1_30::from_ratio(1, 3)).raw() == 21845);
  CHECK(chatrl::convert<Q1_30>(Q16_16::from_int(5)) == Q1_30::max());  // 5 does not fit in Q1.30
}
