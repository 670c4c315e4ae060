// SPDX-License-Identifier: MIT
// keepaway/sim.hpp: soccer-server kinematics and the KeepawayRef referee for N v M Keepaway (Team, 3v2 default) (research notes 1-2;
// rcssserver object.cpp MPObject::_inc, player.cpp dash/turn/kick, stadium collisions, referee.cpp KeepawayRef).
// One step() is one 100 ms cycle, in the server's order: apply every body command (turns at once, dashes and
// kicks as accelerations; kick legality on pre-move positions; kicks add up), move every object (accel and
// speed limits, speed-proportional noise, decay), resolve collisions, advance time, then the referee: ball out
// -> `o`; else taker possession >= turnover_cycles -> `t`; else update the possession count. An ended episode
// is recorded and the field reset at once (KeepawayRef::resetField). Randomness: physics noise and resets use
// their own Pcg32 streams of the run seed. Cost per cycle: ~6 norms and 6 sin/cos pairs; no heap.
#pragma once

#include "chatrl/domains/keepaway/spec.hpp"
#include "chatrl/domains/keepaway/state.hpp"
#include "chatrl/rng.hpp"

#include <array>
#include <cstddef>
#include <cstdint>

namespace chatrl::domains::keepaway {

inline constexpr std::uint64_t PHYSICS_STREAM = 0x6b77793170687973ULL;  // "kwy1phys"
inline constexpr std::uint64_t RESET_STREAM = 0x6b77793272657374ULL;    // "kwy2rest"

enum class CommandType : std::uint8_t { none, dash, turn, kick };

/// One body command. dash: power in [-100, 100]; turn: power = moment in radians, [-pi, pi];
/// kick: power in [-100, 100], dir in radians relative to the body.
template <class S>
struct Command {
  CommandType type = CommandType::none;
  S power{};
  S dir{};
  static constexpr Command dash(S p) noexcept { return {CommandType::dash, p, S{}}; }
  static constexpr Command turn(S moment) noexcept { return {CommandType::turn, moment, S{}}; }
  static constexpr Command kick(S p, S d) noexcept { return {CommandType::kick, p, d}; }
};

/// One command per player of team T.
template <class S, class T = Team3v2>
using Commands = std::array<Command<S>, static_cast<std::size_t>(T::NUM_PLAYERS)>;

/// A finished episode, as a .kwy line holds it.
struct EpisodeRecord {
  std::int32_t episode = 0, start = 0, end = 0;
  EndCause cause = EndCause::none;
  constexpr std::int32_t duration() const noexcept { return end - start; }
};

template <class S>
constexpr S clamp(S x, S lo, S hi) noexcept {
  return x < lo ? lo : (hi < x ? hi : x);
}

/// The inertia divisor of a turn, 1 + inertia_moment x speed (rcssserver Player::turn).
template <class S>
constexpr S turn_divisor(S speed) noexcept {
  return S::one() + Phys<S>::INERTIA_MOMENT * speed;
}
/// The turn moment that turns a player moving at `speed` by `bearing`: the divisor compensated, clipped to
/// [-pi, pi] (the framework's turnBodyToDirection).
template <class S>
constexpr S turn_moment(S bearing, S speed) noexcept {
  return clamp(bearing * turn_divisor(speed), -Phys<S>::PI, Phys<S>::PI);
}
/// The body angle after a turn of `moment` (the server's noise factor already applied) at `speed`.
template <class S>
constexpr S turned_angle(S angle, S moment, S speed) noexcept {
  return wrap_angle(angle + moment / turn_divisor(speed));
}

/// The acceleration a dash of `power` (in [-100, 100]) gives a player facing `dir`: dash_power_rate 0.006 as
/// x 3 / 500 (Q16.16's nearest 0.006 is 5.5e-4 off: 1.3 mm lost every 2.4 m); effort 1, stamina never runs out
/// (notes 2.5). The server's step and the players' one-dash predictions share it.
/// `dir` is the player's facing(): unit(angle) x r is polar(r, angle), the same vector.
template <class S>
constexpr Vec2<S> dash_accel(S power, Vec2<S> dir) noexcept {
  return dir * (power * 3 / 500);
}

/// The acceleration a kick of `power` (in [-100, 100]) at effectiveness `eff` gives the ball in direction `dir`:
/// kick_power_rate 0.027 as x 27 / 1000, exact. The server's step and the players' kick model share it.
template <class S>
constexpr Vec2<S> kick_accel_of(S power, S eff, S dir) noexcept {
  return polar(power * 27 / 1000 * eff, dir);
}

/// Kick power rate factor of the server (player.cpp kick): 1 - 0.25 dir_diff/180 - 0.25 dist_gap/margin,
/// for the ball at `ball` and a kicker at `pos` facing `angle`. Returns 0 when the ball is out of reach.
template <class S>
constexpr S kick_effectiveness(Vec2<S> pos, S angle, Vec2<S> ball) noexcept {
  using P = Phys<S>;
  const Vec2<S> d = ball - pos;
  if (!norm_within(d, P::KICKABLE_AREA_M)) return S{};  // dd > kickable area, without the square root
  const S dd = norm(d);
  const S dir_diff = abs(wrap_angle(heading(d) - angle));
  S gap = dd - P::BALL_PLAYER_MIN_M;
  if (gap < S{}) gap = S{};
  const S quarter = S::from_ratio(1, 4);
  return S::one() - quarter * div_positive(dir_diff, P::PI) - quarter * div_positive(gap, P::KICKABLE_MARGIN_M);
}

template <class S, class T = Team3v2>
class Sim {
  using P = Phys<S>;
  static constexpr int NUM_KEEPERS = T::NUM_KEEPERS;
  static constexpr int NUM_PLAYERS = T::NUM_PLAYERS;

