// SPDX-License-Identifier: MIT
// Tests for core/include/chatrl/rng.hpp: PCG32's published known-answer vector, unbiased below(n), and the
// fixed-point uniform01 range, so every target is known to draw the same stream.
#include "chatrl/rng.hpp"

#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <cstdint>

#include "chatrl/host/real.hpp"

TEST_CASE("rng: PCG32 matches the reference pcg32-demo vector for seed 42, stream 54", "[rng]") {
  // pcg-c-basic's pcg32-demo prints these for pcg32_srandom_r(&rng, 42u, 54u).
  chatrl::Pcg32 rng(42U, 54U);
  const std::array<std::uint32_t, 6> expected = {0xa15c02b7U, 0x7b47f409U, 0xba1d3330U,
                                                 0x83d2f293U, 0xbfa4784bU, 0xcbed606eU};
  for (auto e : expected) CHECK(rng.next_u32() == e);
}

TEST_CASE("rng: same seed and stream give the same sequence, other streams differ", "[rng]") {
  chatrl::Pcg32 a(1, 2), b(1, 2), c(1, 3);
  int same = 0;
  for (int i = 0; i < 1000; ++i) {
    const auto x = a.next_u32();
    REQUIRE(x == b.next_u32());
    if (x == c.next_u32()) ++same;
  }
  CHECK(same < 3);
}

TEST_CASE("rng: below(n) is uniform within a chi-square bound and never reaches n", "[rng]") {
  chatrl::Pcg32 rng(9, 9);
  for (std::uint32_t n : {1U, 2U, 3U, 7U, 12U, 1000U}) {
    std::array<int, 1000> counts{};
    const int draws = 200 * static_cast<int>(n);
    for (int i = 0; i < draws; ++i) {
      const auto v = rng.below(n);
      REQUIRE(v < n);
      ++counts[v];
    }
    double chi2 = 0;
    for (std::uint32_t k = 0; k < n; ++k) chi2 += (counts[k] - 200.0) * (counts[k] - 200.0) / 200.0;
    CAPTURE(n, chi2);
    // 99.9 % quantile of chi-square with n - 1 dof is below n - 1 + 5 sqrt(2 (n - 1)) + 12 for these n.
    CHECK(chi2 <= static_cast<double>(n - 1) + 5.0 * std::sqrt(2.0 * (n - 1)) + 12.0);
  }
  CHECK(rng.below(0) == 0);
}

TEST_CASE("rng: uniform01 lies in the half-open unit interval with mean 1/2 for fixed and float", "[rng]") {
  chatrl::Pcg32 rng(4, 4);
  double sum_fixed = 0, sum_real = 0;
  const int n = 100000;
  for (int i = 0; i < n; ++i) {
    const auto u = rng.uniform01<chatrl::Q16_16>();
    REQUIRE(u >= chatrl::Q16_16{});
    REQUIRE(u < chatrl::Q16_16::one());
    sum_fixed += u.to_double();
    const auto r = rng.uniform01<chatrl::RealD>();
    REQUIRE(r.value() >= 0.0);
    REQUIRE(r.value() < 1.0);
    sum_real += r.value();
  }
  // std of the mean of n uniforms: 1 / sqrt(12 n) = 9.1e-4; 5 sigma.
  CHECK(std::abs(sum_fixed / n - 0.5) < 5 * 9.2e-4);
  CHECK(std::abs(sum_real / n - 0.5) < 5 * 9.2e-4);
  chatrl::Pcg32 a(4, 5);
  const auto u = a.uniform01<chatrl::Fixed<std::int32_t, 30>>();
  chatrl::Pcg32 b(4, 5);
  CHECK(u.raw() == static_cast<std::int32_t>(b.next_u32() >> 2));  // the top 30 bits, exactly
}
