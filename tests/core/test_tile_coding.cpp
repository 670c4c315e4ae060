// SPDX-License-Identifier: MIT
// Tests for core/include/chatrl/tile_coding.hpp on the Keepaway-style per-variable layout (32 tilings per
// variable) and Sutton's joint layout: counts, offsets, locality, wrap, and identical fixed/float indices.
#include "chatrl/tile_coding.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <set>

#include "chatrl/host/real.hpp"
#include "chatrl/rng.hpp"

using chatrl::Q16_16;
using chatrl::TileLayout;

namespace {

struct PerVariable {
  static constexpr std::size_t NUM_INPUTS = 3, NUM_TILINGS = 32, MEMORY = std::size_t{1} << 16;
  static constexpr TileLayout LAYOUT = TileLayout::per_variable;
  // Widths exactly representable with an exact reciprocal (2^k), so offsets are exact.
  static constexpr std::array<Q16_16, NUM_INPUTS> WIDTHS = {Q16_16::from_int(2), Q16_16::from_int(4),
                                                            Q16_16::from_ratio(1, 2)};
  static constexpr std::array<std::uint32_t, NUM_INPUTS> WRAP_TILES = {0, 0, 0};
};

struct Joint {
  static constexpr std::size_t NUM_INPUTS = 2, NUM_TILINGS = 8, MEMORY = 4096;
  static constexpr TileLayout LAYOUT = TileLayout::joint;
  static constexpr std::array<Q16_16, NUM_INPUTS> WIDTHS = {Q16_16::from_ratio(17, 80), Q16_16::from_ratio(14, 800)};
  static constexpr std::array<std::uint32_t, NUM_INPUTS> WRAP_TILES = {0, 0};
};

struct Wrapped {
  static constexpr std::size_t NUM_INPUTS = 1, NUM_TILINGS = 4, MEMORY = 1024;
  static constexpr TileLayout LAYOUT = TileLayout::per_variable;
  static constexpr std::array<Q16_16, NUM_INPUTS> WIDTHS = {Q16_16::from_int(45)};  // 8 tiles per 360 degrees
  static constexpr std::array<std::uint32_t, NUM_INPUTS> WRAP_TILES = {8};
};

template <class Coder, class S>
typename Coder::Tiles tiles_of(const std::array<S, Coder::NUM_INPUTS>& x) {
  typename Coder::Tiles t{};
  Coder::active_tiles(x, t);
  return t;
}

}  // namespace

TEST_CASE("tile_coding: per-variable layout activates exactly 32 tiles per variable", "[tile_coding]") {
  using C = chatrl::TileCoder<PerVariable>;
  static_assert(C::NUM_ACTIVE == 3 * 32, "13 x 32 in Keepaway; 3 x 32 here");
  const auto t = tiles_of<C>(std::array<Q16_16, 3>{Q16_16::from_double(1.3), Q16_16::from_double(-7.2),
                                                   Q16_16::from_double(0.01)});
  for (auto i : t) CHECK(i < PerVariable::MEMORY);
  // One tile per tiling. Hashing 96 tiles into 65536 slots collides with probability 1 - e^(-96*95/2/65536)
  // = 6.7 %: this state has one collision; over 2000 random states the mean must match the birthday bound.
  CHECK(std::set<std::uint32_t>(t.begin(), t.end()).size() >= 95);
  chatrl::Pcg32 rng(6, 6);
  double collisions = 0;
  for (int i = 0; i < 2000; ++i) {
    std::array<Q16_16, 3> x{};
    for (auto& xi : x) xi = Q16_16::from_raw(static_cast<std::int32_t>(rng.next_u32()) >> 10);
    const auto u = tiles_of<C>(x);
    collisions += 96.0 - static_cast<double>(std::set<std::uint32_t>(u.begin(), u.end()).size());
  }
  CHECK(collisions / 2000 == Approx(96.0 * 95.0 / 2.0 / 65536.0).margin(0.03));
}

