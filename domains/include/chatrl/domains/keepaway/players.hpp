// SPDX-License-Identifier: MIT
// keepaway/players.hpp: the keepers' and takers' skills and per-cycle behaviour of the keepaway framework
// (KA KeepawayPlayer.cc, BasicPlayer.cc, WorldModel*.cc; research notes 3-4), on the exact state, for a Team
// (spec.hpp; 3v2 by default).
// Every cycle each player picks one body command from the pre-move world:
//   keeper: ball kickable -> SMDP decision (Hold / Pass k, with follow-through of multi-kick passes);
//           else fastest keeper to the ball -> intercept; else GetOpen (5 x 5 grid, congestion, pass cone).
//   taker:  ball kickable and closest taker -> holdBall(0.3); with 3+ takers, not one of the two nearest the ball ->
//           mark the most open keeper; another taker has the ball -> face it; else intercept.
// Interception times use the framework's turn-then-dash estimate against the noise-free ball roll-out
// (t <= 30 cycles). Cost per cycle (default rules): six interception searches of up to 31 steps (the keepers'
// bounded by the fastest so far, the fastest keeper's and the takers' own views), one 25-point GetOpen grid shared by
// the two keepers getting open; no heap.
#pragma once

#include "chatrl/domains/keepaway/features.hpp"
#include "chatrl/domains/keepaway/sim.hpp"
#include "chatrl/domains/keepaway/spec.hpp"
#include "chatrl/domains/keepaway/state.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <type_traits>

namespace chatrl::domains::keepaway {

/// Closed-form kinematics tables (noise off), built at compile time.
template <class S>
struct Kinematics {
  static constexpr int N = 64;
  /// Ball roll-out: distance factor after t cycles, (1 - 0.94^t) / 0.06.
  static constexpr std::array<S, N> BALL_ROLL = [] {
    std::array<S, N> a{};
    double p = 1.0;
    for (int t = 0; t < N; ++t) {
      a[static_cast<std::size_t>(t)] = S::from_double((1.0 - p) / 0.06);
      p *= 0.94;
    }
    return a;
  }();
  /// Player drift: (1 - 0.4^t) / 0.6.
  static constexpr std::array<S, N> PLAYER_ROLL = [] {
    std::array<S, N> a{};
    double p = 1.0;
    for (int t = 0; t < N; ++t) {
      a[static_cast<std::size_t>(t)] = S::from_double((1.0 - p) / 0.6);
      p *= 0.4;
    }
    return a;
  }();
  /// Distance after n full dashes from rest: sum_{k=1..n} (1 - 0.4^k) = 0.6, 1.44, 2.376, 3.350, ...
  static constexpr std::array<S, N> DASH_DIST = [] {
    std::array<S, N> a{};
    double p = 0.4, d = 0.0;
    for (int n = 1; n < N; ++n) {
      d += 1.0 - p;
      p *= 0.4;
      a[static_cast<std::size_t>(n)] = S::from_double(d);
    }
    return a;
  }();
  /// (1/0.94)^k: pass speeds for the geometric-series kickTo.
  static constexpr std::array<S, N> INV_DECAY_POW = [] {
    std::array<S, N> a{};
    double p = 1.0;
    for (int k = 0; k < N; ++k) {
      a[static_cast<std::size_t>(k)] = S::from_double(p < 30000.0 ? p : 30000.0);
      p /= 0.94;
    }
    return a;
  }();
  static constexpr S INV_LN_INV_DECAY = S::from_double(16.161533965);  // 1 / ln(1/0.94)
  static constexpr S INV_DECAY_M1 = S::from_double(0.0638297872340);   // 1/0.94 - 1
};

/// Intercept::cycles of a search that stopped early: slower than it needed to be.
inline constexpr int NOT_FASTEST = std::numeric_limits<int>::max();

/// Per-player interception estimate of this cycle.
template <class S>
struct Intercept {
  int cycles = 0;     ///< estimated cycles to reach the ball (31+ when beyond the horizon)
  Vec2<S> point{};    ///< predicted ball position at that time
};

/// Shared facts of one cycle, computed once from the pre-move world.
template <class S, class T = Team3v2>
struct CycleInfo {
  static constexpr std::size_t NUM_PLAYERS = static_cast<std::size_t>(T::NUM_PLAYERS);
  /// Interception estimates: exact for the fastest keeper and (when asked for) the takers; another keeper's
  /// search stops once it cannot be the fastest, and its entry then says only that (cycles = NOT_FASTEST).
  std::array<Intercept<S>, NUM_PLAYERS> icpt{};
  std::array<S, NUM_PLAYERS> ball_d2{};  ///< squared distance to the ball
  int fastest_keeper = 0;
};

/// The framework's keeper SMDP bookkeeping (WorldModelKeepaway setLastAction / keeperReward).
struct KeeperMemory {
  bool acted = false;               ///< has made a decision this episode
  int last_action = 0;              ///< 0 Hold, k = Pass to the k-th closest teammate
  std::int32_t last_action_time = 0;
};

/// A player's belief about the ball between see messages: the ball as last seen or predicted, and the
/// acceleration the player's own kick of the last cycle will have given it (predicted from this belief).
template <class S>
struct BallBelief {
  Body<S> ball{};
  Vec2<S> own_kick{};
  bool valid = false;
  Body<S> heard{};              ///< a teammate's announced ball for cycle heard_time (its pass, said the cycle before)
  std::int32_t heard_time = -1;
};
template <class S, class T = Team3v2>
using Beliefs = std::array<BallBelief<S>, static_cast<std::size_t>(T::NUM_PLAYERS)>;

/// The keepers' SMDP bookkeeping of team T, one per keeper.
template <class T = Team3v2>
using KeeperMemories = std::array<KeeperMemory, static_cast<std::size_t>(T::NUM_KEEPERS)>;

template <class S, class T = Team3v2>
class Players {
  using P = Phys<S>;
  using K = Skill<S>;
  using Kin = Kinematics<S>;
  // The team's counts: inside Players these names are T's, not the 3v2 ones of spec.hpp.
  static constexpr std::size_t NUM_KEEPERS = static_cast<std::size_t>(T::NUM_KEEPERS);
  static constexpr std::size_t NUM_PLAYERS = static_cast<std::size_t>(T::NUM_PLAYERS);
  static constexpr std::size_t NUM_TAKERS = static_cast<std::size_t>(T::NUM_TAKERS);

 public:
  /// The ball as player i sees it (rcssserver visual sensor, quantize_step 0.1): distance
  /// exp(round(ln d / 0.1) x 0.1) rounded to 0.1 m, direction rounded to 1 deg; relative velocity from
  /// dist_change quantised to 0.02 d and dir_change to 0.1 deg. Deterministic given the true state.
  static World<S, T> perceive(const World<S, T>& w, std::size_t i, const Rules<S>& rules) noexcept {
    World<S, T> v = w;
    v.ball = perceive_ball(w, i, rules);
    return v;
  }
  /// perceive(w, i, rules).ball without copying the world.
  static Body<S> perceive_ball(const World<S, T>& w, std::size_t i, const Rules<S>& rules) noexcept {
    Body<S> v = w.ball;
    if (!rules.quantised_vision) return v;
    const Body<S>& p = w.players[i];
    const Vec2<S> rel = w.ball.pos - p.pos;
    const S d = norm(rel);
    if (d < S::from_ratio(1, 100)) return v;
    const S tenth = S::from_ratio(1, 10);
    Vec2<S> u{};
    v.pos = p.pos + seen_offset(rel, d, u);
    const Vec2<S> n{-u.y, u.x};
    const Vec2<S> vrel = w.ball.vel - p.vel;
    const S step_r = S::from_ratio(2, 100) * d;
    const S vr = dot(vrel, u), vt = dot(vrel, n);
    const S vr_q = step_r > S{} ? S::from_int(div_positive(vr, step_r).round_to_int()) * step_r : vr;
    const S rate_deg = div_positive(vt, d) * P::DEG_PER_RAD;  // deg per cycle
    const S vt_q = S::from_int(div_positive(rate_deg, tenth).round_to_int()) * tenth * P::RAD_PER_DEG * d;
    v.vel = p.vel + u * vr_q + n * vt_q;
    return v;
  }

  /// `view` with the other players' positions replaced by what player i sees (Rules::see_players): the
  /// quantised distance and direction of perceive's ball; velocities and bodies stay exact.
  static void perceive_players(const World<S, T>& w, std::size_t i, World<S, T>& view) noexcept {
    for (std::size_t j = 0; j < NUM_PLAYERS; ++j) {
      if (j == i) continue;
      const Vec2<S> rel = w.players[j].pos - w.players[i].pos;
      const S d = norm(rel);
      if (d < S::from_ratio(1, 100)) continue;
      Vec2<S> u{};
      view.players[j].pos = w.players[i].pos + seen_offset(rel, d, u);
    }
  }

  /// rcssserver's quantised view of an object at `rel` (|rel| = d > 0) from the observer: distance
  /// exp(round(ln d / 0.1) x 0.1) rounded to 0.1 m along the direction rounded to 1 deg (whose unit vector is
  /// left in `u`).
  static Vec2<S> seen_offset(Vec2<S> rel, S d, Vec2<S>& u) noexcept {
    const S dq = seen_distance(seen_log_step(d));
    u = unit_at_degree(heading_round(rel, P::DEG_PER_RAD));
    return u * dq;
  }

  /// polar(1, deg x RAD_PER_DEG) for a whole degree; for Fixed, deg in [-180, 180] (every rounded heading)
  /// comes from a table of [0, 180] built at compile time by this same expression (1,448 B). A negative degree
  /// is the mirror image: the product with RAD_PER_DEG, sin_cos_q30's reduction and polynomials and from_q30
  /// all round half away from zero, so they are odd in the angle and the cosine even (tested for every degree).
  static Vec2<S> unit_at_degree(int deg) noexcept {
    if constexpr (is_fixed_v<S>) {
      static constexpr std::array<Vec2<S>, 181> TABLE = [] {
        std::array<Vec2<S>, 181> t{};
        for (int k = 0; k < 181; ++k) t[static_cast<std::size_t>(k)] = unit_at_degree_of(k);
        return t;
      }();
      if (deg >= 0 && deg <= 180) return TABLE[static_cast<std::size_t>(deg)];
      if (deg < 0 && deg >= -180) {
        const Vec2<S> u = TABLE[static_cast<std::size_t>(-deg)];
        return {u.x, -u.y};
      }
    }
    return unit_at_degree_of(deg);
  }
  static constexpr Vec2<S> unit_at_degree_of(int deg) noexcept {
    return unit(S::from_int(deg) * P::RAD_PER_DEG);
  }

