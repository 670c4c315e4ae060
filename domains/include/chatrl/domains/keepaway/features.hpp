// SPDX-License-Identifier: MIT
// keepaway/features.hpp: the 13 state variables of 3v2 Keepaway in the framework's order (KA
// WorldModel::keeperStateVars; research notes 5.1) and the CMAC spec with the framework's tile widths
// (KA LinearSarsaAgent / keeperStateRangesAndResolutions: 2,2,3,2,3,2,3,3,3,4,4,10,10; 32 tilings each).
// K1 = keeper closest to the ball; K2, K3 = the others by distance from K1; T1, T2 = takers by distance
// from K1; C = region centre. Distances in metres, angles in degrees in [0, 180]. Cost: 13 norms, 4 atan2.
#pragma once

#include "chatrl/domains/keepaway/spec.hpp"
#include "chatrl/domains/keepaway/state.hpp"
#include "chatrl/fixed.hpp"
#include "chatrl/tile_coding.hpp"

#include <array>
#include <cstddef>
#include <cstdint>

namespace chatrl::domains::keepaway {

template <class S>
using Features = std::array<S, NUM_STATE_VARS>;

/// Indices into Features, in the framework's order.
enum Var : std::size_t {
  K1_C, K1_K2, K1_K3, K1_T1, K1_T2, K2_C, K3_C, T1_C, T2_C, K2_T_MIN, K3_T_MIN, K2_ANG_MIN, K3_ANG_MIN
};

/// Who is who in the state: player indices (0..4) of K1, K2, K3 and T1, T2.
struct Roles {
  std::array<int, NUM_KEEPERS> k{};
  std::array<int, NUM_TAKERS> t{};
};

/// Unsigned angle at b between rays b->a and b->x, degrees in [0, 180].
template <class S>
constexpr S angle_deg(Vec2<S> a, Vec2<S> b, Vec2<S> x) noexcept {
  const Vec2<S> u = a - b, v = x - b;
  return abs(atan2(cross(u, v), dot(u, v))) * Phys<S>::DEG_PER_RAD;
}

/// K1 = closest keeper to the ball (ties: lowest index); others sorted by distance from K1.
template <class S>
constexpr Roles roles_of(const World<S>& w) noexcept {
  Roles r{};
  std::array<S, NUM_PLAYERS> db{};
  for (std::size_t i = 0; i < NUM_PLAYERS; ++i) db[i] = norm2(w.players[i].pos - w.ball.pos);
  int k1 = 0;
  for (int i = 1; i < NUM_KEEPERS; ++i)
    if (db[static_cast<std::size_t>(i)] < db[static_cast<std::size_t>(k1)]) k1 = i;
  const Vec2<S> p1 = w.players[static_cast<std::size_t>(k1)].pos;
  r.k[0] = k1;
  int n = 1;
  for (int i = 0; i < NUM_KEEPERS; ++i)
    if (i != k1) r.k[static_cast<std::size_t>(n++)] = i;
  auto d1 = [&](int i) { return norm2(w.players[static_cast<std::size_t>(i)].pos - p1); };
  if (d1(r.k[2]) < d1(r.k[1])) {
    const int t = r.k[1];
    r.k[1] = r.k[2];
    r.k[2] = t;
  }
  r.t = {NUM_KEEPERS, NUM_KEEPERS + 1};
  if (d1(r.t[1]) < d1(r.t[0])) r.t = {NUM_KEEPERS + 1, NUM_KEEPERS};
  return r;
}

/// The 13 state variables for the roles r.
template <class S>
constexpr Features<S> features_of(const World<S>& w, const Roles& r) noexcept {
  auto pos = [&](int i) { return w.players[static_cast<std::size_t>(i)].pos; };
  const Vec2<S> c{}, k1 = pos(r.k[0]), k2 = pos(r.k[1]), k3 = pos(r.k[2]), t1 = pos(r.t[0]), t2 = pos(r.t[1]);
  Features<S> f{};
  f[K1_C] = dist(k1, c);
  f[K1_K2] = dist(k1, k2);
  f[K1_K3] = dist(k1, k3);
  f[K1_T1] = dist(k1, t1);
  f[K1_T2] = dist(k1, t2);
  f[K2_C] = dist(k2, c);
  f[K3_C] = dist(k3, c);
  f[T1_C] = dist(t1, c);
  f[T2_C] = dist(t2, c);
  f[K2_T_MIN] = min(dist(k2, t1), dist(k2, t2));
  f[K3_T_MIN] = min(dist(k3, t1), dist(k3, t2));
  f[K2_ANG_MIN] = min(angle_deg(k2, k1, t1), angle_deg(k2, k1, t2));
  f[K3_ANG_MIN] = min(angle_deg(k3, k1, t1), angle_deg(k3, k1, t2));
  return f;
}

template <class S>
constexpr Features<S> features_of(const World<S>& w) noexcept {
  return features_of(w, roles_of(w));
}

/// CMAC spec for the learner: 13 variables x 32 tilings, the framework's widths, hashed per action table.
/// MEMORY = 2^13 weights per action: the region holds about 5,900 distinct tiles per action (README), and
/// the hash's collisions at this load cost about 1 % of the 416 active tiles.
template <std::size_t Memory = (std::size_t{1} << 13)>
struct KeepawayCmac {
  static constexpr std::size_t NUM_INPUTS = NUM_STATE_VARS;
  static constexpr std::size_t NUM_TILINGS = 32;
  static constexpr std::size_t NUM_ACTIONS = keepaway::NUM_ACTIONS;
  static constexpr std::size_t MEMORY = Memory;
  static constexpr TileLayout LAYOUT = TileLayout::per_variable;
  static constexpr std::array<Q16_16, NUM_INPUTS> WIDTHS = {
      Q16_16::from_int(2), Q16_16::from_int(2), Q16_16::from_int(3),  Q16_16::from_int(2),  Q16_16::from_int(3),
      Q16_16::from_int(2), Q16_16::from_int(3), Q16_16::from_int(3),  Q16_16::from_int(3),  Q16_16::from_int(4),
      Q16_16::from_int(4), Q16_16::from_int(10), Q16_16::from_int(10)};
  static constexpr std::array<std::uint32_t, NUM_INPUTS> WRAP_TILES{};  // no periodic variable: angles are [0, 180]
};

}  // namespace chatrl::domains::keepaway
