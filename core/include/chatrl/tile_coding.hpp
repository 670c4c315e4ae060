// SPDX-License-Identifier: MIT
// tile_coding.hpp: CMAC tile coding (Albus 1981) with integer-only index computation, identical on every
// target. Two layouts: per_variable (one 1-D tiling group per state variable, tiling j offset by j/N of a
// width: the Keepaway layout, KA LinearSarsaAgent::loadTiles) and joint (all variables in one group,
// tiling j offset by j*(2i+1)/N of a width in dimension i: Sutton's tiles3). Inputs are quantised to Q16.16;
// q_i = floor(x_i * N / w_i) is one 32x64 multiply and a shift by a compile-time reciprocal (no run-time
// division; a periodic variable costs one integer modulo); each tile's coordinates are hashed by the specified hash below into a power-of-two table.
// Cost per call: NUM_INPUTS multiplies, NUM_ACTIVE hashes (4 multiplies each); output in a caller array.
#pragma once

#include "chatrl/fixed.hpp"

#include <array>
#include <cstddef>
#include <cstdint>

namespace chatrl {

enum class TileLayout : std::uint8_t { per_variable, joint };

namespace detail {

/// MurmurHash3's 32-bit finaliser: a bijection with full avalanche.
constexpr std::uint32_t fmix32(std::uint32_t h) noexcept {
  h ^= h >> 16;
  h *= 0x85EBCA6BU;
  h ^= h >> 13;
  h *= 0xC2B2AE35U;
  h ^= h >> 16;
  return h;
}

constexpr bool is_pow2(std::size_t n) noexcept { return n != 0 && (n & (n - 1)) == 0; }

constexpr int log2_exact(std::size_t n) noexcept {
  int k = 0;
  while ((std::size_t{1} << k) < n) ++k;
  return k;
}

}  // namespace detail

/// The specified tile hash. Tile (group g, tiling j, coordinates c_0..c_k) maps to
///   h = (g * NUM_TILINGS + j) * 0x85EBCA77 + 0x165667B1;  for each c_i: h = fmix32(h + c_i * 0x9E3779B1)
///   index = h & (MEMORY - 1), all in uint32 arithmetic (coordinates as two's complement uint32).
constexpr std::uint32_t tile_hash_seed(std::uint32_t group, std::uint32_t tiling, std::uint32_t num_tilings) noexcept {
  return (group * num_tilings + tiling) * 0x85EBCA77U + 0x165667B1U;
}
constexpr std::uint32_t tile_hash_step(std::uint32_t h, std::int32_t coordinate) noexcept {
  return detail::fmix32(h + static_cast<std::uint32_t>(coordinate) * 0x9E3779B1U);
}

/// Spec requirements (a struct of constexpr members):
///   NUM_INPUTS, NUM_TILINGS (power of two), MEMORY (power of two), LAYOUT (TileLayout),
///   WIDTHS: std::array<Q16_16, NUM_INPUTS>, tile width per variable in the variable's units,
///   WRAP_TILES: std::array<std::uint32_t, NUM_INPUTS>, 0 or the number of tiles per period (angles).
template <class Spec>
class TileCoder {
 public:
  static constexpr std::size_t NUM_INPUTS = Spec::NUM_INPUTS;
  static constexpr std::size_t NUM_TILINGS = Spec::NUM_TILINGS;
  static constexpr std::size_t MEMORY = Spec::MEMORY;
  static constexpr TileLayout LAYOUT = Spec::LAYOUT;
  static constexpr std::size_t NUM_GROUPS = LAYOUT == TileLayout::per_variable ? NUM_INPUTS : 1;
  static constexpr std::size_t NUM_ACTIVE = NUM_GROUPS * NUM_TILINGS;
  static constexpr int TILING_SHIFT = detail::log2_exact(NUM_TILINGS);
  using Input = Q16_16;
  using Tiles = std::array<std::uint32_t, NUM_ACTIVE>;