  /// The log step of a distance d >= 0.01 m, round(ln d / 0.1) as (log(d) / 0.1).round_to_int() in S. For Fixed,
  /// a distance below LOG_STEP_MAX_M comes from a table of the least raw distance of each step (built at compile
  /// time from that same expression, by bisection: the step is non-decreasing in d, which the tests check on every
  /// raw distance the table covers) and a search of seven compares, without log's division and polynomial.
  static constexpr int LOG_STEP_MAX_M = 64;
  static int seen_log_step(S d) noexcept {
    if constexpr (is_fixed_v<S>) {
      static_assert(S::INT_BITS >= 7 && S::FRAC_BITS >= 7, "the log-step table needs 0.01 m and 64 m in S");
      constexpr std::int64_t LO = S::from_ratio(1, 100).raw(), HI = std::int64_t{LOG_STEP_MAX_M} << S::FRAC_BITS;
      static constexpr int K0 = seen_log_step_of(S::from_raw(static_cast<typename S::rep>(LO)));  // 0.01 m's step
      static constexpr std::array<std::int32_t, 128> START = [] {
        // START[n]: the least raw d in [LO, HI) whose step is at least K0 + n (HI past the last)
        std::array<std::int32_t, 128> t{};
        for (std::size_t n = 0; n < t.size(); ++n) {
          std::int64_t lo = LO, hi = HI;  // the answer lies in [lo, hi]
          while (lo < hi) {
            const std::int64_t mid = lo + (hi - lo) / 2;
            if (seen_log_step_of(S::from_raw(static_cast<typename S::rep>(mid))) >= K0 + static_cast<int>(n)) {
              hi = mid;
            } else {
              lo = mid + 1;
            }
          }
          t[n] = static_cast<std::int32_t>(lo);
        }
        return t;
      }();
      static_assert(START[127] == HI, "128 log steps cover [0.01 m, LOG_STEP_MAX_M)");
      const std::int64_t raw = d.raw();
      if (raw >= LO && raw < HI) {
        std::size_t n = 0;  // the last n with START[n] <= raw: steps 64, 32, ..., 1, each added by a compare
        for (std::size_t step = 64; step > 0; step >>= 1) n += START[n + step] <= raw ? step : 0;  // n + step <= 127
        return K0 + static_cast<int>(n);
      }
    }
    return seen_log_step_of(d);
  }
  static constexpr int seen_log_step_of(S d) noexcept {
    return (log(d) / S::from_ratio(1, 10)).round_to_int();
  }

  /// The distance seen at log step k: exp(k x 0.1) rounded to 0.1 m. For Fixed, k in [-64, 63] (0.0017 m to
  /// 545 m; from d >= 0.01 m, k >= -46) comes from a table built at compile time by this same expression.
  static S seen_distance(int k) noexcept {
    if constexpr (is_fixed_v<S>) {
      static constexpr std::array<S, 128> TABLE = [] {
        std::array<S, 128> t{};
        for (int j = 0; j < 128; ++j) t[static_cast<std::size_t>(j)] = seen_distance_of(j - 64);
        return t;
      }();
      if (k >= -64 && k < 64) return TABLE[static_cast<std::size_t>(k + 64)];
    }
    return seen_distance_of(k);
  }
  static constexpr S seen_distance_of(int k) noexcept {
    const S tenth = S::from_ratio(1, 10);
    return S::from_int((exp(S::from_int(k) * tenth) / tenth).round_to_int()) * tenth;
  }

  /// Interception estimate of player i (predictNrCyclesToPoint over the ball roll-out): the first t <= 30 at
  /// which turning (0-3 turns by the inertia rule) and then dashing from the drifted position covers the
  /// distance to b(t) less the reach radius.
  /// Cost: per t one squared norm and two compares; the norm, the bearing and the turn count only for the
  /// few t at which t full dashes would already arrive (the turn count can only lower the dashes left). For
  /// Fixed, when rollout_fits() the roll-out runs on raw integers (4 multiplies a step, no narrowing).
  /// `last_t` < the horizon ends the search there: no arrival by then gives {NOT_FASTEST, ball position}.
  static Intercept<S> intercept_of(const World<S, T>& w, std::size_t i, int last_t = K::INTERCEPT_HORIZON) noexcept {
    if (last_t > K::INTERCEPT_HORIZON) last_t = K::INTERCEPT_HORIZON;  // the tables end at the horizon
    if (last_t < 0) return {NOT_FASTEST, w.ball.pos};                  // nothing to search
    const Body<S>& p = w.players[i];
    const S reach = reach_m();
    // A ball another player can kick is a controlled ball: it will be kicked again before it rolls, so it is
    // predicted to stay where it is rather than rolled out (see README: deviations).
    bool controlled = false;  // accumulated without a branch per player (& and |, not && and ||)
    for (std::size_t j = 0; j < NUM_PLAYERS; ++j) {
      const bool kicks = norm2(w.players[j].pos - w.ball.pos) <= P::KICKABLE_AREA_M * P::KICKABLE_AREA_M;
      controlled |= (j != i) & kicks;
    }
    const Vec2<S> ball_vel = controlled ? Vec2<S>{} : w.ball.vel;
    // Turning, then dashing t - turns cycles, covers |d| = dd less the reach, where turns is 0 if cb = cos(bearing)
    // >= c0, else 1 if cb >= c1, else 2 if cb >= c2, else 3. Decided as "turns <= most", for the most turns the
    // dashes left can afford: each threshold (and the body direction behind cb) is formed only when that test
    // reaches it, once per call. The same answer as forming all of them first.
    Vec2<S> dir{};
    S speed{}, cap1{}, c1{}, c2{};
    int formed = 0;  // 1: dir; 2: and c1; 3: and c2
    // `most`: the most turns (-1 to 3) after which t - turns >= 1 dashes still cover dd - reach. `cb_at_least(c)`
    // is cb >= c for cb = dot(dir, d) / dd, called only once dir is formed.
    auto turns_afford = [&](int most, auto&& cb_at_least) noexcept {
      if (most < 0) return false;
      if (most == 3) return true;
      if (formed < 1) {
        formed = 1;
        dir = facing(p);
      }
      if (cb_at_least(when_to_turn_cos())) return true;
      if (most < 1) return false;
      if (formed < 2) {
        formed = 2;
        speed = norm(p.vel);
        cap1 = div_positive(P::PI, turn_divisor(speed));  // the most one turn gives, pi / (1 + 5 |v|)
        c1 = cos(min(cap1, P::PI));
      }
      if (cb_at_least(c1)) return true;
      if (most < 2) return false;
      if (formed < 3) {
        formed = 3;
        // and two (the second at the decayed speed; 5 |v| x 0.4 rounds once, as (1 + 5 |v| x 0.4) is not
        // turn_divisor(|v| x 0.4) in Fixed)
        const S cap2 = cap1 + div_positive(P::PI, S::one() + P::INERTIA_MOMENT * speed * P::PLAYER_DECAY);
        c2 = cos(min(cap2, P::PI));
      }
      return cb_at_least(c2);
    };
    auto turn_then_dash = [&](int t, Vec2<S> d, S dd) noexcept {
      int most = -1;
      for (int k = 0; k <= 3 && t - k >= 1 && Kin::DASH_DIST[static_cast<std::size_t>(t - k)] >= dd - reach; ++k) most = k;
      bool have_cb = false;
      S cb{};
      return turns_afford(most, [&](S c) noexcept {
        if (!have_cb) {
          have_cb = true;
          cb = dot(dir, d) / dd;
        }
        return cb >= c;
      });
    };
    if constexpr (is_fixed_v<S>) {
      if (rollout_fits(w.ball.pos, ball_vel, p.pos, p.vel)) {
        // The loop below in raw integers: the same products, shift_round and sums as the Fixed operators,
        // whose narrowing rollout_fits() proves to be the identity; DASH_REACH2 holds norm_within's bound.
        static_assert(dash_reach_fits(), "DASH_REACH2 needs reach + DASH_DIST[t] in [0, max]: norm_within(d, r < 0) is false");
        static_assert(Kin::DASH_DIST[0].raw() == 0, "DASH_REACH2[0] is norm_within's bound for the reach alone");
        static constexpr std::array<std::uint64_t, K::INTERCEPT_HORIZON + 1> DASH_REACH2 = dash_reach2();
        using Rd = typename S::rounding;
        constexpr int F = S::FRAC_BITS;
        const std::int64_t bpx = w.ball.pos.x.raw(), bpy = w.ball.pos.y.raw(), bvx = ball_vel.x.raw(), bvy = ball_vel.y.raw();
        const std::int64_t ppx = p.pos.x.raw(), ppy = p.pos.y.raw(), pvx = p.vel.x.raw(), pvy = p.vel.y.raw();
        for (int t = first_candidate(bpx - ppx, bpy - ppy, bvx, bvy, pvx, pvy, last_t); t <= last_t; ++t) {
          const auto ti = static_cast<std::size_t>(t);
          const std::int64_t br = Kin::BALL_ROLL[ti].raw(), pr = Kin::PLAYER_ROLL[ti].raw();
          const std::int64_t bx = bpx + chatrl::detail::shift_round<Rd>(bvx * br, F);
          const std::int64_t by = bpy + chatrl::detail::shift_round<Rd>(bvy * br, F);
          const std::int64_t dx = bx - (ppx + chatrl::detail::shift_round<Rd>(pvx * pr, F));
          const std::int64_t dy = by - (ppy + chatrl::detail::shift_round<Rd>(pvy * pr, F));
          const std::uint64_t d2 = static_cast<std::uint64_t>(dx * dx) + static_cast<std::uint64_t>(dy * dy);
          if (d2 > DASH_REACH2[ti]) continue;
          using Rep = typename S::rep;
          const Vec2<S> b{S::from_raw(static_cast<Rep>(bx)), S::from_raw(static_cast<Rep>(by))};
          if (d2 <= DASH_REACH2[0]) return {t, b};  // norm_within(d, reach): DASH_DIST[0] is 0
          // turn_then_dash's test DASH_DIST[t - k] >= dd - reach is dd <= reach + DASH_DIST[t - k] (no sum
          // saturates: dash_reach_fits), i.e. norm_within's d2 <= DASH_REACH2[t - k]; dd only when the turns matter.
          int most = -1;
          for (int k = 0; k <= 3 && t - k >= 1 && d2 <= DASH_REACH2[static_cast<std::size_t>(t - k)]; ++k) most = k;
          if (most == 3) return {t, b};
          const std::int64_t dd = S::from_wide_raw(static_cast<std::int64_t>(chatrl::detail::isqrt_round(d2))).raw();
          if (turns_afford(most, RawBearing{dir, dx, dy, dd})) return {t, b};
        }
        return no_arrival(w, p, ball_vel, last_t);
      }
    }
    for (int t = 0; t <= last_t; ++t) {
      const auto ti = static_cast<std::size_t>(t);
      const Vec2<S> b = w.ball.pos + ball_vel * Kin::BALL_ROLL[ti];
      const Vec2<S> me = p.pos + p.vel * Kin::PLAYER_ROLL[ti];
      const Vec2<S> d = b - me;
      // DASH_DIST[t] >= |d| - reach is necessary for either test below (DASH_DIST[t - turns] <= DASH_DIST[t]).
      if constexpr (is_fixed_v<S>) {
        if (!norm_within(d, reach + Kin::DASH_DIST[ti])) continue;
        if (norm_within(d, reach)) return {t, b};
      }
      const S dd = norm(d);
      if constexpr (!is_fixed_v<S>) {
        if (dd <= reach) return {t, b};
        if (Kin::DASH_DIST[ti] < dd - reach) continue;
      }
      if (turn_then_dash(t, d, dd)) return {t, b};
    }
    return no_arrival(w, p, ball_vel, last_t);
  }

