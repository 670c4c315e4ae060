// SPDX-License-Identifier: MIT
// Tests for core/include/chatrl/q_function.hpp: values() (one pass over the tiles for all actions) equals
// value() for each action bit for bit, including sums whose saturating adds clip part-way, and indices
// outside the table clamp to its last weight; the plain-add sums taken while the table's bound allows them
// equal the saturating adds (kept here as the reference).
#include "chatrl/q_function.hpp"

#include <catch2/catch.hpp>

#include <array>
#include <cstdint>
#include <memory>

#include "chatrl/fixed.hpp"
#include "chatrl/host/real.hpp"
#include "chatrl/rng.hpp"

namespace {
template <class W>
W random_weight(chatrl::Pcg32& rng) {
  // Q16.16 raw values across the whole range half the time: 16 of them overflow a sum part-way.
  if (rng.below(2) == 0) return W::from_int(static_cast<std::int32_t>(rng.below(65535)) - 32767);
  return W::from_ratio(static_cast<std::int32_t>(rng.below(2001)) - 1000, 1000);
}

template <class W>
void check_values_equal_value(std::uint64_t seed) {
  using Q = chatrl::QFunction<W, 3, 32>;
  auto q = std::make_unique<Q>();
  chatrl::Pcg32 rng(seed, 3);
  for (std::size_t a = 0; a < 3; ++a)
    for (std::uint32_t i = 0; i < 32; ++i) q->set(a, i, random_weight<W>(rng));
  for (int s = 0; s < 500; ++s) {
    std::array<std::uint32_t, 16> tiles{};
    for (auto& t : tiles) t = rng.below(40);  // 32..39 clamp to weight 31
    std::array<W, 3> v{};
    q->values(tiles, v);
    for (std::size_t a = 0; a < 3; ++a) {
      CAPTURE(seed, s, a);
      REQUIRE(v[a] == q->value(tiles, a));
    }
  }
}
}  // namespace

TEST_CASE("q_function: values() equals value() per action, saturating sums included", "[q_function]") {
  const std::uint64_t seed = GENERATE(as<std::uint64_t>{}, 1, 2, 3);
  check_values_equal_value<chatrl::Q16_16>(seed);
  check_values_equal_value<chatrl::RealD>(seed);
}

TEST_CASE("q_function: a saturated partial sum is not undone by later negative weights", "[q_function]") {
  // The order matters: 30000 + 30000 clips at 32768 - 2^-16, then - 30000 gives 2768 - 2^-16, not 30000.
  chatrl::QFunction<chatrl::Q16_16, 2, 4> q;
  q.set(1, 0, chatrl::Q16_16::from_int(30000));
  q.set(1, 1, chatrl::Q16_16::from_int(-30000));
  const std::array<std::uint32_t, 3> tiles = {0, 0, 1};
  std::array<chatrl::Q16_16, 2> v{};
  q.values(tiles, v);
  CHECK(v[0] == chatrl::Q16_16{});
  CHECK(v[1] == chatrl::Q16_16::max() - chatrl::Q16_16::from_int(30000));
  CHECK(v[1] == q.value(tiles, 1));
}

namespace {
/// value() before the bounded plain-add path: the saturating adds in tile order (the reference).
template <class Q, std::size_t N>
typename Q::weight_type value_before(const Q& q, const std::array<std::uint32_t, N>& tiles, std::size_t a) {
  typename Q::weight_type sum{};
  for (std::uint32_t t : tiles) sum += q.weight(a, t);
  return sum;
}
}  // namespace

TEST_CASE("q_function: the plain-add sums equal the saturating adds, on both sides of the bound", "[q_function]") {
  using W = chatrl::Q16_16;
  using Q = chatrl::QFunction<W, 3, 64>;
  chatrl::Pcg32 rng(11, 4);
  for (int round = 0; round < 40; ++round) {
    auto q = std::make_unique<Q>();
    // Weights up to 2^k raw: with 20 tiles, k <= 26 keeps 20 x bound below 2^31 (plain adds), k >= 27 may not.
    const std::uint32_t k = 10 + static_cast<std::uint32_t>(round) % 22;
    for (int n = 0; n < 400; ++n) {
      const auto r = static_cast<std::int32_t>(rng.next_u32() >> (32 - k)) - (std::int32_t{1} << (k - 1));
      const std::size_t a = rng.below(3);
      const std::uint32_t i = rng.below(64);
      if (n % 2 == 0) {
        q->set(a, i, W::from_raw(r));
      } else {
        q->add(a, i, W::from_raw(r / 4));
      }
      std::array<std::uint32_t, 20> tiles{};
      for (auto& t : tiles) t = rng.below(70);  // 64..69 clamp to the last weight
      std::array<W, 3> v{};
      q->values(tiles, v);
      for (std::size_t b = 0; b < 3; ++b) {
        CAPTURE(round, n, b);
        REQUIRE(v[b] == value_before(*q, tiles, b));
        REQUIRE(q->value(tiles, b) == value_before(*q, tiles, b));
      }
    }
    q->clear();
    const std::array<std::uint32_t, 2> two = {0, 1};
    REQUIRE(q->value(two, 0) == W{});
  }
  // A sum that saturates part-way after the table's bound grew past max / N takes the saturating path.
  Q q;
  q.set(0, 0, W::from_ratio(1, 4));
  const std::array<std::uint32_t, 4> tiles = {0, 1, 1, 2};
  REQUIRE(q.value(tiles, 0) == W::from_ratio(1, 4));
  q.set(0, 1, W::from_int(20000));
  q.add(0, 2, W::from_int(-5000));
  REQUIRE(q.value(tiles, 0) == value_before(q, tiles, 0));
  REQUIRE(q.value(tiles, 0) == W::max() - W::from_int(5000));
}