  static_assert(NUM_INPUTS >= 1, "a tile coder needs at least one input");
  static_assert(detail::is_pow2(NUM_TILINGS), "NUM_TILINGS must be a power of two: offsets divide by it with a shift");
  static_assert(detail::is_pow2(MEMORY), "MEMORY must be a power of two: the hash is masked, not divided");
  static_assert(MEMORY <= (std::size_t{1} << 31), "tile indices are uint32");
  static_assert(Spec::WIDTHS.size() == NUM_INPUTS && Spec::WRAP_TILES.size() == NUM_INPUTS,
                "WIDTHS and WRAP_TILES need one entry per input");

  /// SCALE_i = round(NUM_TILINGS * 2^32 / width_raw_i): q_i = (x_raw * SCALE_i) >> 32 = floor(x * N / w_i).
  static constexpr std::array<std::int64_t, NUM_INPUTS> SCALES = [] {
    std::array<std::int64_t, NUM_INPUTS> s{};
    for (std::size_t i = 0; i < NUM_INPUTS; ++i) {
      const std::int64_t w = Spec::WIDTHS[i].raw();
      s[i] = w > 0 ? ((static_cast<std::int64_t>(NUM_TILINGS) << 32) + w / 2) / w : 0;
    }
    return s;
  }();
  static_assert([] {
    for (std::size_t i = 0; i < NUM_INPUTS; ++i)
      if (Spec::WIDTHS[i].raw() <= 0 || SCALES[i] >= (std::int64_t{1} << 31)) return false;
    return true;
  }(), "every tile width must be positive and at least NUM_TILINGS * 2^-15 (so x_raw * SCALE fits in int64)");

  /// Sub-tile coordinate q_i = floor(x_i * NUM_TILINGS / width_i) of one input (already in Q16.16).
  static constexpr std::int32_t quantize(std::size_t i, Input x) noexcept {
    return static_cast<std::int32_t>((std::int64_t{x.raw()} * SCALES[i]) >> 32);
  }

  /// The NUM_ACTIVE tile indices (each < MEMORY) of state x; S is any chatrl scalar (Fixed or Real).
  template <class S>
  static constexpr void active_tiles(const std::array<S, NUM_INPUTS>& x, Tiles& out) noexcept {
    std::array<std::int32_t, NUM_INPUTS> q{};
    for (std::size_t i = 0; i < NUM_INPUTS; ++i) q[i] = quantize(i, convert<Input>(x[i]));
    constexpr std::uint32_t mask = static_cast<std::uint32_t>(MEMORY - 1);
    constexpr auto nt = static_cast<std::uint32_t>(NUM_TILINGS);
    if constexpr (LAYOUT == TileLayout::per_variable) {
      for (std::size_t g = 0; g < NUM_INPUTS; ++g) {
        for (std::uint32_t j = 0; j < nt; ++j) {
          const std::uint32_t h = tile_hash_step(tile_hash_seed(static_cast<std::uint32_t>(g), j, nt),
                                                 coordinate(g, q[g], static_cast<std::int32_t>(j)));
          out[g * NUM_TILINGS + j] = h & mask;
        }
      }
    } else {
      for (std::uint32_t j = 0; j < nt; ++j) {
        std::uint32_t h = tile_hash_seed(0, j, nt);
        for (std::size_t i = 0; i < NUM_INPUTS; ++i) {
          const auto offset = static_cast<std::int32_t>((j * (2 * i + 1)) % NUM_TILINGS);
          h = tile_hash_step(h, coordinate(i, q[i], offset));
        }
        out[j] = h & mask;
      }
    }
  }

 private:
  /// Tile coordinate of sub-tile q under offset o (in 1/N tiles): floor((q + o) / N), wrapped if periodic.
  static constexpr std::int32_t coordinate(std::size_t i, std::int32_t q, std::int32_t o) noexcept {
    const std::int64_t shifted = std::int64_t{q} + o;
    std::int64_t c = shifted >> TILING_SHIFT;  // floor division by a power of two
    const std::uint32_t wrap = Spec::WRAP_TILES[i];
    if (wrap != 0) {
      c %= static_cast<std::int64_t>(wrap);
      if (c < 0) c += wrap;
    }
    return static_cast<std::int32_t>(c);
  }
};

}  // namespace chatrl
