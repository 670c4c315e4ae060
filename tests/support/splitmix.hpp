// SPDX-License-Identifier: MIT
// tests/support/splitmix.hpp: splitmix64, the test inputs' random stream (fixed seeds, the same numbers on every
// platform and standard library, unlike <random>'s distributions).
#pragma once

#include <cstdint>

namespace chatrl::test {

inline std::uint64_t splitmix64(std::uint64_t& s) noexcept {
  std::uint64_t z = (s += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

}  // namespace chatrl::test