  /// intercept_of's bearing test cb >= c for cb = dot(dir, d) / dd without the division (Fixed, the raw roll-out;
  /// dd > reach > 0): dot's two rounded products and its sum on raws, each narrowed by from_wide_raw as Fixed's
  /// operators narrow them; then for N = dot x 2^F, D = dd and H = floor(D / 2), div_round's quotient to nearest,
  /// sign(N) floor((|N| + H) / D), is at least c exactly when N + H >= c D (N >= 0) or -N + H <= (1 - c) D - 1
  /// (N < 0); truncated, floor(N / D) >= c exactly when N >= c D. The quotient needs no narrowing: dd > reach > 1 m,
  /// so |q| <= |dot|, which fits the Rep. The dot is formed at the first test, once dir is.
  struct RawBearing {
    const Vec2<S>& dir;
    std::int64_t dx, dy, dd;
    std::int64_t n = 0;
    bool formed = false;
    bool operator()(S c) noexcept {
      using Rd = typename S::rounding;
      constexpr int F = S::FRAC_BITS;
      if (!formed) {
        formed = true;
        const S px = S::from_wide_raw(chatrl::detail::shift_round<Rd>(std::int64_t{dir.x.raw()} * dx, F));
        const S py = S::from_wide_raw(chatrl::detail::shift_round<Rd>(std::int64_t{dir.y.raw()} * dy, F));
        n = std::int64_t{(px + py).raw()} * (std::int64_t{1} << F);
      }
      const std::int64_t cr = c.raw();
      if constexpr (std::is_same_v<Rd, round_nearest>) {
        const std::int64_t h = dd / 2;
        return n >= 0 ? n + h >= cr * dd : -n + h <= (1 - cr) * dd - 1;
      } else {
        return n >= cr * dd;
      }
    }
  };

  /// Fixed, raw roll-out of intercept_of: the first t <= last_t (last_t + 1 if none) whose squared-distance test
  /// can pass, by a lower bound on either axis. The loop's dx at t is dx0 + (bvx br - pvx pr) / 2^F to within
  /// 1 LSB (two rounded products, 1/2 LSB each to nearest, under 1 each for the other roundings: 2 LSB is taken),
  /// so |dx| >= |dx0| - (|bvx| br + |pvx| pr) / 2^F - 2; the test dx^2 + dy^2 <= R^2 + R (R = reach + DASH_DIST[t])
  /// needs |dx| <= R on both axes. That bound falls and R grows with t (the roll tables rise), so the t that
  /// cannot pass come first, and a binary search finds the first that can: 5 probes instead of the loop's steps
  /// before it. Every t it skips fails the loop's own test; the answer is the same.
  static int first_candidate(std::int64_t dx0, std::int64_t dy0, std::int64_t bvx, std::int64_t bvy, std::int64_t pvx,
                             std::int64_t pvy, int last_t) noexcept {
    constexpr int F = S::FRAC_BITS;
    static constexpr std::array<std::int64_t, K::INTERCEPT_HORIZON + 1> LIMIT = [] {
      std::array<std::int64_t, K::INTERCEPT_HORIZON + 1> a{};
      for (std::size_t t = 0; t < a.size(); ++t)
        a[t] = (std::int64_t{reach_m().raw()} + Kin::DASH_DIST[t].raw() + 2) * (std::int64_t{1} << F);
      return a;
    }();
    auto mag = [](std::int64_t v) { return v < 0 ? -v : v; };
    const std::int64_t ax = mag(dx0) * (std::int64_t{1} << F), ay = mag(dy0) * (std::int64_t{1} << F);
    const std::int64_t bx = mag(bvx), by = mag(bvy), qx = mag(pvx), qy = mag(pvy);
    const auto cannot = [&](int t) {
      const auto ti = static_cast<std::size_t>(t);
      const std::int64_t br = Kin::BALL_ROLL[ti].raw(), pr = Kin::PLAYER_ROLL[ti].raw();
      const bool far_x = ax - bx * br - qx * pr > LIMIT[ti], far_y = ay - by * br - qy * pr > LIMIT[ti];
      return far_x | far_y;  // both tested: no branch on the first
    };
    // The first t in [0, last_t] that can pass (last_t + 1 if none): a binary search whose number of steps depends
    // only on last_t, each probe's outcome (as good as random) choosing base and n rather than ending the loop.
    int base = 0, n = last_t + 1;  // the answer lies in [base, base + n]
    while (n > 0) {
      const int half = n / 2;
      const bool right = cannot(base + half);  // every t <= base + half cannot (cannot is monotone)
      base = right ? base + half + 1 : base;
      n = right ? n - half - 1 : half;
    }
    return base;
  }

  /// intercept_of's answer when no t <= last_t arrives: NOT_FASTEST for a search stopped before the horizon, else
  /// beyond_horizon.
  static Intercept<S> no_arrival(const World<S, T>& w, const Body<S>& p, Vec2<S> ball_vel, int last_t) noexcept {
    return last_t < K::INTERCEPT_HORIZON ? Intercept<S>{NOT_FASTEST, w.ball.pos} : beyond_horizon(w, p, ball_vel);
  }

  /// intercept_of's answer when no t <= 30 arrives: the ball at the horizon, 31 + its distance in cycles.
  static Intercept<S> beyond_horizon(const World<S, T>& w, const Body<S>& p, Vec2<S> ball_vel) noexcept {
    const auto h = static_cast<std::size_t>(K::INTERCEPT_HORIZON);
    const Vec2<S> b = w.ball.pos + ball_vel * Kin::BALL_ROLL[h];
    Intercept<S> r{};
    r.point = b;
    r.cycles = K::INTERCEPT_HORIZON + 1 + min(norm(b - p.pos), S::from_int(200)).to_int();
    return r;
  }

  /// cos(K::WHEN_TO_TURN_RAD), for Fixed a compile-time constant (the same expression).
  static S when_to_turn_cos() noexcept {
    if constexpr (is_fixed_v<S>) {
      static constexpr S C = cos(K::WHEN_TO_TURN_RAD);
      return C;
    } else {
      return cos(K::WHEN_TO_TURN_RAD);
    }
  }

  /// Fixed: every |x| and |y| of the roll-outs pos + vel x roll[t] (t <= 30) of the ball (bp, bv) and the
  /// player (pp, pv), and of their difference, is at most the Rep's max, by |shift_round(v, F)| <=
  /// (|v| >> F) + 1 (either rounding) and roll[t] <= max roll: then no product, sum or difference of
  /// intercept_of's roll-out saturates or wraps. True in play: |pos| <= 30 m, |v| <= 3 m/cycle give 105 m of 32,768.
  static constexpr bool rollout_fits(Vec2<S> bp, Vec2<S> bv, Vec2<S> pp, Vec2<S> pv) noexcept {
    constexpr auto roll_max = [](const std::array<S, Kin::N>& roll) {
      std::int64_t m = 0;
      for (int t = 0; t <= K::INTERCEPT_HORIZON; ++t) {
        const std::int64_t r = roll[static_cast<std::size_t>(t)].raw();
        m = r > m ? r : m;
      }
      return m;
    };
    constexpr std::int64_t BR = roll_max(Kin::BALL_ROLL), PR = roll_max(Kin::PLAYER_ROLL);
    constexpr std::int64_t REP_MAX = std::numeric_limits<typename S::rep>::max();
    auto mag = [](S v) { return v.raw() < 0 ? -std::int64_t{v.raw()} : std::int64_t{v.raw()}; };
    auto fits = [&](S b, S bvel, S q, S qvel) {
      return mag(b) + mag(q) + ((mag(bvel) * BR) >> S::FRAC_BITS) + ((mag(qvel) * PR) >> S::FRAC_BITS) + 2 <= REP_MAX;
    };
    return fits(bp.x, bv.x, pp.x, pv.x) && fits(bp.y, bv.y, pp.y, pv.y);
  }

  /// norm_within's bound R^2 + R for R = (reach + DASH_DIST[t]).raw(), as raw squares (Fixed only). The sum is
  /// formed on raws (GCC 12 rejects Fixed temporaries over Kinematics' tables in a constant expression);
  /// dash_reach_fits() proves it is the Fixed sum, not narrowed, and R >= 0 as norm_within needs.
  static constexpr std::array<std::uint64_t, K::INTERCEPT_HORIZON + 1> dash_reach2() noexcept {
    std::array<std::uint64_t, K::INTERCEPT_HORIZON + 1> a{};
    for (std::size_t t = 0; t < a.size(); ++t) {
      const std::int64_t r = std::int64_t{reach_m().raw()} + Kin::DASH_DIST[t].raw();
      a[t] = static_cast<std::uint64_t>(r * r + r);
    }
    return a;
  }
  static constexpr bool dash_reach_fits() noexcept {
    for (std::size_t t = 0; t <= static_cast<std::size_t>(K::INTERCEPT_HORIZON); ++t) {
      const std::int64_t r = std::int64_t{reach_m().raw()} + Kin::DASH_DIST[t].raw();
      if (r < 0 || r > std::numeric_limits<typename S::rep>::max()) return false;
    }
    return true;
  }

  /// The distance at which a moving player counts as having reached the ball: the kickable distance, as the
  /// framework's predictCommandToInterceptBall (dMaxDist = getMaximalKickDist = 1.085 m).
  static constexpr S reach_m() noexcept { return P::KICKABLE_AREA_M; }

  /// Interception estimates and squared ball distances of this cycle; the takers' estimates only when
  /// `takers` (with quantised vision the takers estimate from their own view instead).
  /// The fastest keeper is the one with the fewest cycles, ties to the one nearer the ball: a keeper after
  /// the first is searched only up to the cycles that would still make it the fastest (the same choice as
  /// comparing full estimates; a search beyond the horizon compares full estimates).
  static CycleInfo<S, T> cycle_info(const World<S, T>& w, bool takers = true) noexcept {
    CycleInfo<S, T> c{};
    for (std::size_t i = 0; i < NUM_PLAYERS; ++i) c.ball_d2[i] = norm2(w.players[i].pos - w.ball.pos);
    c.icpt[0] = intercept_of(w, 0);
    std::size_t best = 0;
    for (std::size_t i = 1; i < static_cast<std::size_t>(NUM_KEEPERS); ++i) {
      const bool nearer = c.ball_d2[i] < c.ball_d2[best];
      const int best_t = c.icpt[best].cycles;
      const int last_t = best_t > K::INTERCEPT_HORIZON ? K::INTERCEPT_HORIZON : (nearer ? best_t : best_t - 1);
      c.icpt[i] = intercept_of(w, i, last_t);
      if (c.icpt[i].cycles < best_t || (c.icpt[i].cycles == best_t && nearer)) best = i;
    }
    c.fastest_keeper = static_cast<int>(best);
    if (takers)
      for (std::size_t i = static_cast<std::size_t>(NUM_KEEPERS); i < NUM_PLAYERS; ++i) c.icpt[i] = intercept_of(w, i);
    return c;
  }

  static bool kickable(const World<S, T>& w, std::size_t i) noexcept {
    return norm_within(w.players[i].pos - w.ball.pos, P::KICKABLE_AREA_M);
  }

  // ---- movement skills ----

  /// Turn command that points the body along `target - pos`, compensating the inertia divisor.
  static Command<S> turn_to(const Body<S>& p, Vec2<S> target) noexcept {
    const S bearing = wrap_angle(heading(target - p.pos) - p.angle);
    return Command<S>::turn(turn_moment(bearing, norm(p.vel)));
  }

