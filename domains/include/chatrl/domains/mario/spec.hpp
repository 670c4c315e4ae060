// SPDX-License-Identifier: MIT
// spec.hpp: units, constants and the action table of the Mario domain, a re-implementation of the Mario AI
// benchmark 0.1.9 engine (Karakovskiy & Togelius 2012) as used by CHAT (Wang & Taylor 2017, section 4.1).
// One tile is 16 px, one tick one frame; positions and velocities are px and px/tick in the engine's scalar
// S: Q16.16 on the MCU path (Px), Real<float> as the reference that repeats Java's float arithmetic. Every
// constant is an integer ratio (konst), so no float code reaches the MCU. Sources: research notes mario.md
// sections 2, 3.1-3.7 (MarioAI Mario.java, LevelScene.java, Enemy.java, ParameterContainer defaults).
#pragma once

#include "chatrl/fixed.hpp"

#include <array>
#include <cstdint>

namespace chatrl::domains::mario {

/// The engine's default scalar on the MCU path: Q16.16, products rounded to nearest (like float), saturating.
using Px = Q16_16;

inline constexpr std::int32_t TILE_PX = 16;
inline constexpr std::int32_t MAX_LENGTH_TILES = 256;   // ParameterContainer -ll default; the level array size
inline constexpr std::int32_t HEIGHT_TILES = 15;        // -lh default (and minimum)
inline constexpr std::int32_t VIEW_W_PX = 320, VIEW_H_PX = 240;  // GlobalOptions.VISUAL_COMPONENT_WIDTH/HEIGHT
inline constexpr std::int32_t TIME_LIMIT_TICKS = 200 * 15;       // 200 mario-seconds x 15 ticks
inline constexpr std::int32_t START_X_PX = 32, START_Y_PX = 32;  // LevelScene: Mario's initial position
inline constexpr std::int32_t MARIO_HALF_WIDTH_PX = 4;
inline constexpr std::int32_t MARIO_HEIGHT_LARGE_PX = 24, MARIO_HEIGHT_SMALL_PX = 12;
inline constexpr std::int32_t INVULNERABLE_TICKS = 32;
inline constexpr std::int32_t JUMP_TICKS = 7;           // jumpPower 7 / gravity 1 (jT)
inline constexpr std::int32_t MAX_FIREBALLS = 2;

/// Mario modes, as MarioAI's getMode(): small 0, large 1, fire 2.
enum class Mode : std::uint8_t { small = 0, large = 1, fire = 2 };

/// Episode status, as MarioAI: running until a win or a death (gap, creature, time out).
enum class Status : std::uint8_t { running, win, dead };

/// Intermediate reward ("bonus points") values, MarioEnvironment.IntermediateRewardsSystemOfValues.
namespace reward {
inline constexpr std::int32_t COIN = 16, STOMP = 10, MUSHROOM = 58, FLOWER = 64, HIDDEN_BLOCK = 24;
inline constexpr std::int32_t HURT = -42, WIN = 1024, DEATH = -512, START = -1;
}  // namespace reward

/// Key bits of the engine (MarioAI key indices LEFT 0, RIGHT 1, DOWN 2, JUMP 3, SPEED 4, UP 5).
namespace key {
inline constexpr std::uint8_t LEFT = 1U << 0, RIGHT = 1U << 1, DOWN = 1U << 2, JUMP = 1U << 3, SPEED = 1U << 4;
}  // namespace key

/// The 12 actions of CHAT section 4.1 in the CS229 MarioAction order: {none, left, right} x {jump, -} x
/// {speed/fire, -}. Index = action id.
inline constexpr std::size_t NUM_ACTIONS = 12;
inline constexpr std::array<std::uint8_t, NUM_ACTIONS> ACTION_KEYS = {
    0,                                // 0 DO_NOTHING
    key::LEFT,                        // 1 LEFT
    key::RIGHT,                       // 2 RIGHT
    key::JUMP,                        // 3 JUMP
    key::SPEED,                       // 4 FIRE
    key::LEFT | key::JUMP,            // 5 LEFT_JUMP
    key::RIGHT | key::JUMP,           // 6 RIGHT_JUMP
    key::LEFT | key::SPEED,           // 7 LEFT_FIRE
    key::RIGHT | key::SPEED,          // 8 RIGHT_FIRE
    key::JUMP | key::SPEED,           // 9 JUMP_FIRE
    key::LEFT | key::JUMP | key::SPEED,   // 10 LEFT_JUMP_FIRE
    key::RIGHT | key::JUMP | key::SPEED,  // 11 RIGHT_JUMP_FIRE
};
/// Keys of an action id; an id out of range is no keys (hot paths are total).
constexpr std::uint8_t action_keys(std::size_t action) noexcept {
  return action < NUM_ACTIONS ? ACTION_KEYS[action] : std::uint8_t{0};
}

/// A constant num/den in S, rounded to nearest for Fixed (the research notes' Q16 table: 0.85 = 55706).
template <class S>
constexpr S konst(std::int64_t num, std::int64_t den) noexcept {
  if constexpr (is_fixed_v<S>) {
    return S::from_wide_raw(detail::div_round<round_nearest>(num * S::ONE_RAW, den));
  } else {
    return S::from_ratio(num, den);
  }
}

/// Java's (int) cast of v: truncation toward zero.
template <class S>
inline std::int32_t trunc_int(S v) noexcept {
  if constexpr (is_fixed_v<S>) {
    const std::int64_t r = v.raw();
    return static_cast<std::int32_t>(r >= 0 ? (r >> S::FRAC_BITS) : -((-r) >> S::FRAC_BITS));
  } else {
    return v < S{} ? -((-v).to_int()) : v.to_int();
  }
}

/// Java's (int)(v / 16): the tile of a px coordinate, truncated toward zero (so -5 px is tile 0, as in Java).
template <class S>
inline std::int32_t tile_of(S v) noexcept {
  if constexpr (is_fixed_v<S>) {
    const std::int64_t r = v.raw();
    return static_cast<std::int32_t>(r >= 0 ? (r >> (S::FRAC_BITS + 4)) : -((-r) >> (S::FRAC_BITS + 4)));
  } else {
    return trunc_int(v * S::from_ratio(1, 16));  // exact: 1/16 is a power of two
  }
}

}  // namespace chatrl::domains::mario
