// SPDX-License-Identifier: MIT
// test_features.cpp: keepaway/features.hpp: the 13 state variables in the framework's order on a layout
// with known values, role ordering, angle range, the hand-coded rule, and the tile coder on the framework's
// widths (32 tilings per variable; a step of width/32 changes exactly one tiling; fixed and float agree).
#include "chatrl/domains/keepaway/features.hpp"
#include "chatrl/domains/keepaway/policies.hpp"
#include "chatrl/domains/keepaway/sim.hpp"
#include "chatrl/host/real.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <set>

using namespace chatrl;
using namespace chatrl::domains::keepaway;

namespace {
template <class S>
World<S> layout() {
  World<S> w{};
  auto v = [](double x, double y) { return Vec2<S>{S::from_double(x), S::from_double(y)}; };
  w.ball.pos = v(3.5, 0);
  w.players[0].pos = v(-6, -6);  // K3: far from K1
  w.players[1].pos = v(3, 0);    // K1: closest to the ball
  w.players[2].pos = v(3, 4);    // K2: 4 m from K1
  w.players[3].pos = v(0, 0);    // T2: 3 m from K1
  w.players[4].pos = v(5, 0);    // T1: 2 m from K1
  return w;
}
}  // namespace

TEMPLATE_TEST_CASE("features: 13 variables in the framework's order", "[keepaway][features]", Q16_16, RealD) {
  using S = TestType;
  const World<S> w = layout<S>();
  const Roles r = roles_of(w);
  CHECK(r.k[0] == 1);
  CHECK(r.k[1] == 2);
  CHECK(r.k[2] == 0);
  CHECK(r.t[0] == 4);
  CHECK(r.t[1] == 3);
  const Features<S> f = features_of(w);
  REQUIRE(f.size() == 13);
  const double k3k1 = std::hypot(9.0, 6.0), k3t1 = std::hypot(11.0, 6.0), k3t2 = std::hypot(6.0, 6.0);
  const double expect[13] = {3.0, 4.0, k3k1, 2.0, 3.0, 5.0, std::hypot(6.0, 6.0), 5.0, 0.0,
                             std::min(std::hypot(2.0, 4.0), std::hypot(3.0, 4.0)), std::min(k3t1, k3t2),
                             90.0,  // K2 straight up from K1; both takers on the x axis
                             // K3 direction from K1: (-9, -6); T2 at (-3, 0): angle between them
                             std::acos((27.0) / (k3k1 * 3.0)) * 180 / 3.141592653589793};
  for (std::size_t i = 0; i < 13; ++i) {
    CAPTURE(i);
    // Q16.16 distances are correctly rounded norms; angles go through CORDIC atan2 (2 LSB) times 57.3
    CHECK(f[i].to_double() == Approx(expect[i]).margin(2e-3));
  }
}

TEMPLATE_TEST_CASE("features: ordering and ranges over random worlds", "[keepaway][features]", Q16_16, RealD) {
  using S = TestType;
  Pcg32 rng(5, 9);
  for (int n = 0; n < 500; ++n) {
    World<S> w{};
    w.ball.pos = {rng.uniform(S::from_int(-10), S::from_int(10)), rng.uniform(S::from_int(-10), S::from_int(10))};
    for (auto& p : w.players) p.pos = {rng.uniform(S::from_int(-10), S::from_int(10)), rng.uniform(S::from_int(-10), S::from_int(10))};
    const Features<S> f = features_of(w);
    const Roles r = roles_of(w);
    CAPTURE(n);
    CHECK(f[K1_K2] <= f[K1_K3]);
    CHECK(f[K1_T1] <= f[K1_T2]);
    for (int k = 0; k < NUM_KEEPERS; ++k)
      CHECK(norm2(w.players[static_cast<std::size_t>(r.k[0])].pos - w.ball.pos) <=
            norm2(w.players[static_cast<std::size_t>(k)].pos - w.ball.pos));
    CHECK(f[K2_ANG_MIN].to_double() >= 0.0);
    CHECK(f[K2_ANG_MIN].to_double() <= 180.0 + 1e-3);
    CHECK(f[K3_ANG_MIN].to_double() >= 0.0);
    CHECK(f[K3_ANG_MIN].to_double() <= 180.0 + 1e-3);
    for (std::size_t i = 0; i < 13; ++i) CHECK(f[i].to_double() <= 28.3 + 180.0);
  }
}