  /// moveToPos (BasicPlayer): seen from the rolled-out position, dash if the bearing is within 7 deg (power to
  /// cover min(distance, 1.2) this cycle); else turn if one or two turns suffice; else a braking dash.
  static Command<S> move_to(const Body<S>& p, Vec2<S> target) noexcept {
    return move_to(p, target, K::WHEN_TO_TURN_RAD, S{});
  }
  /// moveToPos(target, when_to_turn, dist_back): the dash also when the target lies within when_to_turn of straight
  /// behind and closer than dist_back (getPowerForDash's power: a backward dash).
  static Command<S> move_to(const Body<S>& p, Vec2<S> target, S when_to_turn, S dist_back) noexcept {
    const Vec2<S> rolled = p.pos + p.vel * Kin::PLAYER_ROLL[Kin::N - 1] * P::PLAYER_DECAY;
    const S bearing = wrap_angle(heading(target - rolled) - p.angle);
    const Vec2<S> dir = facing(p);
    const S fwd = dot(dir, p.vel);
    if (abs(bearing) <= when_to_turn ||
        (dist_back > S{} && abs(wrap_angle(bearing + P::PI)) <= when_to_turn && norm_below(target - p.pos, dist_back))) {
      const S along = min(dot(dir, target - p.pos), K::MOVE_MAX_STEP_M);
      return Command<S>::dash(clamp((along - fwd) / P::DASH_POWER_RATE, -P::MAX_POWER, P::MAX_POWER));
    }
    const S speed = norm(p.vel);
    const S cap = div_positive(P::PI, turn_divisor(speed)) +
                  div_positive(P::PI, S::one() + P::INERTIA_MOMENT * speed * P::PLAYER_DECAY);
    if (abs(bearing) <= cap) {
      return Command<S>::turn(turn_moment(bearing, speed));
    }
    return Command<S>::dash(clamp(-fwd / P::DASH_POWER_RATE, -P::MAX_POWER, P::MAX_POWER));
  }

  /// intercept (BasicPlayer): turn when the interception point lies off the body line (drawn through the
  /// position rolled out min(t, 4) cycles) by more than 0.9, 2 or 3 kickable radii (target within 10 m,
  /// 10-20 m, beyond), or behind and over 2.5 m away, and its bearing exceeds 7 deg; else dash toward it.
  static Command<S> intercept(const Body<S>& p, const Intercept<S>& ic) noexcept {
    const int roll = ic.cycles < 4 ? ic.cycles : 4;
    const Vec2<S> rolled = p.pos + p.vel * Kin::PLAYER_ROLL[static_cast<std::size_t>(roll)];
    const Vec2<S> dir = facing(p);
    const Vec2<S> d = ic.point - rolled;
    const S perp = abs(cross(dir, d));
    const S ka = P::KICKABLE_AREA_M;
    // |d| against 10, 20 and 2.5 m by norm_within (norm(d) <= r without the square root, the same decisions)
    const S thr = norm_within(d, S::from_int(10)) ? ka * S::from_ratio(9, 10) : (norm_within(d, S::from_int(20)) ? ka * 2 : ka * 3);
    const bool behind = dot(dir, d) < S{} && !norm_within(d, S::from_ratio(5, 2));
    if (perp > thr || behind) {
      // The bearing (an atan2) only matters for a point off the body line.
      const S bearing = wrap_angle(heading(d) - p.angle);
      if (abs(bearing) > K::WHEN_TO_TURN_RAD)
        return Command<S>::turn(turn_moment(bearing, norm(p.vel)));
    }
    const S along = dot(dir, ic.point - p.pos);
    const S fwd = dot(dir, p.vel);
    return Command<S>::dash(clamp((along - fwd) / P::DASH_POWER_RATE, -P::MAX_POWER, P::MAX_POWER));
  }

  /// unit(own0) for the keepers' own angle 0 (global 0) and the takers' (pi): for Fixed, compile-time constants.
  static Vec2<S> own0_dir(bool taker) noexcept {
    if constexpr (is_fixed_v<S>) {
      static constexpr Vec2<S> TAKER = unit(P::PI);
      return taker ? TAKER : unit_at_zero<S>();
    } else {
      return unit(taker ? P::PI : S{});
    }
  }

  /// BasicPlayer::intercept: interceptClose when the ball can be reached in under 3 cycles and it finds a
  /// command; else, when the position rolled out min(t, 4) cycles is within 0.5 m of the interception point, no
  /// move (predictCommandToInterceptBall returns CMD_ILLEGAL and intercept turns the body to the player's own
  /// angle 0); else the move toward the interception point. The takers' own angle 0 is global 180 deg (the right
  /// side's world model is mirrored). `w` is the world as player i believes it.
  static Command<S> intercept_cmd(const World<S, T>& w, std::size_t i, const Intercept<S>& ic,
                                  const Rules<S>& rules) noexcept {
    const Body<S>& p = w.players[i];
    const bool taker = i >= static_cast<std::size_t>(NUM_KEEPERS);
    const S own0 = taker ? P::PI : S{};
    if (ic.cycles < K::CLOSE_INTERCEPT_CYCLES) {
      const Command<S> c = intercept_close(w, i, own0, taker, rules);
      if (c.type != CommandType::none) return c;
    }
    const int roll = ic.cycles < 4 ? ic.cycles : 4;
    const Vec2<S> rolled = p.pos + p.vel * Kin::PLAYER_ROLL[static_cast<std::size_t>(roll)];
    if (norm_below(rolled - ic.point, K::INTERCEPT_STAND_M))
      return turn_to(Body<S>{p.pos + p.vel, p.vel, p.acc, p.angle}, p.pos + own0_dir(taker));  // turnBodyToPoint
    return intercept(p, ic);
  }

  /// Position after one dash of `power` (no noise), the speed capped at the rules' player_speed_max.
  static Vec2<S> after_dash(const Body<S>& p, S power, const Rules<S>& rules) noexcept {
    return p.pos + limit(p.vel + dash_accel(power, facing(p)), rules.player_speed_max);  // as Sim::step
  }
  /// getPowerForDash(rel, 1 cycle): the along-body distance (capped at player_speed_max) less the forward speed.
  static S power_for_dash1(const Body<S>& p, Vec2<S> rel, const Rules<S>& rules) noexcept {
    const Vec2<S> dir = facing(p);
    S acc = dot(dir, rel);
    if (acc > rules.player_speed_max) acc = rules.player_speed_max;
    acc -= dot(dir, p.vel);
    return clamp(acc / P::DASH_POWER_RATE, -P::MAX_POWER, P::MAX_POWER);
  }

  /// BasicPlayer::interceptClose (none = CMD_ILLEGAL). dash1: one dash onto the body line at 0.385 + 0.7/6 m from
  /// the ball's next position (the point further along the own x axis first), or toward the ball, if it ends
  /// within 0.95 x 1.085 m of it. An opponent within 3 m: dash1. Else turn toward the own angle 0 if the ball stays
  /// within 0.8 x 1.085 m after one (or two) turns and the body then lies within 25 deg of it; else, facing more
  /// than 25 deg off, collide with the ball on purpose (collideWithBall) or stop with a dash if the ball comes
  /// within 0.8 x 1.085 m; else the possible turn; else dash1.
  static Command<S> intercept_close(const World<S, T>& w, std::size_t i, S own0, bool taker,
                                    const Rules<S>& rules) noexcept {
    const Body<S>& p = w.players[i];
    const S kick_d = P::KICKABLE_AREA_M;
    const S ball_speed = norm(w.ball.vel);
    // 3 player_speed_max + (1 + ball_decay) ball_speed_max + kickable distance
    const S far = rules.player_speed_max * 3 + (S::one() + P::BALL_DECAY) * rules.ball_speed_max + kick_d;
    if (!norm_within(w.ball.pos - p.pos, far)) return {};
    const Vec2<S> pred1 = p.pos + p.vel;
    const Vec2<S> b1 = w.ball.pos + w.ball.vel;
    const Vec2<S> b2 = b1 + w.ball.vel * P::BALL_DECAY;
    bool opp_close = false;
    const std::size_t lo = taker ? 0 : NUM_KEEPERS, hi = taker ? NUM_KEEPERS : NUM_PLAYERS;
    for (std::size_t j = lo; j < hi; ++j)
      if (norm2(w.players[j].pos - p.pos) < K::CLOSE_OPPONENT_M * K::CLOSE_OPPONENT_M) opp_close = true;
    const S ang_turn = wrap_angle(own0 - p.angle);
    const S thr25 = K::CLOSE_TURN_RAD;
    const S keep = kick_d * K::CLOSE_KEEP_FRACTION;
    Command<S> dash1{};
    {
      const Vec2<S> dir = facing(p);
      const Vec2<S> rel = b1 - pred1;
      const S t0 = dot(rel, dir);
      const S perp = cross(dir, rel);
      const S r = P::BALL_PLAYER_MIN_M + P::KICKABLE_MARGIN_M / 6;
      const S reach = kick_d * K::CLOSE_REACH_FRACTION;
      if (abs(perp) <= r) {
        const S h = sqrt(r * r - perp * perp);
        Vec2<S> s1 = pred1 + dir * (t0 - h), s2 = pred1 + dir * (t0 + h);
        if (taker ? s2.x < s1.x : s2.x > s1.x) {
          const Vec2<S> t = s1;
          s1 = s2;
          s2 = t;
        }
        const S pw1 = power_for_dash1(p, s1 - p.pos, rules);
        if (norm_below(after_dash(p, pw1, rules) - b1, reach)) {
          dash1 = Command<S>::dash(pw1);
        } else {
          const S pw2 = power_for_dash1(p, s2 - p.pos, rules);
          if (norm_below(after_dash(p, pw2, rules) - b1, reach)) dash1 = Command<S>::dash(pw2);
        }
      }
      if (dash1.type == CommandType::none) {
        const S pw = power_for_dash1(p, b1 - p.pos, rules);
        if (norm_below(after_dash(p, pw, rules) - b1, reach)) dash1 = Command<S>::dash(pw);
      }
    }
    if (opp_close && dash1.type != CommandType::none) return dash1;
    const Vec2<S> to_own0 = own0_dir(taker);
    const Command<S> turn1 = turn_to(Body<S>{pred1, p.vel, p.acc, p.angle}, pred1 + to_own0);
    const S body1 = turned_angle(p.angle, turn1.power, norm(p.vel));
    Command<S> can_turn{};
    if (norm_below(pred1 - b1, keep)) {
      can_turn = turn1;
      if (abs(wrap_angle(own0 - body1)) < thr25) return turn1;
    }
    {
      const Vec2<S> v1 = p.vel * P::PLAYER_DECAY;
      const S speed1 = norm(v1);
      const S body2 = turned_angle(body1, turn_moment(wrap_angle(own0 - body1), speed1), speed1);
      if (norm_below(pred1 + v1 - b2, keep)) {
        can_turn = turn1;
        if (abs(wrap_angle(own0 - body2)) < thr25) return turn1;
      }
    }
    if (abs(ang_turn) > thr25) {
      if (norm_within(w.ball.pos - p.pos, ball_speed + rules.player_speed_max)) {  // collideWithBall
        if (norm_below(pred1 - b1, P::BALL_PLAYER_MIN_M))
          return turn_to(Body<S>{pred1, p.vel, p.acc, p.angle}, p.pos + to_own0);
        const S pw = power_for_dash1(p, b1 - p.pos, rules);
        if (norm_below(after_dash(p, pw, rules) - b1, P::BALL_PLAYER_MIN_M)) return Command<S>::dash(pw);
      }
      const S stop = power_for_dash1(p, Vec2<S>{}, rules);  // dashToPoint(own position)
      if (norm_below(after_dash(p, stop, rules) - b2, keep)) return Command<S>::dash(stop);
    }
    if (can_turn.type != CommandType::none) return can_turn;
    return dash1;
  }

