// SPDX-License-Identifier: MIT
// mario/demonstrators.hpp: the scripted demonstrator standing in for the paper's human Mario player (CHAT
// section 5.1: 20 episodes averaging 1,876 points). It reads only the 27 features the learner sees, plus one
// bit of memory (whether it let go of JUMP last tick, since a jump re-arms only on release): run right; jump
// at a wall or pipe ahead, a gap ahead, an enemy to the right, or when stuck; keep JUMP held in the air for
// full height; in fire mode tap SPEED (fire) when an enemy is in the mid ring to the right. Like a person,
// it slips: with probability SLIP_PER_MILLE / 1000 per tick it keeps its previous keys instead (a late
// reaction), drawn from its own Pcg32 stream. No heap; 24 bytes of state.
#pragma once

#include "chatrl/domains/mario/features.hpp"
#include "chatrl/domains/mario/policies.hpp"
#include "chatrl/domains/mario/spec.hpp"
#include "chatrl/rng.hpp"

#include <cstddef>
#include <cstdint>

namespace chatrl::domains::mario {

inline constexpr std::size_t ACTION_RIGHT_JUMP_SPEED = 11, ACTION_RIGHT_SPEED = 8;

inline constexpr std::uint64_t PLAYER_STREAM = 0x706c61796572ULL;  // "player"

class ScriptedPlayer {
 public:
  static constexpr std::uint32_t SLIP_PER_MILLE = 30;

  explicit constexpr ScriptedPlayer(std::uint64_t seed = 0) noexcept : rng_(seed, PLAYER_STREAM) {}

  /// The action for features f; call once per tick.
  constexpr std::size_t act(const Features& f) noexcept {
    if (rng_.below(1000) < SLIP_PER_MILLE) return last_;
    last_ = decide(f);
    return last_;
  }
  constexpr void reset() noexcept {
    fired_last_ = false;
    last_ = ACTION_RIGHT_SPEED;
  }

 private:
  constexpr std::size_t decide(const Features& f) noexcept {
    constexpr std::size_t RIGHT = 1, UP_RIGHT = 4, DOWN_RIGHT = 5;  // CS229 direction codes
    const bool enemy_close = f[feature::ENEMY_NEAR + RIGHT] || f[feature::ENEMY_NEAR + UP_RIGHT] ||
                             f[feature::ENEMY_NEAR + DOWN_RIGHT] || f[feature::ENEMY_MID + RIGHT];
    const bool wall = f[feature::OBSTACLE + 1] || f[feature::OBSTACLE + 2];
    const bool gap = f[feature::OBSTACLE + 0] == 0;
    const bool need_jump = wall || gap || enemy_close || f[feature::STUCK];
    std::size_t action = ACTION_RIGHT_SPEED;
    if (f[feature::ON_GROUND] == 0) {
      action = ACTION_RIGHT_JUMP_SPEED;  // airborne: hold JUMP for the full arc
    } else if (need_jump) {
      action = f[feature::CAN_JUMP] ? ACTION_RIGHT_JUMP_SPEED : ACTION_RIGHT_SPEED;  // release to re-arm
    }
    const bool fire_mode = f[feature::MODE] == 2;
    if (fire_mode && f[feature::ENEMY_MID + RIGHT] && fired_last_) {
      action = action == ACTION_RIGHT_JUMP_SPEED ? ACTION_RIGHT_JUMP : ACTION_RIGHT;  // release SPEED to re-fire
    }
    fired_last_ = action == ACTION_RIGHT_JUMP_SPEED || action == ACTION_RIGHT_SPEED;
    return action;
  }

  Pcg32 rng_;
  std::size_t last_ = ACTION_RIGHT_SPEED;
  bool fired_last_ = false;
};

/// Plays one episode with the scripted player.
template <class S>
EpisodeResult run_scripted_episode(Env<S>& env, const Level& level, ScriptedPlayer& player,
                                   Mode start_mode = Mode::fire) noexcept {
  env.reset(level, start_mode);
  player.reset();
  for (std::int32_t t = 0; t < TIME_LIMIT_TICKS + 1 && !env.done(); ++t) env.step(player.act(env.features()));
  return episode_result(env);
}

}  // namespace chatrl::domains::mario
