// SPDX-License-Identifier: MIT
// keepaway/features.hpp: the 4 N + 2 M - 3 state variables of N v M Keepaway (13 for 3v2) in the framework's
// order (KA WorldModel::keeperStateVars; research notes 5.1) and the CMAC spec with the framework's tile widths
// (KA LinearSarsaAgent / keeperStateRangesAndResolutions; 3v2: 2,2,3,2,3,2,3,3,3,4,4,10,10; 32 tilings each).
// K1 = keeper closest to the ball; K2..KN = the others by distance from K1; T1..TM = takers by distance
// from K1; C = region centre. Distances in metres, angles in degrees in [0, 180]. Cost (3v2): 13 norms, 4 atan2.
#pragma once

#include "chatrl/domains/keepaway/spec.hpp"
#include "chatrl/domains/keepaway/state.hpp"
#include "chatrl/fixed.hpp"
#include "chatrl/tile_coding.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <utility>

namespace chatrl::domains::keepaway {

/// The state variables of team T (3v2: 13).
template <class S, class T = Team3v2>
using Features = std::array<S, T::NUM_STATE_VARS>;

/// Indices into 3v2 Features, in the framework's order (another team: Team's *_AT blocks).
enum Var : std::size_t {
  K1_C, K1_K2, K1_K3, K1_T1, K1_T2, K2_C, K3_C, T1_C, T2_C, K2_T_MIN, K3_T_MIN, K2_ANG_MIN, K3_ANG_MIN
};
static_assert(K1_K2 == Team3v2::K1_K_AT && K1_T1 == Team3v2::K1_T_AT && K2_C == Team3v2::K_C_AT &&
                  T1_C == Team3v2::T_C_AT && K2_T_MIN == Team3v2::K_T_MIN_AT && K2_ANG_MIN == Team3v2::K_ANG_MIN_AT,
              "the 3v2 names are Team3v2's blocks");

/// Who is who in the state: player indices of K1..KN (K1 nearest the ball, the others by distance from K1) and
/// T1..TM (by distance from K1).
template <class T = Team3v2>
struct Roles {
  std::array<int, static_cast<std::size_t>(T::NUM_KEEPERS)> k{};
  std::array<int, static_cast<std::size_t>(T::NUM_TAKERS)> t{};
};

/// Unsigned angle at b between rays b->a and b->x, degrees in [0, 180].
template <class S>
constexpr S angle_deg(Vec2<S> a, Vec2<S> b, Vec2<S> x) noexcept {
  const Vec2<S> u = a - b, v = x - b;
  return abs(atan2(cross(u, v), dot(u, v))) * Phys<S>::DEG_PER_RAD;
}

namespace detail {
/// Sorts ids[from..n) by key(id), stable (equal keys keep index order): the framework's sortClosestTo.
template <std::size_t N, class Key>
constexpr void sort_by(std::array<int, N>& ids, std::size_t from, Key key) noexcept {
  for (std::size_t a = from + 1; a < N; ++a) {
    const int id = ids[a];
    const auto ka = key(id);
    std::size_t b = a;
    for (; b > from && ka < key(ids[b - 1]); --b) ids[b] = ids[b - 1];
    ids[b] = id;
  }
}
}  // namespace detail

/// K1 = closest keeper to the ball (ties: lowest index); others sorted by distance from K1 (ties: index order).
template <class S, class T>
constexpr Roles<T> roles_of(const World<S, T>& w) noexcept {
  constexpr int NK = T::NUM_KEEPERS, NP = T::NUM_PLAYERS;
  Roles<T> r{};
  std::array<S, static_cast<std::size_t>(NP)> db{};
  for (std::size_t i = 0; i < static_cast<std::size_t>(NP); ++i) db[i] = norm2(w.players[i].pos - w.ball.pos);
  int k1 = 0;
  for (int i = 1; i < NK; ++i)
    if (db[static_cast<std::size_t>(i)] < db[static_cast<std::size_t>(k1)]) k1 = i;
  const Vec2<S> p1 = w.players[static_cast<std::size_t>(k1)].pos;
  r.k[0] = k1;
  int n = 1;
  for (int i = 0; i < NK; ++i)
    if (i != k1) r.k[static_cast<std::size_t>(n++)] = i;
  auto d1 = [&](int i) { return norm2(w.players[static_cast<std::size_t>(i)].pos - p1); };
  detail::sort_by(r.k, 1, d1);
  for (int j = 0; j < T::NUM_TAKERS; ++j) r.t[static_cast<std::size_t>(j)] = NK + j;
  detail::sort_by(r.t, 0, d1);
  return r;
}

/// The state variables for the roles r (keeperStateVars; 3v2: the 13 of Var).
template <class S, class T>
constexpr Features<S, T> features_of(const World<S, T>& w, const Roles<T>& r) noexcept {
  constexpr std::size_t NK = static_cast<std::size_t>(T::NUM_KEEPERS), NT = static_cast<std::size_t>(T::NUM_TAKERS);
  auto pos = [&](int i) { return w.players[static_cast<std::size_t>(i)].pos; };
  const Vec2<S> c{}, k1 = pos(r.k[0]);
  Features<S, T> f{};
  f[0] = dist(k1, c);
  for (std::size_t i = 1; i < NK; ++i) f[T::K1_K_AT + i - 1] = dist(k1, pos(r.k[i]));
  for (std::size_t j = 0; j < NT; ++j) f[T::K1_T_AT + j] = dist(k1, pos(r.t[j]));
  for (std::size_t i = 1; i < NK; ++i) f[T::K_C_AT + i - 1] = dist(pos(r.k[i]), c);
  for (std::size_t j = 0; j < NT; ++j) f[T::T_C_AT + j] = dist(pos(r.t[j]), c);
  for (std::size_t i = 1; i < NK; ++i) {
    const Vec2<S> ki = pos(r.k[i]);
    S d = dist(ki, pos(r.t[0]));
    for (std::size_t j = 1; j < NT; ++j) d = min(d, dist(ki, pos(r.t[j])));
    f[T::K_T_MIN_AT + i - 1] = d;
  }
  for (std::size_t i = 1; i < NK; ++i) {
    const Vec2<S> ki = pos(r.k[i]);
    S a = angle_deg(ki, k1, pos(r.t[0]));
    for (std::size_t j = 1; j < NT; ++j) a = min(a, angle_deg(ki, k1, pos(r.t[j])));
    f[T::K_ANG_MIN_AT + i - 1] = a;
  }
  return f;
}

template <class S, class T>
constexpr Features<S, T> features_of(const World<S, T>& w) noexcept {
  return features_of(w, roles_of(w));
}

namespace detail {
/// keeperStateRangesAndResolutions' tile widths (metres; degrees for the angles), with its C++ integer division:
/// dist(K1, K_i) and dist(K_i, C) 2 + (i - 1) / (N - 2) for i = 1..N-1; dist(K1, T_j) 3 + (j - 1) / (M - 1) for
/// j = 0..M-1 (so 3v2's T1 gets 2: -1 / 1 = -1); dist(K1, C) 2, dist(T_j, C) 3, the min distances 4, the angles 10.
template <class T>
constexpr std::array<std::int32_t, T::NUM_STATE_VARS> tile_widths() noexcept {
  constexpr int NK = T::NUM_KEEPERS, NT = T::NUM_TAKERS;
  std::array<std::int32_t, T::NUM_STATE_VARS> w{};
  std::size_t j = 0;
  w[j++] = 2;
  for (int i = 1; i < NK; ++i) w[j++] = 2 + (i - 1) / (NK - 2);
  for (int i = 0; i < NT; ++i) w[j++] = 3 + (i - 1) / (NT - 1);
  for (int i = 1; i < NK; ++i) w[j++] = 2 + (i - 1) / (NK - 2);
  for (int i = 0; i < NT; ++i) w[j++] = 3;
  for (int i = 1; i < NK; ++i) w[j++] = 4;
  for (int i = 1; i < NK; ++i) w[j++] = 10;
  return w;
}
template <class T, std::size_t... I>
constexpr std::array<Q16_16, sizeof...(I)> tile_widths_q(std::index_sequence<I...>) noexcept {
  constexpr auto w = tile_widths<T>();
  return {Q16_16::from_int(w[I])...};
}
}  // namespace detail

/// CMAC spec for the learner: the state variables x 32 tilings, the framework's widths, hashed per action table.
/// MEMORY = 2^13 weights per action: the 3v2 region holds about 5,900 distinct tiles per action (README), and
/// the hash's collisions at this load cost about 1 % of the 416 active tiles.
template <std::size_t Memory = (std::size_t{1} << 13), class T = Team3v2>
struct KeepawayCmac {
  static constexpr std::size_t NUM_INPUTS = T::NUM_STATE_VARS;
  static constexpr std::size_t NUM_TILINGS = 32;
  static constexpr std::size_t NUM_ACTIONS = T::NUM_ACTIONS;
  static constexpr std::size_t MEMORY = Memory;
  static constexpr TileLayout LAYOUT = TileLayout::per_variable;
  static constexpr std::array<Q16_16, NUM_INPUTS> WIDTHS = detail::tile_widths_q<T>(std::make_index_sequence<NUM_INPUTS>{});
  static constexpr std::array<std::uint32_t, NUM_INPUTS> WRAP_TILES{};  // no periodic variable: angles are [0, 180]
};
static_assert(
    [] {
      constexpr std::array<std::int32_t, 13> FRAMEWORK = {2, 2, 3, 2, 3, 2, 3, 3, 3, 4, 4, 10, 10};
      constexpr auto w = detail::tile_widths<Team3v2>();
      for (std::size_t i = 0; i < w.size(); ++i)
        if (w[i] != FRAMEWORK[i]) return false;
      return true;
    }(),
    "3v2: the framework's widths (LinearSarsaAgent, research notes 5.2)");

}  // namespace chatrl::domains::keepaway