 public:
  using Team = T;
  using WorldT = World<S, T>;
  using CommandsT = Commands<S, T>;

  Sim(Era era, std::uint64_t seed) noexcept
      : rules_(Rules<S>::make(era)), noise_(seed, PHYSICS_STREAM), reset_rng_(seed, RESET_STREAM) {
    reset_field();
    // Body angles persist across episodes (Player::place keeps them); start every player facing the centre.
    for (auto& p : world_.players) p.face(heading(-p.pos));
  }

  const WorldT& world() const noexcept { return world_; }
  WorldT& world_mut() noexcept { return world_; }
  const Rules<S>& rules() const noexcept { return rules_; }
  /// Rule switches (e.g. quantised_vision) may be changed between cycles.
  Rules<S>& rules_mut() noexcept { return rules_; }

  /// Whether collide's first pass can find an overlapping pair (saturating Fixed; always true otherwise): a pair
  /// overlaps only if norm_below(d, min_d), which needs |dx| and |dy| at most R = min_d's raw - 1 (else dx^2 > R^2 +
  /// R). Tested on the exact int64 differences without squares: a difference Fixed's subtraction would saturate is
  /// beyond R either way (a wrapped one need not be, hence saturate only). No pair within the box: no pass moves
  /// anything and no velocity bounces, so collide returns unchanged.
  bool may_overlap() const noexcept {
    if constexpr (is_saturating_fixed_v<S>) {
      constexpr std::int64_t RB = P::BALL_PLAYER_MIN_M.raw() - 1, RP = P::PLAYER_PLAYER_MIN_M.raw() - 1;
      static_assert(RB >= 0 && RP >= 0, "the overlap distances are positive");
      // |a - b| <= R as one unsigned compare: a - b + R in [0, 2R]
      const auto within = [](std::int64_t a, std::int64_t b, std::int64_t r) {
        return static_cast<std::uint64_t>(a - b + r) <= static_cast<std::uint64_t>(2 * r);
      };
      const std::int64_t bx = world_.ball.pos.x.raw(), by = world_.ball.pos.y.raw();
      bool any = false;  // accumulated without a branch per pair
      for (std::size_t i = 0; i < static_cast<std::size_t>(NUM_PLAYERS); ++i) {
        const std::int64_t xi = world_.players[i].pos.x.raw(), yi = world_.players[i].pos.y.raw();
        const bool ball_x = within(xi, bx, RB), ball_y = within(yi, by, RB);
        any |= ball_x & ball_y;
        for (std::size_t j = i + 1; j < static_cast<std::size_t>(NUM_PLAYERS); ++j) {
          const bool near_x = within(world_.players[j].pos.x.raw(), xi, RP);
          const bool near_y = within(world_.players[j].pos.y.raw(), yi, RP);
          any |= near_x & near_y;
        }
      }
      return any;
    } else {
      return true;
    }
  }

  const EpisodeRecord& last_episode() const noexcept { return last_; }

  /// One cycle. Returns the end cause of the episode that ended this cycle (none if play goes on); on an end
  /// the record is in last_episode() and the field has already been reset for the next episode.
  EndCause step(const CommandsT& cmds) noexcept {
    apply_commands(cmds);
    move(world_.ball, P::BALL_ACCEL_MAX, rules_.ball_speed_max, P::BALL_RAND, P::BALL_DECAY);
    for (auto& p : world_.players) move(p, P::PLAYER_ACCEL_MAX, rules_.player_speed_max, P::PLAYER_RAND, P::PLAYER_DECAY);
    collide();
    ++world_.time;
    const EndCause c = referee();
    if (c != EndCause::none) {
      last_ = EpisodeRecord{world_.episode, world_.episode_start, world_.time, c};
      ++world_.episode;
      world_.episode_start = world_.time;
      reset_field();
    }
    return c;
  }

