// SPDX-License-Identifier: MIT
// test_perf_equivalence.cpp: the speed-ups of keepaway/state.hpp, sim.hpp and players.hpp give the same numbers
// as the code they replace: the table-and-Newton isqrt_round equals the bitwise square root, norm_within and
// norm_below equal norm() <= r and norm() < r, limit's fast path and the raw-integer interception roll-out equal
// the Fixed code (kept here as the reference), the seen-distance and log-step tables equal their expressions, the shared GetOpen
// grid and the pruned GetOpen search pick the point a keeper's own search picks, the whole-degree unit table and
// the raw-integer pass-cone test equal their Fixed expressions, cycle_info's bounded keeper searches choose the
// fastest keeper of the full estimates (fixed and double), decide() without the see
// cadence does not depend on carried beliefs; facing() is unit(angle) however the angle was set; and the 150 ms see
// cadence (README, "Perception") is deterministic.
#include "chatrl/domains/keepaway/agent.hpp"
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

/// A raw value in [-m, m].
std::int32_t raw_in(std::uint64_t& s, std::int64_t m) {
  return static_cast<std::int32_t>(static_cast<std::int64_t>(xorshift(s) % static_cast<std::uint64_t>(2 * m + 1)) - m);
}

/// limit() before its norm_within fast path.
Vec2<Q16_16> limit_before(Vec2<Q16_16> v, Q16_16 max_len) {
  const Q16_16 n = norm(v);
  if (n > max_len && n > Q16_16{}) return v * (max_len / n);
  return v;
}

/// Players::intercept_of before the raw-integer roll-out, verbatim but for the names.
Intercept<Q16_16> intercept_of_before(const World<Q16_16>& w, std::size_t i) {
  using S = Q16_16;
  using P = Phys<S>;
  using K = Skill<S>;
  using Kin = Kinematics<S>;
  const Body<S>& p = w.players[i];
  const S reach = Players<S>::reach_m();
  Vec2<S> ball_vel = w.ball.vel;
  for (std::size_t j = 0; j < NUM_PLAYERS; ++j)
    if (j != i && norm2(w.players[j].pos - w.ball.pos) <= P::KICKABLE_AREA_M * P::KICKABLE_AREA_M) ball_vel = {};
  bool turn_model = false;
  Vec2<S> dir{};
  S c0{}, c1{}, c2{};
  for (int t = 0; t <= K::INTERCEPT_HORIZON; ++t) {
    const auto ti = static_cast<std::size_t>(t);
    const Vec2<S> b = w.ball.pos + ball_vel * Kin::BALL_ROLL[ti];
    const Vec2<S> me = p.pos + p.vel * Kin::PLAYER_ROLL[ti];
    const Vec2<S> d = b - me;
    if (!norm_within(d, reach + Kin::DASH_DIST[ti])) continue;
    if (norm_within(d, reach)) return {t, b};
    const S dd = norm(d);
    if (!turn_model) {
      turn_model = true;
      dir = polar(S::one(), p.angle);
      const S speed = norm(p.vel);
      const S five = P::INERTIA_MOMENT;
      const S cap1 = P::PI / (S::one() + five * speed);
      const S cap2 = cap1 + P::PI / (S::one() + five * speed * P::PLAYER_DECAY);
      c0 = cos(K::WHEN_TO_TURN_RAD);
      c1 = cos(min(cap1, P::PI));
      c2 = cos(min(cap2, P::PI));
    }
    const S cb = dot(dir, d) / dd;
    const int turns = cb >= c0 ? 0 : (cb >= c1 ? 1 : (cb >= c2 ? 2 : 3));
    const int n = t - turns;
    if (n >= 1 && Kin::DASH_DIST[static_cast<std::size_t>(n)] >= dd - reach) return {t, b};
  }
  const auto h = static_cast<std::size_t>(K::INTERCEPT_HORIZON);
  const Vec2<S> b = w.ball.pos + ball_vel * Kin::BALL_ROLL[h];
  Intercept<S> r{};
  r.point = b;
  r.cycles = K::INTERCEPT_HORIZON + 1 + min(norm(b - p.pos), S::from_int(200)).to_int();
  return r;
}

