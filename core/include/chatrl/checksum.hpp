// SPDX-License-Identifier: MIT
// checksum.hpp: FNV-1a (32-bit) over the raw two's complement bytes of Fixed values, little-endian, so a
// weight table hashes to the same number on every target: the host-vs-MCU identity check prints it.
#pragma once

#include "chatrl/fixed.hpp"

#include <array>
#include <cstddef>
#include <cstdint>

namespace chatrl {

inline constexpr std::uint32_t FNV1A_OFFSET = 2166136261U;
inline constexpr std::uint32_t FNV1A_PRIME = 16777619U;

constexpr std::uint32_t fnv1a_u32(std::uint32_t h, std::uint32_t v) noexcept {
  for (int b = 0; b < 4; ++b) {
    h ^= (v >> (8 * b)) & 0xFFU;
    h *= FNV1A_PRIME;
  }
  return h;
}

/// Checksum of a (possibly nested) std::array of Fixed values, in index order.
template <class R, int F, class O, class Rd>
constexpr std::uint32_t checksum(const Fixed<R, F, O, Rd>& x, std::uint32_t h = FNV1A_OFFSET) noexcept {
  return fnv1a_u32(h, static_cast<std::uint32_t>(static_cast<std::int32_t>(x.raw())));
}
template <class T, std::size_t N>
constexpr std::uint32_t checksum(const std::array<T, N>& a, std::uint32_t h = FNV1A_OFFSET) noexcept {
  for (const auto& x : a) h = checksum(x, h);
  return h;
}

}  // namespace chatrl