  // ---- ball skills ----

  /// Kick command giving the ball the acceleration `accel` (clipped to full power), or none if out of reach.
  static Command<S> kick_accel(const Body<S>& p, const Body<S>& ball, Vec2<S> accel, S* power_needed = nullptr) noexcept {
    const S eff = kick_effectiveness(p.pos, p.angle, ball.pos) * P::KICK_POWER_RATE;
    if (eff <= S{}) return {};
    const S power = norm(accel) / eff;
    if (power_needed != nullptr) *power_needed = power;
    return Command<S>::kick(min(power, P::MAX_POWER), wrap_angle(heading(accel) - p.angle));
  }

  /// kickBallCloseToBody: put the ball at `spot` next cycle; if that needs more than full power, freeze a
  /// moving ball (cancel its velocity) or kick a still one at full power toward the spot.
  static Command<S> kick_to_spot(const Body<S>& p, const Body<S>& ball, Vec2<S> spot) noexcept {
    const Vec2<S> accel = spot - ball.pos - ball.vel;
    S need{};
    const Command<S> c = kick_accel(p, ball, accel, &need);
    if (c.type == CommandType::kick && need > P::MAX_POWER && norm(ball.vel) > K::FREEZE_SPEED)
      return kick_accel(p, ball, -ball.vel);
    return c;
  }

  /// holdBall(ratio): keep the ball at 0.385 + 0.7 ratio m from the body, on the side away from the nearest
  /// opponent (rotated 45 deg away from where it faces) when it is within 5 m of the ball; turn toward the
  /// far goal instead when the ball already sits there and stays in reach.
  static Command<S> hold_ball(const World<S, T>& w, std::size_t i, S ratio) noexcept {
    const Body<S>& h = w.players[i];
    const Body<S>& ball = w.ball;
    const bool keeper = i < NUM_KEEPERS;
    std::size_t opp = keeper ? NUM_KEEPERS : 0;
    const std::size_t lo = keeper ? NUM_KEEPERS : 0, hi = keeper ? NUM_PLAYERS : NUM_KEEPERS;
    for (std::size_t j = lo; j < hi; ++j)
      if (norm2(w.players[j].pos - ball.pos) < norm2(w.players[opp].pos - ball.pos)) opp = j;
    const Body<S>& o = w.players[opp];
    S dir = h.angle;
    if (norm2(o.pos - ball.pos) < K::HOLD_TAKER_NEAR_M * K::HOLD_TAKER_NEAR_M) {
      const S away = heading(h.pos - o.pos);
      const S facing = wrap_angle(o.angle - away);
      dir = wrap_angle(facing > S{} ? away - K::HOLD_ROTATE_RAD : away + K::HOLD_ROTATE_RAD);
    }
    const S spot_dist = P::BALL_PLAYER_MIN_M + ratio * P::KICKABLE_MARGIN_M;
    const Vec2<S> next = h.pos + h.vel;
    const Vec2<S> spot = next + polar(spot_dist, dir);
    // BasicPlayer::holdBall tests the ball against pos + polar(ratio, ang) with ang the body-relative kick angle
    // (0 without a near opponent) taken as a global one; the turn goes toward the player's own opponent goal,
    // (52.5, 0) for the keepers and (-52.5, 0) for the takers (the right side's world model is mirrored).
    const S rel = norm2(o.pos - ball.pos) < K::HOLD_TAKER_NEAR_M * K::HOLD_TAKER_NEAR_M ? wrap_angle(dir - h.angle) : S{};
    const Vec2<S> near = h.pos + polar(ratio, rel);
    if (norm(ball.pos - near) < K::HOLD_TURN_TOL_M && norm(ball.pos + ball.vel - next) < K::HOLD_STAY_M)
      return turn_to(h, Vec2<S>{keeper ? K::GOAL_X_M : -K::GOAL_X_M, S{}});
    return kick_to_spot(h, ball, spot);
  }

  /// Ball speed for a pass of d metres that arrives at 1.2 m/cycle (kickTo): 1.2 (1/0.94)^round(n),
  /// n = ln(1 + d (1/0.94 - 1) / 1.2) / ln(1/0.94).
  static S pass_speed(S d) noexcept {
    const S n = log(S::one() + d * Kin::INV_DECAY_M1 / K::PASS_END_SPEED) * Kin::INV_LN_INV_DECAY;
    int k = n.round_to_int();
    if (k < 0) k = 0;
    if (k >= Kin::N) k = Kin::N - 1;
    return K::PASS_END_SPEED * Kin::INV_DECAY_POW[static_cast<std::size_t>(k)];
  }

  /// directPass / kickTo(target, end speed 1.2): one kick if the needed power is within 105 % (130 % with a
  /// taker within 2 m of the ball); above 100 % the kick is accelerateBallToVelocity's full-power kick along the
  /// pass line. An unreachable speed: full power along the line if that gives > 0.85 x 2.7 m/cycle, else freeze
  /// the ball when it lies well (kick rate > 0.85), else a repositioning kick puts it 0.497 m in front of the body.
  /// A pass whose first step would hit the kicker's own body is shortened or lengthened around it.
  static Command<S> pass_to(const World<S, T>& w, std::size_t i, Vec2<S> target, const Rules<S>& rules) noexcept {
    const Body<S>& k = w.players[i];
    const Body<S>& ball = w.ball;
    const Vec2<S> to = target - ball.pos;
    const S d = norm(to);
    if (d <= S{}) return hold_ball(w, i, K::KEEPER_HOLD_RATIO);
    const Vec2<S> u = to * (S::one() / d);
    S v0 = pass_speed(d);
    if (norm_below(k.pos + k.vel - (ball.pos + u * v0), P::BALL_PLAYER_MIN_M)) {
      // kickTo: the ball would end on the body; aim its first step before or past the body's projection
      const S along = abs(dot(k.pos - ball.pos, u));
      v0 = v0 < along ? along - P::BALL_PLAYER_MIN_M : along + P::BALL_PLAYER_MIN_M;
    }
    const S eff = kick_effectiveness(k.pos, k.angle, ball.pos) * P::KICK_POWER_RATE;
    if (eff <= S{}) return {};
    if (v0 > rules.ball_speed_max) {
      const Command<S> c = accelerate_max(k, ball, u, eff);
      const Vec2<S> out = ball.vel + polar(P::MAX_POWER * eff, wrap_angle(c.dir + k.angle));
      if (norm(out) > K::MAX_KICK_FRACTION * P::BALL_ACCEL_MAX) return c;
      if (eff > K::MAX_KICK_FRACTION * P::KICK_POWER_RATE) return kick_accel(k, ball, -ball.vel);  // freezeBall
      return reposition(k, ball);
    }
    const Vec2<S> acc = u * v0 - ball.vel;
    S need{};
    const Command<S> c = kick_accel(k, ball, acc, &need);
    bool pressed = false;  // kickTo's dDistOpp: the opponent closest to the ball, measured from the ball
    for (std::size_t j = NUM_KEEPERS; j < NUM_PLAYERS; ++j)
      if (norm2(w.players[j].pos - ball.pos) < K::PASS_PRESSED_M * K::PASS_PRESSED_M) pressed = true;
    const S slack = pressed ? K::PASS_POWER_SLACK_PRESSED : K::PASS_POWER_SLACK;
    if (need > slack * P::MAX_POWER) return reposition(k, ball);
    if (need > P::MAX_POWER || !norm_below(acc, P::BALL_ACCEL_MAX)) return accelerate_max(k, ball, u, eff);
    return c;
  }

  /// accelerateBallToVelocity when the acceleration cannot be given: full power, in the direction that leaves the
  /// ball moving along u (the kick cancels the ball's velocity across u; asin of it as atan2).
  static Command<S> accelerate_max(const Body<S>& k, const Body<S>& ball, Vec2<S> u, S eff) noexcept {
    S x = cross(u, ball.vel) / (P::MAX_POWER * eff);
    if (x > S::one()) x = S::one();
    if (x < -S::one()) x = -S::one();
    const S asin_x = heading(Vec2<S>{sqrt(S::one() - x * x), x});
    return Command<S>::kick(P::MAX_POWER, wrap_angle(heading(u) - asin_x - k.angle));
  }

  static Command<S> reposition(const Body<S>& k, const Body<S>& ball) noexcept {
    const S spot_dist = P::BALL_PLAYER_MIN_M + K::REPOSITION_RATIO * P::KICKABLE_MARGIN_M;
    return kick_to_spot(k, ball, k.pos + k.vel + facing(k) * spot_dist);  // polar(spot_dist, k.angle)
  }

  /// The GetOpen grid of one cycle (getOpenForPassFromInRectangle, leastCongestedPointForPassInRectangle): the
  /// 5 x 5 points of the region minus a 15 % border, whether each is open (no taker in the pass cone from the
  /// pass-from point) and, at the open ones, every player's congestion term 1 / max(dist, 0.01 m). Both keepers
  /// getting open share one grid (their sums differ only in the player left out), which halves the norms and
  /// divisions; the sums are formed in the same order as one keeper's own search, so the point is the same.
  struct OpenGrid {
    static constexpr std::size_t POINTS = 25;
    std::array<Vec2<S>, POINTS> point{};
    std::array<bool, POINTS> open{};
    std::array<std::array<S, NUM_PLAYERS>, POINTS> inv_dist{};
  };

  static OpenGrid open_grid(const World<S, T>& w, Vec2<S> from) noexcept {
    OpenGrid g{};
    for (std::size_t k = 0; k < OpenGrid::POINTS; ++k) {
      g.point[k] = grid_point(k);
      g.open[k] = point_open(w, from, g.point[k]);
      if (!g.open[k]) continue;
      for (std::size_t j = 0; j < NUM_PLAYERS; ++j) g.inv_dist[k][j] = inv_dist_of(w.players[j].pos - g.point[k]);
    }
    return g;
  }

  /// Grid point k (row-major over gx, gy in -2..2).
  static constexpr Vec2<S> grid_point(std::size_t k) noexcept {
    const int gx = static_cast<int>(k / 5) - 2, gy = static_cast<int>(k % 5) - 2;
    constexpr S STEP = T::template getopen_grid_m<S>();
    return {STEP * gx, STEP * gy};
  }

