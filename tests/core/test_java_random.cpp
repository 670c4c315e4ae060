// SPDX-License-Identifier: MIT
// test_java_random.cpp: core/include/chatrl/java_random.hpp against java.util.Random. The vectors are Java's
// (new Random(0).nextInt() = -1155484576 and nextGaussian() = 0.8025330637390305 are the well-known values; the
// rest from a transcription of java.util.Random's LCG, next(bits), nextInt(bound) and the polar nextGaussian
// that reproduces those two), covering nextInt's power-of-two and rejection branches and nextGaussian's cache.
#include "chatrl/java_random.hpp"

#include <catch2/catch.hpp>

#include <array>
#include <cstdint>

TEST_CASE("java random: nextInt, nextInt(bound) and nextBoolean are java.util.Random's", "[core][java_random]") {
  chatrl::JavaRandom r(0);
  CHECK(r.next_int() == -1155484576);

  chatrl::JavaRandom big(0);  // a bound near 2^31: the rejection branch
  const std::array<std::int32_t, 6> expect_big = {516548029, 1302116447, 1368843515, 663681053, 1182054491, 251269761};
  for (std::int32_t e : expect_big) CHECK(big.next_int(1500000000) == e);

  chatrl::JavaRandom small(42);  // an odd bound, then a power of two (n * next(31) >> 31)
  const std::array<std::int32_t, 8> expect7 = {1, 5, 6, 3, 5, 4, 1, 3};
  for (std::int32_t e : expect7) CHECK(small.next_int(7) == e);
  const std::array<std::int32_t, 4> expect16 = {10, 1, 14, 7};
  for (std::int32_t e : expect16) CHECK(small.next_int(16) == e);

  chatrl::JavaRandom b(0);
  const std::array<bool, 8> expect_b = {true, true, false, true, true, false, true, false};
  for (bool e : expect_b) CHECK(b.next_boolean() == e);
}

TEST_CASE("java random: (int) nextGaussian() is Java's, pairs and all", "[core][java_random]") {
  chatrl::JavaRandom g(0);  // Java: 0.8025..., then the cached second value of each pair, ...
  const std::array<std::int32_t, 12> expect = {0, 0, 2, 0, 0, -1, 0, 0, 0, 0, 0, 0};
  for (std::int32_t e : expect) CHECK(g.next_gaussian_int() == e);
}
