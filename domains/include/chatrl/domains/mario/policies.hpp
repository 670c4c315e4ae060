// SPDX-License-Identifier: MIT
// policies.hpp: the baseline Mario policies of the research notes' table 4.2: no-op, uniform random over
// the 12 actions, and the forward jumper ("walk right, jump whenever canJump or airborne", i.e. RIGHT+JUMP
// while feature canJump is 1, else RIGHT, so JUMP is released for one tick to re-arm each jump); the
// benchmark's ForwardJumpingAgent (SPEED pressed with JUMP) is the run variant. Each policy is a function
// of the features and an agent-side Pcg32; run_policy_episode plays one episode. No heap.
#pragma once

#include "chatrl/domains/mario/features.hpp"
#include "chatrl/domains/mario/spec.hpp"
#include "chatrl/rng.hpp"

#include <cstdint>

namespace chatrl::domains::mario {

enum class Policy : std::uint8_t { noop, random, forward_jumper, forward_jumper_run };

inline constexpr std::size_t ACTION_NONE = 0, ACTION_RIGHT = 2, ACTION_RIGHT_JUMP = 6, ACTION_RIGHT_FIRE = 8,
                             ACTION_RIGHT_JUMP_FIRE = 11;

/// The action of policy p in state f.
inline std::size_t policy_action(Policy p, const Features& f, Pcg32& rng) noexcept {
  switch (p) {
    case Policy::noop: return ACTION_NONE;
    case Policy::random: return rng.below(static_cast<std::uint32_t>(NUM_ACTIONS));
    case Policy::forward_jumper: return f[feature::CAN_JUMP] != 0 ? ACTION_RIGHT_JUMP : ACTION_RIGHT;
    case Policy::forward_jumper_run: return f[feature::CAN_JUMP] != 0 ? ACTION_RIGHT_JUMP_FIRE : ACTION_RIGHT;
  }
  return ACTION_NONE;
}

/// Result of one episode.
struct EpisodeResult {
  std::int32_t score = 0;        ///< sum of rewards (final intermediate reward + 1)
  std::int32_t ticks = 0;        ///< engine ticks, first tick = 1
  std::int32_t distance_px = 0;  ///< distancePassedPhys at the end
  std::int32_t fitness = 0;      ///< weighted fitness
  std::int32_t coins = 0, kills = 0;
  Status status = Status::running;
};

template <class S>
EpisodeResult episode_result(const Env<S>& env) noexcept {
  EpisodeResult r;
  r.score = env.score();
  r.ticks = env.engine().ticks();
  r.distance_px = env.engine().distance_px();
  r.fitness = env.engine().weighted_fitness();
  r.coins = env.engine().counters().coins;
  r.kills = env.engine().counters().kills_total;
  r.status = env.engine().status();
  return r;
}

/// Plays one episode of policy p on level; the loop is bounded by the time limit.
template <class S>
EpisodeResult run_policy_episode(Env<S>& env, const Level& level, Policy p, Pcg32& rng,
                                 Mode start_mode = Mode::fire) noexcept {
  env.reset(level, start_mode);
  for (std::int32_t t = 0; t < TIME_LIMIT_TICKS + 1 && !env.done(); ++t) env.step(policy_action(p, env.features(), rng));
  return episode_result(env);
}

}  // namespace chatrl::domains::mario