TEST_CASE("tile_coding: moving one variable by width/32 changes exactly one of its tilings", "[tile_coding]") {
  using C = chatrl::TileCoder<PerVariable>;
  chatrl::Pcg32 rng(21, 0);
  for (int trial = 0; trial < 2000; ++trial) {
    const std::size_t v = rng.below(3);
    std::array<Q16_16, 3> x{};
    for (auto& xi : x) xi = Q16_16::from_raw(static_cast<std::int32_t>(rng.next_u32()) >> 12);
    auto y = x;
    y[v] = y[v] + PerVariable::WIDTHS[v] / 32;
    const auto a = tiles_of<C>(x), b = tiles_of<C>(y);
    int changed_v = 0, changed_other = 0;
    for (std::size_t i = 0; i < C::NUM_ACTIVE; ++i) {
      if (a[i] != b[i]) (i / 32 == v ? changed_v : changed_other)++;
    }
    CAPTURE(trial, v, x[v].raw());
    REQUIRE(changed_v == 1);
    REQUIRE(changed_other == 0);
  }
}

TEST_CASE("tile_coding: inputs a full tile-width apart share no tile of that variable", "[tile_coding]") {
  using C = chatrl::TileCoder<PerVariable>;
  const std::array<Q16_16, 3> x = {Q16_16::from_double(0.7), Q16_16{}, Q16_16{}};
  auto y = x;
  y[0] = y[0] + PerVariable::WIDTHS[0];
  const auto a = tiles_of<C>(x), b = tiles_of<C>(y);
  for (std::size_t j = 0; j < 32; ++j) CHECK(a[j] != b[j]);
  for (std::size_t j = 32; j < C::NUM_ACTIVE; ++j) CHECK(a[j] == b[j]);
}

TEST_CASE("tile_coding: fixed and float inputs give identical indices", "[tile_coding]") {
  using C = chatrl::TileCoder<Joint>;
  chatrl::Pcg32 rng(8, 8);
  for (int i = 0; i < 10000; ++i) {
    const auto p = Q16_16::from_raw(static_cast<std::int32_t>(rng.below(111411)) - 78643);  // [-1.2, 0.5)
    const auto v = Q16_16::from_raw(static_cast<std::int32_t>(rng.below(9175)) - 4588);     // [-0.07, 0.07)
    const auto fixed = tiles_of<C>(std::array<Q16_16, 2>{p, v});
    const auto real = tiles_of<C>(std::array<chatrl::RealD, 2>{chatrl::RealD::from_double(p.to_double()),
                                                               chatrl::RealD::from_double(v.to_double())});
    REQUIRE(fixed == real);
  }
}

TEST_CASE("tile_coding: joint layout offsets tiling j by j*(2i+1)/N widths (Sutton's tiles3)", "[tile_coding]") {
  using C = chatrl::TileCoder<Joint>;
  static_assert(C::NUM_ACTIVE == 8, "one tile per tiling");
  // q = floor(x * 8 / w); x = 0 and x = w/8 - lsb share every tile; crossing q = 1 changes only the tilings
  // whose offset (j * 1) % 8 puts a boundary there: (q + j) % 8 == 0 at q = 1 -> j = 7.
  const auto w0 = Joint::WIDTHS[0];
  const auto a = tiles_of<C>(std::array<Q16_16, 2>{Q16_16{}, Q16_16{}});
  const auto b = tiles_of<C>(std::array<Q16_16, 2>{w0 / 8 + Q16_16::lsb(), Q16_16{}});
  int changed = 0;
  for (std::size_t j = 0; j < 8; ++j) changed += a[j] != b[j];
  CHECK(changed == 1);
  CHECK(a[7] != b[7]);
}

TEST_CASE("tile_coding: a periodic variable wraps: 0 and 360 degrees share every tile", "[tile_coding]") {
  using C = chatrl::TileCoder<Wrapped>;
  const auto a = tiles_of<C>(std::array<Q16_16, 1>{Q16_16::from_int(10)});
  const auto b = tiles_of<C>(std::array<Q16_16, 1>{Q16_16::from_int(370)});
  const auto c = tiles_of<C>(std::array<Q16_16, 1>{Q16_16::from_int(-350)});
  CHECK(a == b);
  CHECK(a == c);
}

TEST_CASE("tile_coding: the hash is the specified one", "[tile_coding]") {
  // Pinned values: any change to the hash changes every exported weight table, so it must be deliberate.
  CHECK(chatrl::tile_hash_seed(0, 0, 32) == 0x165667B1U);
  CHECK(chatrl::tile_hash_step(0x165667B1U, 0) == chatrl::detail::fmix32(0x165667B1U));
  CHECK(chatrl::detail::fmix32(0) == 0);
  CHECK(chatrl::detail::fmix32(1) == 0x514E28B7U);  // MurmurHash3 fmix32(1)
}