  /// KeepawayRef::resetField: keepers to positions k0, k0 + 1, ... mod N (k0 uniform): positions 0-2 are three
  /// corner boxes, 3 and up U[-1, 1]^2 at the centre; every taker to the fourth corner; the ball at
  /// (-L/2 + 4, -L/2 + 4) at rest; velocities zeroed, body angles kept; take_time zeroed.
  void reset_field() noexcept {
    const S three = S::from_int(3), half = T::template half_region_m<S>();
    const auto k0 = static_cast<int>(reset_rng_.below(NUM_KEEPERS));
    for (int i = 0; i < NUM_KEEPERS; ++i) {
      const int corner = (k0 + i) % NUM_KEEPERS;
      Vec2<S> p{};
      if (corner < 3) {
        const S ux = reset_rng_.uniform(S{}, three), uy = reset_rng_.uniform(S{}, three);
        if (corner == 0) p = {-half + ux, -half + uy};
        if (corner == 1) p = {half - ux, -half + uy};
        if (corner == 2) p = {half - ux, half - uy};
      } else {
        const S ux = reset_rng_.uniform(-S::one(), S::one()), uy = reset_rng_.uniform(-S::one(), S::one());
        p = {ux, uy};
      }
      place(world_.players[static_cast<std::size_t>(i)], p);
    }
    for (int i = NUM_KEEPERS; i < NUM_PLAYERS; ++i) {
      const S ux = reset_rng_.uniform(S{}, three), uy = reset_rng_.uniform(S{}, three);
      place(world_.players[static_cast<std::size_t>(i)], {-half + ux, half - uy});
    }
    const S ball0 = S::from_int(4) - half;
    world_.ball.pos = {ball0, ball0};
    world_.ball.vel = {};
    world_.ball.acc = {};
    world_.take_time = 0;
  }

 private:
  static void place(Body<S>& b, Vec2<S> p) noexcept {
    b.pos = p;
    b.vel = {};
    b.acc = {};
  }

  void apply_commands(const CommandsT& cmds) noexcept {
    const Vec2<S> ball = world_.ball.pos;  // kick legality and power on pre-move positions
    for (std::size_t i = 0; i < static_cast<std::size_t>(NUM_PLAYERS); ++i) {
      Body<S>& p = world_.players[i];
      const Command<S>& c = cmds[i];
      switch (c.type) {
        case CommandType::none: break;
        case CommandType::dash: {
          const S power = clamp(c.power, -P::MAX_POWER, P::MAX_POWER);
          p.acc += dash_accel(power, facing(p));
          break;
        }
        case CommandType::turn: {
          const S moment = clamp(c.power, -P::PI, P::PI);
          const S r = rules_.noise ? noise_.uniform(-P::PLAYER_RAND, P::PLAYER_RAND) : S{};
          p.face(turned_angle(p.angle, moment * (S::one() + r), norm(p.vel)));
          break;
        }
        case CommandType::kick: {
          const S eff = kick_effectiveness(p.pos, p.angle, ball);
          if (eff <= S{}) break;  // out of reach: the server ignores the kick
          const S power = clamp(c.power, -P::MAX_POWER, P::MAX_POWER);
          const S dir = clamp(c.dir, -P::PI, P::PI);
          world_.ball.acc += kick_accel_of(power, eff, wrap_angle(p.angle + dir));
          if (rules_.noise && rules_.kick_rand > S{}) kick_noise(p, ball, power);
          break;
        }
      }
    }
  }

  /// rcssserver 12+ Player::kick noise: a vector of length U[0, m] in a uniform direction, with
  /// m = kick_rand * power/100 * (1 + 0.25 (dir_diff/pi + dist_gap/margin) + 0.5 |v_ball| / (speed_max decay)).
  void kick_noise(const Body<S>& p, Vec2<S> ball, S power) noexcept {
    const Vec2<S> d = ball - p.pos;
    const S dir_diff = abs(wrap_angle(heading(d) - p.angle));
    S gap = norm(d) - P::BALL_PLAYER_MIN_M;
    if (gap < S{}) gap = S{};
    const S quarter = S::from_ratio(1, 4), half = S::from_ratio(1, 2);
    const S speed_term = norm(world_.ball.vel) / (rules_.ball_speed_max * P::BALL_DECAY);
    const S m = rules_.kick_rand * (abs(power) / P::MAX_POWER) *
                (S::one() + quarter * (dir_diff / P::PI + gap / P::KICKABLE_MARGIN_M) + half * speed_term);
    const S len = noise_.uniform(S{}, m);
    const S ang = noise_.uniform(-P::PI, P::PI);
    world_.ball.acc += polar(len, ang);
  }