  /// No taker inside the pass cone from `from` to point c. For Fixed, when open_fits() the same tests run on raw
  /// integers: the same products and shift_round as the Fixed operators, whose narrowing is then the identity.
  static bool point_open(const World<S, T>& w, Vec2<S> from, Vec2<S> c) noexcept {
    if constexpr (is_fixed_v<S>) {
      if (open_fits(w, from, c)) return point_open_raw(w, from, c);
    }
    return point_open_fixed(w, from, c);
  }
  /// point_open's raw-integer path: valid (equal to point_open_fixed) only where open_fits(w, from, c).
  static bool point_open_raw(const World<S, T>& w, Vec2<S> from, Vec2<S> c) noexcept {
    if constexpr (is_fixed_v<S>) {
      return cone_open(cone_of(w, from), c);
    } else {
      return point_open_fixed(w, from, c);
    }
  }
  /// What point_open_raw needs of the takers, once per pass-from point: each taker's raw offset from `from` and
  /// its squared length (the same products as per point: they do not depend on the grid point).
  struct Cone {
    std::int64_t fx = 0, fy = 0;
    std::array<std::int64_t, NUM_TAKERS> ox{}, oy{}, oo{};
  };
  static constexpr std::int64_t cone_prod(std::int64_t a, std::int64_t b) noexcept {
    return chatrl::detail::shift_round<typename S::rounding>(a * b, S::FRAC_BITS);
  }
  static Cone cone_of(const World<S, T>& w, Vec2<S> from) noexcept {
    Cone q;
    q.fx = from.x.raw();
    q.fy = from.y.raw();
    for (std::size_t t = 0; t < NUM_TAKERS; ++t) {
      const Vec2<S>& o = w.players[NUM_KEEPERS + t].pos;
      q.ox[t] = o.x.raw() - q.fx;
      q.oy[t] = o.y.raw() - q.fy;
      q.oo[t] = cone_prod(q.ox[t], q.ox[t]) + cone_prod(q.oy[t], q.oy[t]);
    }
    return q;
  }
  /// No taker in the pass cone to c, on raw integers (valid where open_fits): the same tests and products as
  /// point_open_fixed's Fixed operators, whose narrowing is then the identity.
  static bool cone_open(const Cone& q, Vec2<S> c) noexcept {
    const std::int64_t vx = std::int64_t{c.x.raw()} - q.fx, vy = std::int64_t{c.y.raw()} - q.fy;
    const std::int64_t vv = cone_prod(vx, vx) + cone_prod(vy, vy);
    for (std::size_t t = 0; t < NUM_TAKERS; ++t) {
      const std::int64_t along = cone_prod(q.ox[t], vx) + cone_prod(q.oy[t], vy);
      if (along <= 0 || along >= vv) continue;
      if (q.oo[t] >= vv) continue;
      const std::int64_t cr = cone_prod(vx, q.oy[t]) - cone_prod(vy, q.ox[t]);
      if ((cr < 0 ? -cr : cr) < cone_prod(K::GETOPEN_CONE_RATIO.raw(), along)) return false;
    }
    return true;
  }

  /// point_open on the Fixed operators (also the reference of its raw-integer path).
  static bool point_open_fixed(const World<S, T>& w, Vec2<S> from, Vec2<S> c) noexcept {
    const Vec2<S> v = c - from;
    const S vv = norm2(v);
    for (std::size_t j = NUM_KEEPERS; j < NUM_PLAYERS; ++j)
      if (in_cone(v, vv, w.players[j].pos - from)) return false;
    return true;
  }

  /// Fixed: `from`, c and the takers within 48 m of the centre on both axes (exact raw compares). Then every
  /// difference is below 96 m, every product and two-term sum of point_open below 2 x 96^2 = 18,432 m^2 + 2 LSB
  /// and the cone product below 0.3 x that, all inside the 32,768 of a format with 15 integer bits or more:
  /// nothing narrows (formats with fewer integer bits take the Fixed path).
  static constexpr bool open_fits(const World<S, T>& w, Vec2<S> from, Vec2<S> c) noexcept {
    if constexpr (S::INT_BITS < 15) return false;
    constexpr std::int64_t LIM = std::int64_t{48} << S::FRAC_BITS;
    auto in = [](Vec2<S> p) {
      return p.x.raw() <= LIM && p.x.raw() >= -LIM && p.y.raw() <= LIM && p.y.raw() >= -LIM;
    };
    static_assert(K::GETOPEN_CONE_RATIO.raw() >= 0 && K::GETOPEN_CONE_RATIO < S::one(), "open_fits assumes a ratio in [0, 1)");
    if (!in(from) || !in(c)) return false;
    for (std::size_t j = NUM_KEEPERS; j < NUM_PLAYERS; ++j)  // every taker point_open tests
      if (!in(w.players[j].pos)) return false;
    return true;
  }

  /// The congestion term of a player at offset d from a grid point: 1 / max(|d|, 0.01 m).
  static constexpr S inv_dist_of(Vec2<S> d) noexcept {
    S dj = norm(d);
    if (dj < S::from_ratio(1, 100)) dj = S::from_ratio(1, 100);
    return div_positive(S::one(), dj);
  }

  /// The least congested open point of the grid for keeper i (congestion = sum of 1/dist over the other
  /// players; ties: the first in grid order); the centre if no point is open.
  static Vec2<S> least_congested(const OpenGrid& g, std::size_t i) noexcept {
    Vec2<S> best{};
    S best_c = S::max();
    bool found = false;
    for (std::size_t k = 0; k < OpenGrid::POINTS; ++k) {
      if (!g.open[k]) continue;
      S cong{};
      for (std::size_t j = 0; j < NUM_PLAYERS; ++j)
        if (j != i) cong += g.inv_dist[k][j];
      if (cong < best_c) {
        best_c = cong;
        best = g.point[k];
        found = true;
      }
    }
    return found ? best : Vec2<S>{};
  }

  /// getOpenForPassFromInRectangle for keeper i alone: the least congested open grid point.
  static Vec2<S> get_open_point(const World<S, T>& w, std::size_t i, Vec2<S> from) noexcept {
    return least_congested(open_grid(w, from), i);
  }

  /// least_congested(open_grid(w, from), i) for every keeper i but `skip` (Fixed: exact values only where
  /// needed). A player's term inv_dist_of is a non-increasing function of its raw squared distance s, so the
  /// table INV_BOUND at the start of s's bucket (16 per octave) and of the next bucket bounds it within 3 %
  /// from one clz. Branch and bound per keeper i: the exact sum of the point with the least upper bound comes
  /// first (the incumbent); then, in grid order, a point is summed exactly only if its lower bound does not
  /// exceed the best exact sum so far. A point whose lower bound exceeds an exact sum below max() has a strictly
  /// larger sum and can be neither the least congested point nor a tie; equal sums go to the first point in grid
  /// order, as in least_congested. Exact terms are shared by both keepers: a handful of norms and divisions a
  /// cycle instead of about 110.
  static std::array<Vec2<S>, NUM_KEEPERS> open_targets(const World<S, T>& w, Vec2<S> from, std::size_t skip) noexcept {
    std::array<Vec2<S>, NUM_KEEPERS> target{};
    if constexpr (!prunes_open_grid()) {
      const OpenGrid g = open_grid(w, from);
      for (std::size_t i = 0; i < NUM_KEEPERS; ++i)
        if (i != skip) target[i] = least_congested(g, i);
    } else {
      constexpr std::size_t N = OpenGrid::POINTS;
      // A keeper's bounds leave its own term out of the all-player sums (exact integer sums). The lower bound
      // lb[i][k] is set at every point: the most an int64 holds where k is not open, below 2^31 where it is (the
      // assertion); inv (raw terms) is read only at points summed exactly, and left unzeroed.
      static_assert(INV_BOUND[0] <= std::numeric_limits<std::int32_t>::max() / static_cast<std::int64_t>(NUM_PLAYERS),
                    "a keeper's lower bound sum at an open point stays below best_c's S::max()");
      std::array<bool, N> exact{};
      std::array<std::array<std::int64_t, N>, NUM_KEEPERS> lb;
      std::array<std::array<typename S::rep, NUM_PLAYERS>, N> inv;
      const bool fits = open_fits_from(w, from);  // the grid points always fit (GRID_FITS)
      const Cone cone = cone_of(w, from);
      // Every player's squared raw offsets from the grid's 5 columns and 5 rows: the offset to GRID[k] squared
      // is dx2[j][k / 5] + dy2[j][k % 5], the same integer inv_bounds forms (10 products a player, not 50).
      std::array<std::array<std::uint64_t, 5>, NUM_PLAYERS> dx2, dy2;
      for (std::size_t j = 0; j < NUM_PLAYERS; ++j)
        for (std::size_t g = 0; g < 5; ++g) {
          const Vec2<S> d = w.players[j].pos - Vec2<S>{GRID[5 * g].x, GRID[g].y};
          const std::int64_t x = d.x.raw(), y = d.y.raw();
          dx2[j][g] = static_cast<std::uint64_t>(x * x);
          dy2[j][g] = static_cast<std::uint64_t>(y * y);
        }
      // Each keeper's open point of least upper bound (the first in grid order on ties), found as the bounds are.
      std::array<std::size_t, NUM_KEEPERS> first;
      std::array<std::int64_t, NUM_KEEPERS> least_hi;
      first.fill(N);
      least_hi.fill(std::numeric_limits<std::int64_t>::max());
      for (std::size_t k = 0; k < N; ++k) {
        const bool open = fits ? cone_open(cone, GRID[k]) : point_open_fixed(w, from, GRID[k]);
        if (!open) {
          for (std::size_t i = 0; i < NUM_KEEPERS; ++i) lb[i][k] = std::numeric_limits<std::int64_t>::max();
          continue;
        }
        std::array<std::int32_t, NUM_PLAYERS> lo, hi;
        std::int64_t lo_all = 0, hi_all = 0;
        for (std::size_t j = 0; j < NUM_PLAYERS; ++j) {
          inv_bounds_of(dx2[j][k / 5] + dy2[j][k % 5], lo[j], hi[j]);
          lo_all += lo[j];
          hi_all += hi[j];
        }
        for (std::size_t i = 0; i < NUM_KEEPERS; ++i) {  // no branch on the test: which point lowers it is data
          lb[i][k] = lo_all - lo[i];
          const std::int64_t h = hi_all - hi[i];
          const bool lower = (i != skip) & (h < least_hi[i]);
          least_hi[i] = lower ? h : least_hi[i];
          first[i] = lower ? k : first[i];
        }
      }
      for (std::size_t i = 0; i < NUM_KEEPERS; ++i) {
        if (i == skip) continue;
        std::size_t best = N;
        S best_c = S::max();
        const auto consider = [&](std::size_t k) {
          if (!exact[k]) {
            exact[k] = true;
            for (std::size_t j = 0; j < NUM_PLAYERS; ++j) inv[k][j] = inv_dist_of(w.players[j].pos - GRID[k]).raw();
          }
          S cong{};
          for (std::size_t j = 0; j < NUM_PLAYERS; ++j)
            if (j != i) cong += S::from_raw(inv[k][j]);
          if (cong < best_c || (best < N && cong == best_c && k < best)) {
            best_c = cong;
            best = k;
          }
        };
        if (first[i] < N) consider(first[i]);
        // One branch a point, almost never taken: a point that is not open has the largest lower bound, and while
        // no point is the best (best_c = S::max()) every open one is considered, as every bound is below it.
        for (std::size_t k = 0; k < N; ++k) {
          const bool other = k != first[i], within = lb[i][k] <= std::int64_t{best_c.raw()};
          if (other & within) consider(k);
        }
        target[i] = best < N ? GRID[best] : Vec2<S>{};
      }
    }
    return target;
  }