/// A world with every coordinate raw in [-pos_m, pos_m], velocities in [-vel_m, vel_m], angles in (-pi, pi].
World<Q16_16> random_world(std::uint64_t& s, std::int64_t pos_m, std::int64_t vel_m) {
  World<Q16_16> w{};
  auto body = [&](Body<Q16_16>& b) {
    b.pos = {Q16_16::from_raw(raw_in(s, pos_m)), Q16_16::from_raw(raw_in(s, pos_m))};
    b.vel = {Q16_16::from_raw(raw_in(s, vel_m)), Q16_16::from_raw(raw_in(s, vel_m))};
    b.angle = Q16_16::from_raw(raw_in(s, 205887));
  };
  body(w.ball);
  for (auto& p : w.players) body(p);
  return w;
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

TEST_CASE("state: unit(a) equals polar(1, a)", "[keepaway][state]") {
  for (std::int32_t raw = -(1 << 19); raw <= (1 << 19); ++raw) {  // every Q16.16 angle within 8 rad
    const Q16_16 a = Q16_16::from_raw(raw);
    if (!(unit(a) == polar(Q16_16::one(), a))) {
      CAPTURE(raw);
      REQUIRE(unit(a) == polar(Q16_16::one(), a));
    }
  }
  using R = Real<double>;
  for (int k = -4000; k <= 4000; ++k) {
    const R a = R::from_double(k * 0.00157);
    CAPTURE(k);
    REQUIRE(unit(a) == polar(R::one(), a));
  }
}

TEST_CASE("state: facing(b) is unit(b.angle) however the angle was set; the dash by direction equals the dash by angle",
          "[keepaway][state]") {
  using S = Q16_16;
  CHECK(facing(Body<S>{}) == unit(S{}));  // the defaults are angle 0's pair
  CHECK(unit_at_zero<S>() == unit(S{}));
  std::uint64_t s = 6502;
  for (int i = 0; i < 200000; ++i) {
    const S a = S::from_raw(raw_in(s, 205887)), b = S::from_raw(raw_in(s, 205887));
    const S power = S::from_raw(raw_in(s, 100 << 16));
    Body<S> turned{};
    turned.face(a);
    REQUIRE(turned.angle == a);
    REQUIRE(facing(turned) == unit(a));
    REQUIRE(dash_accel(power, facing(turned)) == polar(power * 3 / 500, a));  // the dash by angle it replaced
    Body<S> assigned = turned;
    assigned.angle = b;  // set without face(): facing forms unit(b), not the stale pair
    REQUIRE(facing(assigned) == unit(b));
    const Body<S> aggregate{turned.pos, turned.vel, turned.acc, b};  // the dir members at their defaults
    REQUIRE(facing(aggregate) == unit(b));
  }
  using R = Real<double>;
  CHECK(facing(Body<R>{}) == unit(R{}));
  Body<R> r{};
  r.face(R::from_double(2.5));
  CHECK(facing(r) == unit(R::from_double(2.5)));
  r.angle = R::from_double(-1.25);
  CHECK(facing(r) == unit(R::from_double(-1.25)));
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

TEST_CASE("state: norm_below decides as norm() < r", "[keepaway][state]") {
  std::uint64_t s = 6789;
  for (int i = 0; i < 100000; ++i) {
    const Vec2<Q16_16> v{Q16_16::from_raw(raw_in(s, 2000000)), Q16_16::from_raw(raw_in(s, 2000000))};
    const Q16_16 n = norm(v);
    for (std::int32_t d : {-7, -1, 0, 1, 7}) {
      const Q16_16 r = Q16_16::from_raw(n.raw() + d);
      CAPTURE(v.x.raw(), v.y.raw(), d);
      REQUIRE(norm_below(v, r) == (n < r));
    }
  }
  CHECK_FALSE(norm_below(Vec2<Q16_16>{}, Q16_16{}));
  CHECK_FALSE(norm_below(Vec2<Q16_16>{}, Q16_16::from_raw(-1)));
  CHECK(norm_below(Vec2<Q16_16>{}, Q16_16::from_raw(1)));
}

TEST_CASE("state: limit with the norm_within fast path equals limit without it", "[keepaway][state]") {
  std::uint64_t s = 4242;
  for (int i = 0; i < 100000; ++i) {
    const Vec2<Q16_16> v{Q16_16::from_raw(raw_in(s, 400000)), Q16_16::from_raw(raw_in(s, 400000))};
    const Q16_16 n = norm(v);
    for (std::int32_t d : {-300000, -2, -1, 0, 1, 2, 300000}) {
      const Q16_16 m = Q16_16::from_raw(n.raw() + d);
      CAPTURE(v.x.raw(), v.y.raw(), d);
      REQUIRE(limit(v, m) == limit_before(v, m));
    }
  }
}

TEST_CASE("players: intercept_of on raw integers equals the Fixed roll-out", "[keepaway][players]") {
  using S = Q16_16;
  for (Era era : {Era::v19, Era::y2003}) {
    Game<S> game(era, 21);
    BenchmarkPolicy<S> policy(PolicyKind::hand, 21);
    for (int c = 0; c < 4000; ++c) {
      const World<S>& w = game.world();
      for (std::size_t i = 0; i < NUM_PLAYERS; ++i) {
        const World<S> view = Players<S>::perceive(w, i, game.sim().rules());
        for (const World<S>* x : {&w, &view}) {
          const Intercept<S> a = Players<S>::intercept_of(*x, i), b = intercept_of_before(*x, i);
          CAPTURE(c, i);
          REQUIRE(a.cycles == b.cycles);
          REQUIRE(a.point == b.point);
        }
      }
      game.cycle(policy);
    }
  }
  // Random worlds: in the region, then up to the Rep's range, where rollout_fits falls back to the Fixed loop.
  std::uint64_t s = 99;
  for (std::int64_t pos_m : {std::int64_t{20} << 16, std::int64_t{2000} << 16, std::int64_t{INT32_MAX}}) {
    for (int n = 0; n < 20000; ++n) {
      const World<S> w = random_world(s, pos_m, std::int64_t{3} << 16);
      for (std::size_t i = 0; i < NUM_PLAYERS; ++i) {
        const Intercept<S> a = Players<S>::intercept_of(w, i), b = intercept_of_before(w, i);
        CAPTURE(pos_m, n, i);
        REQUIRE(a.cycles == b.cycles);
        REQUIRE(a.point == b.point);
      }
    }
  }
}

namespace {
/// w with every coordinate converted to the scalar S (Q16_16 itself, or the double reference).
template <class S>
World<S> world_as(const World<Q16_16>& w) {
  auto v = [](Vec2<Q16_16> a) { return Vec2<S>{convert<S>(a.x), convert<S>(a.y)}; };
  auto body = [&](const Body<Q16_16>& b) {
    Body<S> r{};
    r.pos = v(b.pos);
    r.vel = v(b.vel);
    r.acc = v(b.acc);
    r.angle = convert<S>(b.angle);
    return r;
  };
  World<S> r{};
  r.ball = body(w.ball);
  for (std::size_t i = 0; i < NUM_PLAYERS; ++i) r.players[i] = body(w.players[i]);
  return r;
}

/// Tie cases the reference rule met (so that a test of the rule is known to have exercised them).
struct TieCounts {
  std::int64_t nearer_tie = 0;   ///< equal cycles, the later keeper strictly nearer: it wins
  std::int64_t equal_tie = 0;    ///< equal cycles and distances: the earlier keeper stays
  std::int64_t early_stop = 0;   ///< cycle_info entries that stopped at NOT_FASTEST
  std::int64_t beyond = 0;       ///< fastest keeper beyond the 30-cycle horizon
};

/// cycle_info's bounded keeper searches against full estimates compared by the rule they replace, and
/// intercept_of(w, i, last_t) against intercept_of(w, i) for every last_t (and past the horizon, clamped).
template <class S>
void check_bounded_searches(const World<S>& w, TieCounts& n) {
  using Pl = Players<S>;
  constexpr int H = Skill<S>::INTERCEPT_HORIZON;
  std::array<Intercept<S>, NUM_PLAYERS> full{};
  for (std::size_t i = 0; i < NUM_PLAYERS; ++i) full[i] = Pl::intercept_of(w, i);
  // The rule before the bound: fewest cycles of the full estimates, ties to the strictly nearer keeper, then the
  // earlier one.
  std::size_t best = 0;
  for (std::size_t i = 1; i < static_cast<std::size_t>(NUM_KEEPERS); ++i) {
    const bool nearer = norm2(w.players[i].pos - w.ball.pos) < norm2(w.players[best].pos - w.ball.pos);
    const bool same_d = norm2(w.players[i].pos - w.ball.pos) == norm2(w.players[best].pos - w.ball.pos);
    if (full[i].cycles == full[best].cycles) {
      if (nearer) ++n.nearer_tie;
      if (same_d) ++n.equal_tie;
    }
    if (full[i].cycles < full[best].cycles || (full[i].cycles == full[best].cycles && nearer)) best = i;
  }
  if (full[best].cycles > H) ++n.beyond;
  for (bool takers : {true, false}) {
    const CycleInfo<S> ci = Pl::cycle_info(w, takers);
    REQUIRE(ci.fastest_keeper == static_cast<int>(best));
    REQUIRE(ci.icpt[best].cycles == full[best].cycles);
    REQUIRE(ci.icpt[best].point == full[best].point);
    for (std::size_t i = 0; i < static_cast<std::size_t>(NUM_KEEPERS); ++i) {
      if (ci.icpt[i].cycles == NOT_FASTEST) {
        if (takers) ++n.early_stop;
      } else {
        REQUIRE(ci.icpt[i].cycles == full[i].cycles);
      }
    }
    if (takers)
      for (std::size_t i = static_cast<std::size_t>(NUM_KEEPERS); i < NUM_PLAYERS; ++i) {
        REQUIRE(ci.icpt[i].cycles == full[i].cycles);
        REQUIRE(ci.icpt[i].point == full[i].point);
      }
  }
  for (std::size_t i = 0; i < NUM_PLAYERS; ++i) {
    for (int last_t = -1; last_t <= H + 2; ++last_t) {
      const Intercept<S> b = Pl::intercept_of(w, i, last_t);
      CAPTURE(i, last_t, full[i].cycles);
      if (full[i].cycles <= last_t || last_t >= H) {
        REQUIRE(b.cycles == full[i].cycles);
        REQUIRE(b.point == full[i].point);
      } else {
        REQUIRE(b.cycles == NOT_FASTEST);
      }
    }
  }
}
}  // namespace

TEMPLATE_TEST_CASE("players: cycle_info's bounded searches choose the fastest keeper of the full estimates",
                   "[keepaway][players]", Q16_16, RealD) {
  using S = TestType;
  TieCounts n{};
  for (Era era : {Era::v19, Era::y2003}) {
    Game<S> game(era, 23);
    BenchmarkPolicy<S> policy(PolicyKind::hand, 23);
    for (int c = 0; c < 4000; ++c) {
      check_bounded_searches(game.world(), n);
      game.cycle(policy);
    }
  }
  std::uint64_t s = 7;
  for (int k = 0; k < 8000; ++k) {
    // In the region (Fixed: the raw-integer roll-out), and k % 10 == 9 far outside it (Fixed: rollout_fits
    // fails and the Fixed loop runs).
    const std::int64_t pos_m = (k % 10 == 9 ? std::int64_t{5000} : std::int64_t{15}) << 16;
    World<Q16_16> w = random_world(s, pos_m, std::int64_t{2} << 16);
    if (k % 4 == 0) w.players[2] = w.players[1];  // equal estimates and distances: the earlier keeper stays
    if (k % 4 == 1) {
      // keeper 2 as keeper 1 but a step toward the ball: usually the same estimate, strictly nearer
      w.players[2] = w.players[1];
      const Vec2<Q16_16> d = w.ball.pos - w.players[1].pos;
      w.players[2].pos += d * Q16_16::from_ratio(1, 64);
    }
    if (k % 7 == 0) w.ball.pos = w.ball.pos * Q16_16::from_int(3);  // far balls: estimates beyond the horizon
    check_bounded_searches(world_as<S>(w), n);
  }
  // Every case the rule distinguishes occurred (else the checks above could pass with that case wrong).
  CAPTURE(n.nearer_tie, n.equal_tie, n.early_stop, n.beyond);
  REQUIRE(n.nearer_tie > 100);
  REQUIRE(n.equal_tie > 100);
  REQUIRE(n.early_stop > 10000);
  REQUIRE(n.beyond > 100);
}

TEST_CASE("players: the log-step table equals round(log(d) / 0.1) on every raw distance", "[keepaway][players]") {
  using Pl = Players<Q16_16>;
  const std::int32_t lo = Q16_16::from_ratio(1, 100).raw();
  const std::int32_t hi = std::int32_t{Pl::LOG_STEP_MAX_M} << 16;
  int last = Pl::seen_log_step_of(Q16_16::from_raw(lo));
  for (std::int32_t raw = lo; raw < hi + 4096; ++raw) {  // the table's whole range and past its end (the formula)
    const Q16_16 d = Q16_16::from_raw(raw);
    const int k = Pl::seen_log_step_of(d);
    if (Pl::seen_log_step(d) != k || k < last) {  // the table needs the step non-decreasing in d
      CAPTURE(raw, k, last);
      REQUIRE(Pl::seen_log_step(d) == k);
      REQUIRE(k >= last);
    }
    last = k;
  }
  CHECK(Pl::seen_log_step(Q16_16::from_ratio(1, 100)) == -46);  // round(ln 0.01 / 0.1)
  CHECK(Pl::seen_log_step(Q16_16::from_int(10)) == 23);        // round(ln 10 / 0.1)
}

TEST_CASE("players: the seen-distance table equals its expression", "[keepaway][players]") {
  for (int k = -200; k <= 200; ++k) {
    CAPTURE(k);
    REQUIRE(Players<Q16_16>::seen_distance(k) == Players<Q16_16>::seen_distance_of(k));
  }
}

TEST_CASE("players: INV_BOUND brackets every congestion term", "[keepaway][players]") {
  using Pl = Players<Q16_16>;
  std::uint64_t s = 31337;
  for (int i = 0; i < 200000; ++i) {
    const std::int64_t m = std::int64_t{INT32_MAX} >> (xorshift(s) % 32);
    const Vec2<Q16_16> d{Q16_16::from_raw(raw_in(s, m)), Q16_16::from_raw(raw_in(s, m))};
    std::int64_t lo = 0, hi = 0;
    Pl::inv_bounds(d, lo, hi);
    const std::int64_t v = Pl::inv_dist_of(d).raw();
    CAPTURE(d.x.raw(), d.y.raw(), lo, hi, v);
    REQUIRE(lo <= v);
    REQUIRE(v <= hi);
  }
  // Every bucket starts where inv_bucket says it does, the last one ends at 2^64, and the table is non-increasing.
  for (std::size_t b = 0; b < Pl::INV_BUCKETS; ++b) {
    CAPTURE(b);
    const std::uint64_t s0 = Pl::inv_bucket_start(b);
    REQUIRE(Pl::inv_bucket(s0) == b);
    if (b > 0) REQUIRE(Pl::inv_bucket(s0 - 1) == b - 1);
    REQUIRE(Pl::INV_BOUND[b + 1] <= Pl::INV_BOUND[b]);
  }
  REQUIRE(Pl::inv_bucket(~std::uint64_t{0}) == Pl::INV_BUCKETS - 1);
  REQUIRE(Pl::INV_BOUND[Pl::INV_BUCKETS] == 0);
  // Bucket edges along an axis: s = x^2 for x through every power of two and its neighbours.
  for (int e = 0; e < 31; ++e) {
    for (std::int64_t x : {(std::int64_t{1} << e) - 1, std::int64_t{1} << e, (std::int64_t{1} << e) + 1}) {
      const Vec2<Q16_16> d{Q16_16::from_raw(static_cast<std::int32_t>(x)), Q16_16{}};
      std::int64_t lo = 0, hi = 0;
      Pl::inv_bounds(d, lo, hi);
      CAPTURE(x);
      REQUIRE(lo <= Pl::inv_dist_of(d).raw());
      REQUIRE(Pl::inv_dist_of(d).raw() <= hi);
    }
  }
}

TEST_CASE("players: the pruned GetOpen search picks least_congested's point", "[keepaway][players]") {
  using S = Q16_16;
  using Pl = Players<S>;
  auto check = [](const World<S>& w, Vec2<S> from) {
    const auto grid = Pl::open_grid(w, from);
    for (std::size_t skip = 0; skip < NUM_KEEPERS; ++skip) {
      const auto t = Pl::open_targets(w, from, skip);
      for (std::size_t i = 0; i < NUM_KEEPERS; ++i) {
        if (i == skip) continue;
        CAPTURE(skip, i);
        REQUIRE(t[i] == Pl::least_congested(grid, i));
      }
    }
  };
  Game<S> game(Era::v19, 17);
  using Keepers = LearningKeepers<S, std::size_t{1} << 10>;
  Keepers keepers(Keepers::params_of(ParamSet::paper), 17);
  for (int c = 0; c < 20000; ++c) {
    const World<S>& w = game.world();
    check(w, Pl::cycle_info(w).icpt[0].point);
    game.cycle(keepers);
  }
  std::uint64_t s = 5;
  for (int n = 0; n < 20000; ++n) {
    World<S> w = random_world(s, std::int64_t{12} << 16, 0);
    // players on grid points (the 0.01 m floor) and on each other (ties between points)
    if (n % 3 == 0) w.players[xorshift(s) % NUM_PLAYERS].pos = Pl::grid_point(xorshift(s) % Pl::OpenGrid::POINTS);
    if (n % 5 == 0) w.players[1].pos = w.players[0].pos;
    const Vec2<S> from{S::from_raw(raw_in(s, std::int64_t{10} << 16)), S::from_raw(raw_in(s, std::int64_t{10} << 16))};
    check(w, from);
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
  game.sim().rules_mut().see_cadence = false;  // the cadence is on by default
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

TEST_CASE("players: the whole-degree unit table and the turn threshold equal their expressions", "[keepaway][players]") {
  using S = Q16_16;
  for (int deg = -400; deg <= 400; ++deg) {
    CAPTURE(deg);
    REQUIRE(Players<S>::unit_at_degree(deg) == polar(S::one(), S::from_int(deg) * Phys<S>::RAD_PER_DEG));
  }
  REQUIRE(Players<S>::when_to_turn_cos() == cos(Skill<S>::WHEN_TO_TURN_RAD));
  // Every rounded heading is a whole degree in [-180, 180] (the table's range).
  for (std::int32_t raw : {-205887, -205886, 0, 205887, 205888}) {
    const int deg = (S::from_raw(raw) * Phys<S>::DEG_PER_RAD).round_to_int();
    CAPTURE(raw, deg);
    REQUIRE(deg >= -180);
    REQUIRE(deg <= 180);
  }
}

TEST_CASE("players: point_open on raw integers equals the Fixed cone tests", "[keepaway][players]") {
  using S = Q16_16;
  using Pl = Players<S>;
  std::uint64_t s = 424242;
  std::int64_t raw_path = 0;
  for (int n = 0; n < 300000; ++n) {
    // Mostly in play, some beyond open_fits' 48 m (the Fixed path) and some at Q16.16's edges.
    const std::int64_t m = n % 7 == 0 ? std::int64_t{INT32_MAX} : (std::int64_t{20 + n % 40} << 16);
    World<S> w = random_world(s, m, 0);
    const Vec2<S> from{S::from_raw(raw_in(s, m)), S::from_raw(raw_in(s, m))};
    Vec2<S> c = Pl::grid_point(xorshift(s) % Pl::OpenGrid::POINTS);
    if (n % 11 == 0) c = w.players[NUM_KEEPERS].pos;       // a taker on the point
    if (n % 13 == 0) w.players[NUM_KEEPERS + 1].pos = from;  // a taker on the pass-from point
    raw_path += Pl::open_fits(w, from, c) ? 1 : 0;
    CAPTURE(n, from.x.raw(), from.y.raw(), c.x.raw(), c.y.raw());
    REQUIRE(Pl::point_open(w, from, c) == Pl::point_open_fixed(w, from, c));
  }
  REQUIRE(raw_path > 100000);
  // In play, from a keepaway run.
  Game<S> game(Era::v19, 23);
  using Keepers = LearningKeepers<S, std::size_t{1} << 10>;
  Keepers keepers(Keepers::params_of(ParamSet::framework), 23);
  for (int cyc = 0; cyc < 20000; ++cyc) {
    const World<S>& w = game.world();
    const Vec2<S> from = Pl::cycle_info(w).icpt[0].point;
    for (std::size_t k = 0; k < Pl::OpenGrid::POINTS; ++k)
      REQUIRE(Pl::point_open(w, from, Pl::grid_point(k)) == Pl::point_open_fixed(w, from, Pl::grid_point(k)));
    game.cycle(keepers);
  }
}

TEST_CASE("players: the raw bearing test equals dot(dir, d) / dd >= c", "[keepaway][players]") {
  using S = Q16_16;
  using RawBearing = Players<S>::RawBearing;
  const S reach = Players<S>::reach_m();
  std::uint64_t s = 2026;
  std::size_t below = 0, above = 0;
  for (int n = 0; n < 300000; ++n) {
    const Vec2<S> dir = unit(S::from_raw(raw_in(s, 205887)));  // |angle| <= pi
    // d within the roll-out's dash reach (30 m) and beyond the reach radius, as intercept_of calls it
    const std::int64_t m = n % 3 == 0 ? (std::int64_t{2} << 16) : (std::int64_t{30} << 16);
    const Vec2<S> d{S::from_raw(raw_in(s, m)), S::from_raw(raw_in(s, m))};
    const S dd = norm(d);
    if (!(dd > reach)) continue;
    const S cb = dot(dir, d) / dd;
    // thresholds: random in [-1, 1], and cb itself and its neighbours, where a rounding slip would show
    const S cs[] = {S::from_raw(raw_in(s, 65536)), cb, S::from_raw(cb.raw() - 1), S::from_raw(cb.raw() + 1)};
    for (const S c : cs) {
      RawBearing test{dir, d.x.raw(), d.y.raw(), dd.raw()};
      const bool want = cb >= c;
      CAPTURE(n, d.x.raw(), d.y.raw(), dir.x.raw(), dir.y.raw(), c.raw());
      REQUIRE(test(c) == want);
      REQUIRE(test(c) == want);  // the second test reads the dot formed by the first
      (want ? above : below) += 1;
    }
  }
  CHECK(below > 100000);
  CHECK(above > 100000);
  // Exact ties of div_round (remainder D / 2, D even), where the two sign branches differ from one formula: dot = -1
  // raw over dd = 2 x 65,536 raw is -0.5 LSB, rounded away from zero to -1 LSB; dot = +1 raw to +1 LSB.
  const Vec2<S> east{S::one(), S{}};
  const std::int64_t two_m = std::int64_t{2} << 16;
  CHECK_FALSE(RawBearing{east, -1, 0, two_m}(S{}));
  CHECK(RawBearing{east, -1, 0, two_m}(S::from_raw(-1)));
  CHECK(RawBearing{east, 1, 0, two_m}(S::from_raw(1)));
  CHECK_FALSE(RawBearing{east, 1, 0, two_m}(S::from_raw(2)));
  CHECK(S::from_raw(-1) / S::from_int(2) == S::from_raw(-1));  // the quotient the ties stand for
}

TEST_CASE("players: the raw bearing test equals the quotient in a truncating format", "[keepaway][players]") {
  using S = Fixed<std::int32_t, 16, saturate, truncate>;
  using RawBearing = Players<S>::RawBearing;
  std::uint64_t s = 17;
  for (int n = 0; n < 100000; ++n) {
    const Vec2<S> dir{S::from_raw(raw_in(s, 65536)), S::from_raw(raw_in(s, 65536))};
    const std::int64_t dx = raw_in(s, std::int64_t{30} << 16), dy = raw_in(s, std::int64_t{30} << 16);
    const std::int64_t dd =
        (std::int64_t{1} << 16) + static_cast<std::int64_t>(xorshift(s) % (std::uint64_t{40} << 16));
    const Vec2<S> d{S::from_raw(static_cast<std::int32_t>(dx)), S::from_raw(static_cast<std::int32_t>(dy))};
    const S cb = dot(dir, d) / S::from_raw(static_cast<std::int32_t>(dd));
    for (const S c : {S::from_raw(raw_in(s, 65536)), cb, S::from_raw(cb.raw() - 1), S::from_raw(cb.raw() + 1)}) {
      CAPTURE(n, dx, dy, dd, c.raw());
      REQUIRE(RawBearing{dir, dx, dy, dd}(c) == (cb >= c));
    }
  }
}

TEST_CASE("sim: collide's overlap box holds every overlapping pair", "[keepaway][sim]") {
  using S = Q16_16;
  using P = Phys<S>;
  Sim<S> sim(Era::v19, 3);
  std::uint64_t s = 77;
  std::size_t overlapping = 0, boxed = 0;
  for (int n = 0; n < 200000; ++n) {
    // bodies within 1.5 m of a common point, so that pairs overlap often; every tenth world spread over the Rep
    World<S>& w = sim.world_mut();
    const std::int64_t m = n % 10 == 0 ? std::int64_t{INT32_MAX} : (std::int64_t{3} << 15);
    w.ball.pos = {S::from_raw(raw_in(s, m)), S::from_raw(raw_in(s, m))};
    for (auto& p : w.players) p.pos = {S::from_raw(raw_in(s, m)), S::from_raw(raw_in(s, m))};
    bool overlap = false;  // collide's own pair test on the Fixed differences
    for (std::size_t i = 0; i < NUM_PLAYERS; ++i) {
      overlap = overlap || norm_below(w.players[i].pos - w.ball.pos, P::BALL_PLAYER_MIN_M);
      for (std::size_t j = i + 1; j < NUM_PLAYERS; ++j)
        overlap = overlap || norm_below(w.players[j].pos - w.players[i].pos, P::PLAYER_PLAYER_MIN_M);
    }
    const bool box = sim.may_overlap();
    CAPTURE(n);
    if (overlap) REQUIRE(box);
    overlapping += overlap ? 1 : 0;
    boxed += box ? 1 : 0;
  }
  CHECK(overlapping > 50000);
  CHECK(boxed > overlapping);  // the box is wider than the discs: some boxed worlds have no overlap
  // One pair at the box's edge, every other body far apart: a ball-player pair at dx = R overlaps when dy is 0 (the
  // test's d^2 <= R^2 + R holds), and at dx = R + 1 nothing is boxed; the same for a player pair.
  for (const bool ball_pair : {true, false}) {
    World<S>& w = sim.world_mut();
    for (std::size_t i = 0; i < NUM_PLAYERS; ++i)
      w.players[i].pos = {S::from_int(-20 + 8 * static_cast<int>(i)), S::from_int(15)};
    w.ball.pos = {S::from_int(0), S::from_int(-15)};
    const S min_d = ball_pair ? P::BALL_PLAYER_MIN_M : P::PLAYER_PLAYER_MIN_M;
    const std::int32_t r = min_d.raw() - 1;
    Body<S>& a = ball_pair ? w.ball : w.players[0];
    const Vec2<S> at = w.players[1].pos;
    for (const std::int32_t dx : {r, -r}) {
      a.pos = {S::from_raw(at.x.raw() + dx), at.y};
      CHECK(norm_below(a.pos - at, min_d));
      CHECK(sim.may_overlap());
    }
    for (const std::int32_t dx : {r + 1, -r - 1}) {
      a.pos = {S::from_raw(at.x.raw() + dx), at.y};
      CHECK_FALSE(norm_below(a.pos - at, min_d));
      CHECK_FALSE(sim.may_overlap());
    }
  }
}
