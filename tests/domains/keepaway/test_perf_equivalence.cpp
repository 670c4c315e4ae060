// SPDX-License-Identifier: MIT
// test_perf_equivalence.cpp: the speed-ups of keepaway/state.hpp and players.hpp give the same numbers as the
// code they replace: the table-and-Newton isqrt_round equals the bitwise square root, norm_within equals
// norm() <= r, the shared GetOpen grid picks the point a keeper's own search picks, decide() without the see
// cadence does not depend on carried beliefs; and the 150 ms see cadence (README, "Perception") is deterministic.
#include "chatrl/domains/keepaway/kwy.hpp"
#include "chatrl/domains/keepaway/players.hpp"
#include "chatrl/domains/keepaway/policies.hpp"
#include "chatrl/host/real.hpp"

#include <catch2/catch.hpp>

#include <cstdint>
#include <string>

using namespace chatrl;
using namespace chatrl::domains::keepaway;
namespace keepaway = chatrl::domains::keepaway;

namespace {
std::uint64_t xorshift(std::uint64_t& s) {
  s ^= s << 13;
  s ^= s >> 7;
  s ^= s << 17;
  return s;
}
}  // namespace

TEST_CASE("state: isqrt_round equals the bitwise square root", "[keepaway][state]") {
  for (std::uint64_t v = 0; v < 200000; ++v) REQUIRE(keepaway::detail::isqrt_round(v) == keepaway::detail::isqrt_round_bitwise(v));
  std::uint64_t s = 88172645463325252ULL;
  for (int i = 0; i < 300000; ++i) {
    const std::uint64_t v = xorshift(s) >> (xorshift(s) % 64);
    const std::uint64_t r = (xorshift(s) >> 33) >> (xorshift(s) % 31);  // squares and their neighbours
    for (std::uint64_t w : {v, v + 1, v - 1, r * r, r * r - 1, r * r + r, r * r + r + 1}) {
      CAPTURE(w);
      REQUIRE(keepaway::detail::isqrt_round(w) == keepaway::detail::isqrt_round_bitwise(w));
    }
  }
  CHECK(keepaway::detail::isqrt_round(~std::uint64_t{0}) == keepaway::detail::isqrt_round_bitwise(~std::uint64_t{0}));
}

TEST_CASE("state: norm_within decides as norm() <= r", "[keepaway][state]") {
  std::uint64_t s = 12345;
  for (int i = 0; i < 200000; ++i) {
    const auto x = static_cast<std::int32_t>(static_cast<std::int64_t>(xorshift(s) % 4000001) - 2000000);
    const auto y = static_cast<std::int32_t>(static_cast<std::int64_t>(xorshift(s) % 4000001) - 2000000);
    const Vec2<Q16_16> v{Q16_16::from_raw(x), Q16_16::from_raw(y)};
    const Q16_16 n = norm(v);
    for (std::int32_t d : {-1, 0, 1, 7}) {
      const Q16_16 r = Q16_16::from_raw(n.raw() + d);
      CAPTURE(x, y, d);
      REQUIRE(norm_within(v, r) == (n <= r));
    }
  }
}

TEST_CASE("players: the shared GetOpen grid picks each keeper's own least congested point", "[keepaway][players]") {
  using S = Q16_16;
  using Pl = Players<S>;
  Game<S> game(Era::v19, 9);
  BenchmarkPolicy<S> policy(PolicyKind::hand, 9);
  for (int c = 0; c < 3000; ++c) {
    const World<S>& w = game.world();
    const Vec2<S> from = Pl::cycle_info(w).icpt[0].point;
    const auto grid = Pl::open_grid(w, from);
    for (std::size_t i = 0; i < NUM_KEEPERS; ++i) {
      // reference: the search of one keeper alone, as before the grid was shared
      Vec2<S> best{};
      S best_c = S::max();
      for (std::size_t k = 0; k < Pl::OpenGrid::POINTS; ++k) {
        if (!grid.open[k]) continue;
        S cong{};
        for (std::size_t j = 0; j < NUM_PLAYERS; ++j) {
          if (j == i) continue;
          S dj = norm(w.players[j].pos - grid.point[k]);
          if (dj < S::from_ratio(1, 100)) dj = S::from_ratio(1, 100);
          cong += S::one() / dj;
        }
        if (cong < best_c) {
          best_c = cong;
          best = grid.point[k];
        }
      }
      REQUIRE(Pl::least_congested(grid, i) == best);
    }
    game.cycle(policy);
  }
}

TEST_CASE("players: the 150 ms see cadence sees two cycles of three and is deterministic", "[keepaway][players]") {
  int seen = 0;
  for (std::int32_t t = 0; t < 300; ++t) seen += Players<Q16_16>::sees(t, 1) ? 1 : 0;
  CHECK(seen == 200);
  auto kwy = [](std::uint64_t seed, bool see) {
    Game<Q16_16> game(Era::v19, seed);
    game.sim().rules_mut().see_cadence = see;
    BenchmarkPolicy<Q16_16> policy(PolicyKind::hand, seed);
    std::string log;
    char line[KWY_LINE_MAX];
    for (int e = 0; e < 60; ++e) log.append(line, format_kwy_line(game.episode(policy), line, sizeof line));
    return log;
  };
  CHECK(kwy(5, true) == kwy(5, true));
  CHECK(kwy(5, true) != kwy(5, false));
}

TEST_CASE("players: without the cadence decide() does not depend on carried beliefs", "[keepaway][players]") {
  using S = Q16_16;
  Game<S> game(Era::v19, 3);
  BenchmarkPolicy<S> p1(PolicyKind::hand, 3), p2(PolicyKind::hand, 3);
  std::array<KeeperMemory, NUM_KEEPERS> m1{}, m2{};
  Beliefs<S> stale{};
  for (auto& b : stale) {
    b.valid = true;
    b.ball.pos = {S::from_int(5), S::from_int(5)};
  }
  for (int c = 0; c < 500; ++c) {
    Commands<S> a{}, b{};
    Players<S>::decide(game.world(), game.sim().rules(), p1, m1, a);
    Players<S>::decide(game.world(), game.sim().rules(), p2, m2, stale, b);
    for (std::size_t i = 0; i < NUM_PLAYERS; ++i) {
      REQUIRE(a[i].type == b[i].type);
      REQUIRE(a[i].power == b[i].power);
      REQUIRE(a[i].dir == b[i].dir);
    }
    game.cycle(p1);
  }
}