  /// The grid points, row-major (grid_point), and that every one lies within open_fits' 48 m.
  static constexpr std::array<Vec2<S>, OpenGrid::POINTS> GRID = [] {
    std::array<Vec2<S>, OpenGrid::POINTS> g{};
    for (std::size_t k = 0; k < OpenGrid::POINTS; ++k) g[k] = grid_point(k);
    return g;
  }();
  static constexpr bool GRID_FITS = [] {
    if constexpr (is_fixed_v<S>) {
      constexpr std::int64_t LIM = std::int64_t{48} << S::FRAC_BITS;
      for (const Vec2<S>& c : GRID)
        if (!(c.x.raw() <= LIM && c.x.raw() >= -LIM && c.y.raw() <= LIM && c.y.raw() >= -LIM)) return false;
    }
    return true;
  }();
  /// open_fits(w, from, c) for every grid point c at once: `from` and the takers (the grid points by GRID_FITS).
  static constexpr bool open_fits_from(const World<S, T>& w, Vec2<S> from) noexcept {
    static_assert(GRID_FITS, "the GetOpen grid lies within open_fits' 48 m of the centre");
    return open_fits(w, from, Vec2<S>{});
  }

  /// open_targets bounds the terms for saturating Fixed with a 32-bit Rep: every narrowing is then monotone
  /// (wrapping is not) and a term fits an int64 sum.
  static constexpr bool prunes_open_grid() noexcept {
    if constexpr (is_saturating_fixed_v<S>) {
      return std::numeric_limits<typename S::rep>::digits == 31;
    } else {
      return false;
    }
  }
  /// Raw bounds lo <= inv_dist_of(d).raw() <= hi from INV_BOUND.
  static void inv_bounds(Vec2<S> d, std::int64_t& lo, std::int64_t& hi) noexcept {
    const std::int64_t x = d.x.raw(), y = d.y.raw();
    std::int32_t l = 0, h = 0;
    inv_bounds_of(static_cast<std::uint64_t>(x * x) + static_cast<std::uint64_t>(y * y), l, h);  // s as norm()
    lo = l;
    hi = h;
  }
  /// inv_bounds of the raw squared length s.
  static void inv_bounds_of(std::uint64_t s, std::int32_t& lo, std::int32_t& hi) noexcept {
    const std::size_t b = inv_bucket(s);
    hi = INV_BOUND[b];
    lo = INV_BOUND[b + 1];
  }
  /// Bucket of the raw squared length s, 16 per octave and branch-free: with e the top bit of s | 16 (e >= 4),
  /// 16 (e - 4) + (s >> (e - 4)), which is s itself below 32 and grows by 16 an octave up to 975 at 2^64.
  static constexpr std::size_t INV_BUCKETS = 16 * 59 + 32;
  static constexpr std::size_t inv_bucket(std::uint64_t s) noexcept {
    const int e4 = 63 - 4 - __builtin_clzll(s | 16);
    return 16 * static_cast<std::size_t>(e4) + static_cast<std::size_t>(s >> e4);
  }
  /// The smallest s of bucket b.
  static constexpr std::uint64_t inv_bucket_start(std::size_t b) noexcept {
    if (b < 16) return b;
    return static_cast<std::uint64_t>(b % 16 + 16) << (b / 16 - 1);
  }
  /// inv_dist_of at each bucket's start (raw): by monotonicity the most any s of the bucket gives, and the
  /// next bucket's entry the least (the entry past the last bucket is 0). Fixed only (raw values, at most
  /// 1 / 0.01 m); 977 x 4 B.
  static constexpr auto INV_BOUND = [] {
    if constexpr (prunes_open_grid()) {
      std::array<std::int32_t, INV_BUCKETS + 1> t{};
      for (std::size_t b = 0; b < INV_BUCKETS; ++b) {
        const std::uint64_t s0 = inv_bucket_start(b);
        S dj = S::from_wide_raw(static_cast<std::int64_t>(chatrl::detail::isqrt_round(s0)));  // norm() of s0
        if (dj < S::from_ratio(1, 100)) dj = S::from_ratio(1, 100);
        t[b] = (S::one() / dj).raw();
      }
      return t;
    } else {
      return 0;
    }
  }();

  /// GetOpen: go to the least congested open point, or face the ball when within 1.5 m of it.
  static Command<S> get_open(const World<S, T>& w, std::size_t i, const OpenGrid& g) noexcept {
    return go_to_open(w, i, least_congested(g, i));
  }
  static Command<S> go_to_open(const World<S, T>& w, std::size_t i, Vec2<S> target) noexcept {
    const Body<S>& p = w.players[i];
    if (norm2(target - p.pos) < K::GETOPEN_DEADBAND_M * K::GETOPEN_DEADBAND_M) return turn_to(p, w.ball.pos);
    return move_to(p, target);
  }
  static Command<S> get_open(const World<S, T>& w, std::size_t i, const CycleInfo<S, T>& ci) noexcept {
    return get_open(w, i, open_grid(w, ci.icpt[static_cast<std::size_t>(ci.fastest_keeper)].point));
  }

  /// Teammate receiving Pass k (k = 1..N-1): the k-th closest other keeper to keeper i (ties: index order).
  static std::size_t pass_receiver(const World<S, T>& w, std::size_t i, int k) noexcept {
    std::array<int, NUM_KEEPERS - 1> o{};
    std::size_t n = 0;
    for (std::size_t j = 0; j < NUM_KEEPERS; ++j)
      if (j != i && n < o.size()) o[n++] = static_cast<int>(j);
    const Vec2<S> p = w.players[i].pos;
    detail::sort_by(o, 0, [&](int j) { return norm2(w.players[static_cast<std::size_t>(j)].pos - p); });
    const std::size_t r = k < 1 ? 0 : (static_cast<std::size_t>(k) > o.size() ? o.size() - 1 : static_cast<std::size_t>(k) - 1);
    return static_cast<std::size_t>(o[r]);
  }

  /// Executes macro action a (0 Hold, 1..N-1 Pass) for keeper i.
  static Command<S> keeper_action(const World<S, T>& w, std::size_t i, int a, const Rules<S>& rules) noexcept {
    if (a <= 0) return hold_ball(w, i, K::KEEPER_HOLD_RATIO);
    return pass_to(w, i, w.players[pass_receiver(w, i, a)].pos, rules);
  }

  /// Taker policy "hand" (KA KeepawayPlayer::taker); `view` is the world as this taker believes it. The closest
  /// taker with the ball holds it; with more than two takers, a taker that is neither of the two nearest the
  /// ball (ties: the lower index nearer) marks the most open keeper; a taker whose teammate has the ball faces
  /// it; else it intercepts.
  static Command<S> taker(const World<S, T>& w, const World<S, T>& view, std::size_t i, const CycleInfo<S, T>& ci,
                          const Rules<S>& rules) noexcept {
    std::size_t nearer = 0, mate = i;  // the takers strictly nearer the ball than i; with two takers, the other
    for (std::size_t j = NUM_KEEPERS; j < NUM_PLAYERS; ++j) {
      if (j == i) continue;
      mate = j;
      if (ci.ball_d2[j] < ci.ball_d2[i]) ++nearer;
    }
    if (kickable(view, i) && nearer == 0) return hold_ball(view, i, K::TAKER_HOLD_RATIO);
    if constexpr (T::NUM_TAKERS > 2) {
      std::size_t ahead = 0;  // sortClosestTo's rank of i among the takers
      for (std::size_t j = NUM_KEEPERS; j < NUM_PLAYERS; ++j)
        if (j != i && (ci.ball_d2[j] < ci.ball_d2[i] || (j < i && !(ci.ball_d2[i] < ci.ball_d2[j])))) ++ahead;
      if (ahead >= 2) return mark_most_open(w, view, i, static_cast<std::size_t>(ci.fastest_keeper));
    }
    std::size_t closest = 0;
    for (std::size_t j = 1; j < NUM_PLAYERS; ++j)
      if (ci.ball_d2[j] < ci.ball_d2[closest]) closest = j;
    const bool mate_has_it = T::NUM_TAKERS == 2 ? closest == mate : (closest >= NUM_KEEPERS && closest != i);
    if (mate_has_it && kickable(w, closest)) return turn_to(w.players[i], view.ball.pos);
    return intercept_cmd(view, i, rules.quantised_vision || rules.see_cadence ? intercept_of(view, i) : ci.icpt[i], rules);
  }

  /// markMostOpenOpponent(with_ball) for taker i: the first keeper (index order) with the fewest takers in the
  /// 0.3 pass cone from the keeper with the ball (getNrInSetInCone: none for with_ball itself), marked by
  /// mark(o, 4 m, MARK_BALL).
  static Command<S> mark_most_open(const World<S, T>& w, const World<S, T>& view, std::size_t i,
                                   std::size_t with_ball) noexcept {
    const Vec2<S> from = w.players[with_ball].pos;
    std::size_t best = with_ball, least = NUM_PLAYERS + 1;
    for (std::size_t o = 0; o < NUM_KEEPERS; ++o) {
      const Vec2<S> v = w.players[o].pos - from;
      const S vv = norm2(v);
      std::size_t n = 0;
      for (std::size_t j = NUM_KEEPERS; j < NUM_PLAYERS; ++j)
        if (in_cone(v, vv, w.players[j].pos - from)) ++n;
      if (n < least) {
        least = n;
        best = o;
      }
    }
    return mark(w, view, i, best);
  }

  /// mark(o, 4 m, MARK_BALL) for taker i: the marking point is keeper o's position moved 1 m toward the takers'
  /// side (getMarkingPosition: the world model mirrored, pos -= (1, 0)), then 4 m toward the ball. Within 2 m of it
  /// the taker turns to 80 deg off the keeper's direction, toward the ball's side; else moveToPos(point, 25 deg, 3 m).
  static Command<S> mark(const World<S, T>& w, const World<S, T>& view, std::size_t i, std::size_t o) noexcept {
    const Body<S>& p = w.players[i];
    const Vec2<S> shifted = w.players[o].pos + Vec2<S>{S::one(), S{}};
    const Vec2<S> point = shifted + polar(K::MARK_DIST_M, heading(view.ball.pos - shifted));
    if (norm_below(point - p.pos, K::MARK_TURN_M)) {
      const Vec2<S> to_opp = w.players[o].pos - p.pos, to_ball = view.ball.pos - p.pos;
      const S side = cross(to_opp, to_ball) < S{} ? -K::MARK_FACE_RAD : K::MARK_FACE_RAD;
      return turn_to(p, p.pos + unit(wrap_angle(heading(to_opp) + side)));
    }
    return move_to(p, point, K::MARK_WHEN_TO_TURN_RAD, K::MARK_DIST_BACK_M);
  }

