// SPDX-License-Identifier: MIT
// keepaway/state.hpp: the simulator's state. Vec2 (metres or m/cycle), a moving Body (position, velocity,
// pending acceleration, body angle in radians), and World: the ball, the players (keepers first, then takers),
// the cycle counter and the referee's bookkeeping. Geometry helpers are exact for Real and, for Fixed,
// compute norms from the raw squares in 64-bit integers (a Q16.16 square of 0.001 m would round to zero).
// World is a template over the Team (spec.hpp; 3v2 by default). RAM: World<Q16_16> is 6 bodies x 28 bytes +
// 16 bytes (N + M + 1 bodies for another team).
#pragma once

#include "chatrl/domains/keepaway/spec.hpp"
#include "chatrl/fixed.hpp"
#include "chatrl/fixed_math.hpp"

#include <array>
#include <cstddef>
#include <cstdint>

namespace chatrl::domains::keepaway {

template <class S>
struct Vec2 {
  S x{}, y{};
  friend constexpr Vec2 operator+(Vec2 a, Vec2 b) noexcept { return {a.x + b.x, a.y + b.y}; }
  friend constexpr Vec2 operator-(Vec2 a, Vec2 b) noexcept { return {a.x - b.x, a.y - b.y}; }
  friend constexpr Vec2 operator-(Vec2 a) noexcept { return {-a.x, -a.y}; }
  friend constexpr Vec2 operator*(Vec2 a, S k) noexcept { return {a.x * k, a.y * k}; }
  friend constexpr bool operator==(Vec2 a, Vec2 b) noexcept { return a.x == b.x && a.y == b.y; }
  constexpr Vec2& operator+=(Vec2 b) noexcept { return *this = *this + b; }
  constexpr Vec2& operator-=(Vec2 b) noexcept { return *this = *this - b; }
};

/// a . b. Always inlined: GCC otherwise calls it from intercept_of and perceive_ball, about 30 instructions a call
/// for two products and a sum.
template <class S>
[[gnu::always_inline]] constexpr S dot(Vec2<S> a, Vec2<S> b) noexcept {
  return a.x * b.x + a.y * b.y;
}
template <class S>
constexpr S cross(Vec2<S> a, Vec2<S> b) noexcept { return a.x * b.y - a.y * b.x; }

namespace detail {
// The exact fast square root now lives in core (fixed_math.hpp); these names stay for the equivalence tests.
using chatrl::detail::isqrt_round;
using chatrl::detail::isqrt_round_bitwise;
}  // namespace detail

/// a / b where the callers' saturating arithmetic keeps b positive (a constant, a clamped distance, 1 + 5 |v|):
/// for saturating Fixed, operator/ without its test for a zero divisor, always inlined, so a constant divisor becomes
/// a multiply (the same quotient: operator/ is this expression for b != 0). Other formats divide by operator/: under
/// wrap, 1 + 5 |v| can wrap to 0.
template <class S>
[[gnu::always_inline]] constexpr S div_positive(S a, S b) noexcept {
  if constexpr (is_saturating_fixed_v<S>) {
    return S::from_wide_raw(
        chatrl::detail::div_round<typename S::rounding>(std::int64_t{a.raw()} * S::ONE_RAW, b.raw()));
  } else {
    return a / b;
  }
}

/// |v|. For Fixed, from the exact 64-bit sum of raw squares (correctly rounded).
template <class S>
constexpr S norm(Vec2<S> v) noexcept {
  if constexpr (is_fixed_v<S>) {
    const std::int64_t x = v.x.raw(), y = v.y.raw();
    const std::uint64_t s = static_cast<std::uint64_t>(x * x) + static_cast<std::uint64_t>(y * y);
    return S::from_wide_raw(static_cast<std::int64_t>(detail::isqrt_round(s)));
  } else {
    using chatrl::sqrt;
    return sqrt(v.x * v.x + v.y * v.y);
  }
}
/// norm(v) <= r, decided as norm() would decide it. For Fixed without the square root: round(sqrt(s)) <= R
/// exactly when s <= R^2 + R (s the raw squares, R = r's raw value), so the result is bit-identical.
template <class S>
constexpr bool norm_within(Vec2<S> v, S r) noexcept {
  if constexpr (is_fixed_v<S>) {
    if (r.raw() < 0) return false;
    const std::int64_t x = v.x.raw(), y = v.y.raw(), R = r.raw();
    const std::uint64_t s = static_cast<std::uint64_t>(x * x) + static_cast<std::uint64_t>(y * y);
    return s <= static_cast<std::uint64_t>(R * R + R);
  } else {
    return norm(v) <= r;
  }
}
/// norm(v) < r, decided as norm() would decide it: for Fixed norm(v) < r is norm(v) <= r - 1 LSB (norm_within),
/// and false for r <= 0.
template <class S>
constexpr bool norm_below(Vec2<S> v, S r) noexcept {
  if constexpr (is_fixed_v<S>) {
    if (r.raw() <= 0) return false;
    return norm_within(v, S::from_raw(r.raw() - 1));
  } else {
    return norm(v) < r;
  }
}
/// |v|^2 = dot(v, v) (Fixed: rounded once; distances here stay below 181 m, so it never saturates). Always inlined:
/// its callers compare it with a constant in their loops (GCC otherwise calls dot from the larger ones).
template <class S>
[[gnu::always_inline]] constexpr S norm2(Vec2<S> v) noexcept { return v.x * v.x + v.y * v.y; }
template <class S>
constexpr S dist(Vec2<S> a, Vec2<S> b) noexcept { return norm(a - b); }

/// Angle of v in radians, (-pi, pi].
template <class S>
constexpr S heading(Vec2<S> v) noexcept {
  using chatrl::atan2;
  return atan2(v.y, v.x);
}
/// (heading(v) * scale).round_to_int() (scale >= 0: a heading in whole degrees); Fixed stops atan2's CORDIC as
/// soon as the integer is known (chatrl::atan2_round, the same value).
template <class S>
constexpr std::int32_t heading_round(Vec2<S> v, S scale) noexcept {
  if constexpr (is_fixed_v<S>) {
    return chatrl::atan2_round(v.y, v.x, scale);
  } else {
    return (heading(v) * scale).round_to_int();
  }
}
/// Unit vector at angle a (radians) scaled by r.
template <class S>
constexpr Vec2<S> polar(S r, S a) noexcept {
  if constexpr (is_fixed_v<S>) {
    S s{}, c{};  // one reduction for both: the values of cos(a) and sin(a)
    chatrl::detail::sin_cos_rounded(a, s, c);
    return {r * c, r * s};
  } else {
    using chatrl::cos;
    using chatrl::sin;
    return {r * cos(a), r * sin(a)};
  }
}
/// The unit vector at angle a (radians): polar(1, a) without its products by one (1 x v is v, for Fixed as for
/// double).
template <class S>
constexpr Vec2<S> unit(S a) noexcept {
  if constexpr (is_fixed_v<S>) {
    S s{}, c{};
    chatrl::detail::sin_cos_rounded(a, s, c);
    return {c, s};
  } else {
    using chatrl::cos;
    using chatrl::sin;
    return {cos(a), sin(a)};
  }
}
/// a wrapped into (-pi, pi].
template <class S>
constexpr S wrap_angle(S a) noexcept {
  for (int i = 0; i < 4 && a > Phys<S>::PI; ++i) a -= Phys<S>::TWO_PI;
  for (int i = 0; i < 4 && a <= -Phys<S>::PI; ++i) a += Phys<S>::TWO_PI;
  return a;
}
/// v with its length limited to max_len. For Fixed a vector already within max_len (norm_within: no square root)
/// is returned as the test n <= max_len below would return it.
template <class S>
constexpr Vec2<S> limit(Vec2<S> v, S max_len) noexcept {
  if constexpr (is_fixed_v<S>) {
    if (norm_within(v, max_len)) return v;
  }
  const S n = norm(v);
  if (n > max_len && n > S{}) return v * (max_len / n);
  return v;
}

/// unit(0), the direction a default Body faces (a compile-time constant for Fixed; cos 0 and sin 0 are exact in
/// floating point).
template <class S>
constexpr Vec2<S> unit_at_zero() noexcept {
  if constexpr (is_fixed_v<S>) {
    constexpr Vec2<S> u = unit(S{});
    return u;
  } else {
    return {S::one(), S{}};
  }
}

template <class S>
struct Body {
  Vec2<S> pos{}, vel{}, acc{};
  S angle{};  ///< body direction, radians (players only)
  /// unit(dir_angle): formed once where the simulator sets the angle (face), so the skills and the dash that
  /// each need the body direction (about ten a cycle) do not form it again. facing() reads it only while
  /// dir_angle == angle and forms unit(angle) otherwise, so a body whose angle is assigned directly (a test, a
  /// log, an aggregate that leaves these two at their defaults) is never read stale. The defaults are angle 0's.
  Vec2<S> dir = unit_at_zero<S>();
  S dir_angle{};
  /// Sets the angle and the direction with it.
  constexpr void face(S a) noexcept {
    angle = a;
    dir = unit(a);
    dir_angle = a;
  }
};

/// The direction body b faces: unit(b.angle), from the one formed with the angle when it is current.
template <class S>
constexpr Vec2<S> facing(const Body<S>& b) noexcept {
  return b.dir_angle == b.angle ? b.dir : unit(b.angle);
}

enum class EndCause : std::uint8_t { none, out, taken };

constexpr char end_code(EndCause c) noexcept {
  switch (c) {
    case EndCause::none: return '-';
    case EndCause::out: return 'o';
    case EndCause::taken: return 't';
  }
  return '?';
}

/// The simulator's state for team T (Team: counts and region).
template <class S, class T = Team3v2>
struct World {
  using Team = T;
  Body<S> ball{};
  std::array<Body<S>, static_cast<std::size_t>(T::NUM_PLAYERS)> players{};
  std::int32_t time = 0;           ///< cycles since the start of the run
  std::int32_t episode_start = 0;  ///< cycle at which the current episode began
  std::int32_t take_time = 0;      ///< referee: consecutive taker-possession cycles
  std::int32_t episode = 1;        ///< current episode number, from 1 (the .kwy numbering)

  static constexpr bool is_keeper(int i) noexcept { return i < T::NUM_KEEPERS; }
};

}  // namespace chatrl::domains::keepaway