TEST_CASE("features: the hand-coded rule", "[keepaway][policies]") {
  using S = RealD;
  Features<S> f{};
  f[K1_T1] = S::from_double(5.5);
  CHECK(hand_action(f) == 0);  // nearest taker over 5 m: hold
  f[K1_T1] = S::from_int(3);
  f[K2_T_MIN] = S::from_int(10);
  f[K2_ANG_MIN] = S::from_int(40);   // 4 x 10 + 40 = 80 < 90
  f[K3_T_MIN] = S::from_int(12);
  f[K3_ANG_MIN] = S::from_int(45);   // 48 + 45 = 93
  CHECK(hand_action(f) == 2);
  f[K2_ANG_MIN] = S::from_int(60);   // 100 > 93
  CHECK(hand_action(f) == 1);
  f[K2_T_MIN] = S::from_int(5);
  f[K2_ANG_MIN] = S::from_int(70);   // 90: a tie with Hold goes to Hold
  f[K3_T_MIN] = S::from_int(1);
  f[K3_ANG_MIN] = S::from_int(10);
  CHECK(hand_action(f) == 0);
}

TEST_CASE("features: tile coder on the framework's widths", "[keepaway][tile_coding]") {
  using Cmac = KeepawayCmac<std::size_t{1} << 14>;
  using Coder = TileCoder<Cmac>;
  static_assert(Coder::NUM_ACTIVE == 416, "13 variables x 32 tilings");
  const double widths[13] = {2, 2, 3, 2, 3, 2, 3, 3, 3, 4, 4, 10, 10};
  Pcg32 rng(3, 4);
  int groups = 0, full = 0;
  for (int n = 0; n < 200; ++n) {
    Features<Q16_16> f{};
    for (std::size_t i = 0; i < 13; ++i) f[i] = rng.uniform(Q16_16{}, Q16_16::from_int(i >= 11 ? 180 : 25));
    typename Coder::Tiles t{};
    Coder::active_tiles(f, t);
    for (auto idx : t) CHECK(idx < Cmac::MEMORY);
    for (std::size_t v = 0; v < 13; ++v) {
      // each variable has one tile per tiling; hashed into 2^14 slots, two of the 32 share a slot with
      // probability about 32 x 31 / 2 / 2^14 = 3 % (birthday bound), so count, don't require
      std::set<std::uint32_t> distinct(t.begin() + static_cast<std::ptrdiff_t>(v * 32),
                                       t.begin() + static_cast<std::ptrdiff_t>(v * 32 + 32));
      CHECK(distinct.size() >= 30);
      ++groups;
      full += distinct.size() == 32;
      // a step of width/32 (taken from a tile-grid point plus a margin) changes exactly one tiling of v only
      Features<Q16_16> g = f;
      const std::int32_t q = Coder::quantize(v, f[v]);
      g[v] = Q16_16::from_double((q + 0.5) * widths[v] / 32.0);
      Features<Q16_16> h = g;
      h[v] = Q16_16::from_double((q + 1.5) * widths[v] / 32.0);
      typename Coder::Tiles tg{}, th{};
      Coder::active_tiles(g, tg);
      Coder::active_tiles(h, th);
      int changed = 0, changed_other = 0;
      for (std::size_t k = 0; k < 416; ++k) {
        if (tg[k] != th[k]) (k / 32 == v ? changed : changed_other)++;
      }
      CAPTURE(n, v);
      CHECK(changed == 1);
      CHECK(changed_other == 0);
    }
  }
  CHECK(static_cast<double>(full) / groups > 0.94);
}

TEST_CASE("features: fixed and float worlds give the same tiles", "[keepaway][tile_coding]") {
  using Coder = TileCoder<KeepawayCmac<>>;
  Sim<Q16_16> fx(Era::v19, 21);
  int same = 0, total = 0;
  for (int n = 0; n < 200; ++n) {
    fx.reset_field();
    World<RealD> rw{};
    const World<Q16_16>& w = fx.world();
    rw.ball.pos = {RealD::from_double(w.ball.pos.x.to_double()), RealD::from_double(w.ball.pos.y.to_double())};
    for (std::size_t i = 0; i < NUM_PLAYERS; ++i)
      rw.players[i].pos = {RealD::from_double(w.players[i].pos.x.to_double()),
                           RealD::from_double(w.players[i].pos.y.to_double())};
    typename Coder::Tiles a{}, b{};
    Coder::active_tiles(features_of(w), a);
    Coder::active_tiles(features_of(rw), b);
    for (std::size_t k = 0; k < a.size(); ++k, ++total) same += a[k] == b[k];
  }
  // features agree to ~1e-4 (2 LSB of CORDIC angles, rounded norms); a tile boundary falls inside that
  // band for about 1e-4 / (width / 32) of the tiles: under 0.5 % at width 2.
  CHECK(static_cast<double>(same) / total > 0.995);
}