  /// getNrInSetInCone(0.3) for one object at offset q from the cone's apex, v the apex-to-end offset (vv = |v|^2;
  /// GetOpen's pass cone is the same test): its foot on
  /// the line lies between the ends, its distance from the line is below 0.3 x the foot's distance from the apex,
  /// and it is nearer the apex than the end is (so a cone of length 0 holds nothing).
  static bool in_cone(Vec2<S> v, S vv, Vec2<S> q) noexcept {
    const S along = dot(q, v);  // |v| x the foot's distance from the apex
    if (along <= S{} || along >= vv) return false;
    if (norm2(q) >= vv) return false;
    return abs(cross(v, q)) < K::GETOPEN_CONE_RATIO * along;
  }
  static Command<S> taker(const World<S, T>& w, std::size_t i, const CycleInfo<S, T>& ci, const Rules<S>& rules) noexcept {
    return taker(w, perceive(w, i, rules), i, ci, rules);
  }

  /// Cycle t brings player i a see message (150 ms cadence, phase i): every cycle but t + i = 2 mod 3.
  static constexpr bool sees(std::int32_t time, std::size_t i) noexcept {
    return (static_cast<std::uint32_t>(time) + static_cast<std::uint32_t>(i)) % 3U != 2U;
  }

  /// The ball player i believes in this cycle: seen (perceive) on a see cycle, else the last belief rolled on
  /// one cycle with the player's own kick added (the server's ball update without noise, others' kicks unknown).
  static void update_belief(const World<S, T>& w, std::size_t i, const Rules<S>& rules, BallBelief<S>& b) noexcept {
    if (!rules.see_cadence || !b.valid || sees(w.time, i)) {
      b.ball = perceive_ball(w, i, rules);
    } else if (b.heard_time == w.time) {
      b.ball = b.heard;  // KA makeSayMessage: the passer's predicted ball, heard one cycle later
    } else {
      b.ball.vel = limit(b.ball.vel + limit(b.own_kick, P::BALL_ACCEL_MAX), rules.ball_speed_max);
      b.ball.pos += b.ball.vel;
      b.ball.vel = b.ball.vel * P::BALL_DECAY;
    }
    b.own_kick = {};
    b.valid = true;
    if (rules.held_ball_belief && i >= static_cast<std::size_t>(NUM_KEEPERS)) {
      for (std::size_t j = 0; j < NUM_PLAYERS; ++j)
        if (j != i && norm2(w.players[j].pos - b.ball.pos) <= P::KICKABLE_AREA_M * P::KICKABLE_AREA_M) b.ball.vel = {};
    }
  }

  /// KA makeSayMessage: a player whose kick sends the ball more than 0.2 m beyond its kickable area (a pass)
  /// says the ball it predicts after the kick; its teammates hear it next cycle (hear_decay 1).
  static void announce(const World<S, T>& w, std::size_t i, const Rules<S>& rules, Beliefs<S, T>& beliefs) noexcept {
    const BallBelief<S>& b = beliefs[i];
    if (b.own_kick == Vec2<S>{}) return;
    const Body<S>& p = w.players[i];
    Body<S> next = b.ball;
    next.vel = limit(next.vel + limit(b.own_kick, P::BALL_ACCEL_MAX), rules.ball_speed_max);
    next.pos += next.vel;
    next.vel = next.vel * P::BALL_DECAY;
    const S away = P::KICKABLE_AREA_M + S::from_ratio(1, 5);
    if (norm2(next.pos - (p.pos + p.vel)) <= away * away) return;
    const std::size_t lo = i < NUM_KEEPERS ? 0 : NUM_KEEPERS, hi = i < NUM_KEEPERS ? NUM_KEEPERS : NUM_PLAYERS;
    for (std::size_t j = lo; j < hi; ++j) {
      if (j == i) continue;
      beliefs[j].heard = next;
      beliefs[j].heard_time = w.time + 1;
    }
  }

  /// The acceleration player i expects its command c to give the ball it believes in (kick power rate model).
  static Vec2<S> expected_kick(const Body<S>& p, const Body<S>& ball, const Command<S>& c) noexcept {
    if (c.type != CommandType::kick) return {};
    const S eff = kick_effectiveness(p.pos, p.angle, ball.pos);
    if (eff <= S{}) return {};
    const S power = clamp(c.power, -P::MAX_POWER, P::MAX_POWER);
    return kick_accel_of(power, eff, wrap_angle(p.angle + clamp(c.dir, -P::PI, P::PI)));
  }

  /// Commands of all players for this cycle. `brain` decides for keepers with the ball (start / step) and
  /// memories hold each keeper's SMDP bookkeeping; follow-through cycles of a pass call no brain; `beliefs`
  /// carry each player's ball between see messages (rules.see_cadence).
  template <class Brain>
  static void decide(const World<S, T>& w, const Rules<S>& rules, Brain& brain, KeeperMemories<T>& mem,
                     Beliefs<S, T>& beliefs, Commands<S, T>& out) noexcept {
    const bool own_view = rules.quantised_vision || rules.see_cadence;
    const CycleInfo<S, T> ci = cycle_info(w, !own_view);
    bool have_features = false, have_targets = false;
    Features<S, T> f{};
    std::array<Vec2<S>, NUM_KEEPERS> open_target{};
    // Each player's view is w with the ball it believes in (and, with see_players, the players it sees): one copy
    // of w, whose ball is set for each player and whose players are put back after perceive_players.
    World<S, T> view = w;
    for (std::size_t i = 0; i < NUM_KEEPERS; ++i) {
      KeeperMemory& m = mem[i];
      const bool fastest = static_cast<int>(i) == ci.fastest_keeper;
      bool near = true, players_seen = false;
      if (rules.see_cadence) {
        update_belief(w, i, rules, beliefs[i]);
        view.ball = beliefs[i].ball;
      } else if (fastest || ci.ball_d2[i] < S::from_ratio(9, 4)) {
        // Without the cadence a keeper 1.5 m or more from the ball cannot see it kickable (the quantised
        // distance is at least 0.95 d - 0.05 > 1.085 m), and only the fastest keeper uses its view otherwise.
        view.ball = perceive_ball(w, i, rules);  // perceive(w, i, rules)
      } else {
        view.ball = w.ball;
        near = false;
      }
      if (near && kickable(view, i)) {
        if (rules.see_players) {
          perceive_players(w, i, view);
          f = features_of(view);
          players_seen = true;
        } else if (!have_features) {
          f = features_of(w);
          have_features = true;
        }
        int a = 0;
        const auto k = static_cast<int>(i);
        if (!m.acted) {
          a = static_cast<int>(brain.start(k, f));
        } else if (m.last_action > 0 && m.last_action_time == w.time - 1) {
          a = m.last_action;  // follow-through of a multi-kick pass: no decision, no reward
        } else {
          a = static_cast<int>(brain.step(k, w.time - m.last_action_time, f));
        }
        m.acted = true;
        m.last_action = a;
        m.last_action_time = w.time;
        out[i] = keeper_action(view, i, a, rules);
      } else if (fastest) {
        out[i] = intercept_cmd(view, i, own_view ? intercept_of(view, i) : ci.icpt[i], rules);
      } else {
        if (!have_targets) {
          const auto fk = static_cast<std::size_t>(ci.fastest_keeper);
          open_target = open_targets(w, ci.icpt[fk].point, fk);
          have_targets = true;
        }
        out[i] = go_to_open(w, i, open_target[i]);
      }
      if (rules.see_cadence) {
        beliefs[i].own_kick = expected_kick(w.players[i], view.ball, out[i]);
        if (rules.say_passes) announce(w, i, rules, beliefs);
      }
      if (players_seen) view.players = w.players;
    }
    for (std::size_t i = NUM_KEEPERS; i < NUM_PLAYERS; ++i) {
      if (rules.see_cadence) {
        update_belief(w, i, rules, beliefs[i]);
        view.ball = beliefs[i].ball;
      } else {
        view.ball = perceive_ball(w, i, rules);
      }
      out[i] = taker(w, view, i, ci, rules);
      if (rules.see_cadence) {
        beliefs[i].own_kick = expected_kick(w.players[i], view.ball, out[i]);
        if (rules.say_passes) announce(w, i, rules, beliefs);
      }
    }
  }

  /// decide() with every player seeing every cycle (no beliefs carried between cycles).
  template <class Brain>
  static void decide(const World<S, T>& w, const Rules<S>& rules, Brain& brain, KeeperMemories<T>& mem,
                     Commands<S, T>& out) noexcept {
    Beliefs<S, T> fresh{};
    Rules<S> every = rules;
    every.see_cadence = false;
    decide(w, every, brain, mem, fresh, out);
  }

  /// Episode end: each keeper that acted gets its last SMDP reward (cycles since its last action).
  template <class Brain>
  static void end_episode(std::int32_t end_time, Brain& brain, KeeperMemories<T>& mem) noexcept {
    for (std::size_t i = 0; i < NUM_KEEPERS; ++i) {
      if (mem[i].acted) brain.end(static_cast<int>(i), end_time - mem[i].last_action_time);
      mem[i] = KeeperMemory{};
    }
  }
};

/// A run: simulator + keeper bookkeeping. cycle() advances one 100 ms step with `brain` deciding for the keepers.
template <class S, class T = Team3v2>
class Game {
 public:
  using Team = T;
  Game(Era era, std::uint64_t seed) noexcept : sim_(era, seed) {}

  template <class Brain>
  EndCause cycle(Brain& brain) noexcept {
    Commands<S, T> cmds{};
    Players<S, T>::decide(sim_.world(), sim_.rules(), brain, mem_, beliefs_, cmds);
    const EndCause c = sim_.step(cmds);
    if (c != EndCause::none) Players<S, T>::end_episode(sim_.last_episode().end, brain, mem_);
    return c;
  }

  /// cycle() that also shows `observer` the cycle: observer.cycle(before, commands, after, cause), with `after` the
  /// world the game log's show line of the new time holds (on an episode end, the next episode's start). The
  /// one-argument cycle() above stays as it is, so a run without an observer compiles to the same code.
  template <class Brain, class Observer>
  EndCause cycle(Brain& brain, Observer& observer) noexcept {
    Commands<S, T> cmds{};
    const World<S, T> before = sim_.world();
    Players<S, T>::decide(before, sim_.rules(), brain, mem_, beliefs_, cmds);
    const EndCause c = sim_.step(cmds);
    if (c != EndCause::none) Players<S, T>::end_episode(sim_.last_episode().end, brain, mem_);
    observer.cycle(before, cmds, sim_.world(), c);
    return c;
  }

  /// Runs until the current episode ends (at most max_cycles); returns its record.
  template <class Brain>
  EpisodeRecord episode(Brain& brain, std::int32_t max_cycles = 1000000) noexcept {
    for (std::int32_t n = 0; n < max_cycles; ++n)
      if (cycle(brain) != EndCause::none) return sim_.last_episode();
    return EpisodeRecord{};
  }

  /// episode() with an observer (cycle(brain, observer)).
  template <class Brain, class Observer>
  EpisodeRecord episode(Brain& brain, Observer& observer, std::int32_t max_cycles = 1000000) noexcept {
    for (std::int32_t n = 0; n < max_cycles; ++n)
      if (cycle(brain, observer) != EndCause::none) return sim_.last_episode();
    return EpisodeRecord{};
  }

  const Sim<S, T>& sim() const noexcept { return sim_; }
  Sim<S, T>& sim() noexcept { return sim_; }
  const World<S, T>& world() const noexcept { return sim_.world(); }

 private:
  Sim<S, T> sim_;
  KeeperMemories<T> mem_{};
  Beliefs<S, T> beliefs_{};
};

}  // namespace chatrl::domains::keepaway