  /// MPObject::_inc: accel and speed limits, speed-proportional noise, integrate, decay.
  void move(Body<S>& b, S accel_max, S speed_max, S rand, S decay) noexcept {
    b.vel += limit(b.acc, accel_max);
    // limit(b.vel, speed_max) keeping the speed it computes (norm of the limited velocity) for the noise.
    S speed = norm(b.vel);
    if (speed > speed_max && speed > S{}) {
      b.vel = b.vel * (speed_max / speed);
      speed = norm(b.vel);
    }
    const S r = rand * speed;
    if (rules_.noise && r > S{}) {
      if (rules_.polar_noise) {
        const S len = noise_.uniform(S{}, r);
        const S ang = noise_.uniform(-P::PI, P::PI);
        b.vel += polar(len, ang);
      } else {
        const S nx = noise_.uniform(-r, r), ny = noise_.uniform(-r, r);
        b.vel += Vec2<S>{nx, ny};
      }
    }
    b.pos += b.vel;
    b.vel = b.vel * decay;
    b.acc = {};
  }

  /// Stadium::collisions: up to 10 passes; every overlapping pair is pushed apart symmetrically (an object
  /// in several pairs moves by the mean of its pushes); collided objects then get v *= -0.1.
  void collide() noexcept {
    constexpr int N = NUM_PLAYERS + 1;  // index 0 = ball
    constexpr auto NB = static_cast<std::size_t>(N);
    if (!may_overlap()) return;  // the loop below would change nothing
    std::array<bool, NB> hit{};
    for (int pass = 0; pass < 10; ++pass) {
      std::array<Vec2<S>, NB> push{};
      std::array<std::int32_t, NB> count{};
      bool any = false;
      for (int i = 0; i < N; ++i) {
        for (int j = i + 1; j < N; ++j) {
          const S min_d = i == 0 ? P::BALL_PLAYER_MIN_M : P::PLAYER_PLAYER_MIN_M;
          const Vec2<S> d = body(j).pos - body(i).pos;
          if (!norm_below(d, min_d)) continue;  // dd >= min_d, decided without the square root
          const S dd = norm(d);
          // direction i -> j; coincident centres separate along x.
          const Vec2<S> u = dd > S{} ? d * (S::one() / dd) : Vec2<S>{S::one(), S{}};
          const S half = (min_d + P::COLLISION_EPS_M - dd) * S::from_ratio(1, 2);
          push[static_cast<std::size_t>(i)] -= u * half;
          push[static_cast<std::size_t>(j)] += u * half;
          ++count[static_cast<std::size_t>(i)];
          ++count[static_cast<std::size_t>(j)];
          hit[static_cast<std::size_t>(i)] = hit[static_cast<std::size_t>(j)] = true;
          any = true;
        }
      }
      if (!any) break;
      for (int i = 0; i < N; ++i) {
        const auto k = static_cast<std::size_t>(i);
        if (count[k] > 0) body(i).pos += push[k] * (S::one() / S::from_int(count[k]));
      }
    }
    for (int i = 0; i < N; ++i)
      if (hit[static_cast<std::size_t>(i)]) body(i).vel = body(i).vel * P::COLLISION_BOUNCE;
  }

  Body<S>& body(int i) noexcept { return i == 0 ? world_.ball : world_.players[static_cast<std::size_t>(i - 1)]; }

  /// KeepawayRef::analyse, after movement: out (centre not strictly inside) -> `o`; taker possession for
  /// turnover_cycles counted cycles -> `t` (tested before this cycle's count, so declared one cycle later);
  /// a taker within the radius counts up, else a keeper within it resets, else the count is kept.
  EndCause referee() noexcept {
    const Vec2<S> b = world_.ball.pos;
    const S h = T::template half_region_m<S>();
    if (!(abs(b.x) < h && abs(b.y) < h)) return EndCause::out;
    if (world_.take_time >= rules_.turnover_cycles) return EndCause::taken;
    const S r2 = rules_.possession_radius_m * rules_.possession_radius_m;
    bool taker = false, keeper = false;
    for (int i = 0; i < NUM_PLAYERS; ++i) {
      if (norm2(world_.players[static_cast<std::size_t>(i)].pos - b) <= r2) (i < NUM_KEEPERS ? keeper : taker) = true;
    }
    if (taker) {
      ++world_.take_time;
    } else if (keeper) {
      world_.take_time = 0;
    }
    return EndCause::none;
  }

  Rules<S> rules_;
  Pcg32 noise_;
  Pcg32 reset_rng_;
  WorldT world_{};
  EpisodeRecord last_{};
};

}  // namespace chatrl::domains::keepaway
