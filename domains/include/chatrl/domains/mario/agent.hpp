// SPDX-License-Identifier: MIT
// agent.hpp: the Mario learner of CHAT section 5 as a chatrl::Agent spec: one-step Q-learning, alpha = 1/(10 x 32),
// epsilon = 0.1, gamma = 0.9, Q0 = 0, one decision per engine tick, reward = change of the intermediate reward.
// The learner and the model read two views of one state (Observation): the 27-feature state id (< 9.06e8),
// hashed into a table of Memory entries per action (StateCoder: one active "tile", so the linear learner is
// exactly a hashed Q-table), and the 27 features as Q16.16 integers for a confidence model (model_input).
// Learning is the environment (Episode) plus the agent: chatrl::run_episode. RAM: the Q-table, 12 x Memory x 4 B
// (RAM_BYTES; Memory = 2^14: 768 KiB; 2^12: 192 KiB), plus the learner's trace index of 12 x Memory x 2 B (unused on
// this one-step path, kept by sarsa.hpp's layout); no heap.
#pragma once

#include "chatrl/agent.hpp"
#include "chatrl/domains/mario/features.hpp"
#include "chatrl/domains/mario/level.hpp"
#include "chatrl/domains/mario/policies.hpp"
#include "chatrl/domains/mario/spec.hpp"
#include "chatrl/episode.hpp"
#include "chatrl/fixed.hpp"
#include "chatrl/rng.hpp"
#include "chatrl/sarsa.hpp"
#include "chatrl/tile_coding.hpp"

#include <array>
#include <cstddef>
#include <cstdint>

namespace chatrl::domains::mario {

using chatrl::TieBreak;

/// Index of state id s in a table of `memory` entries: a 32-bit mix (murmur3's finaliser), then modulo.
constexpr std::uint32_t hash_state(std::uint32_t s, std::uint32_t memory) noexcept {
  return chatrl::detail::fmix32(s) % memory;
}

/// One state as the agent sees it: the id for the table, the features for a model.
struct Observation {
  std::uint32_t state = 0;
  const Features* features = nullptr;
};

/// The 27 features as Q16.16 integers: what a Mario confidence model reads (found by ADL from chatrl::Agent).
inline std::array<Q16_16, NUM_FEATURES> model_input(const Observation& o) noexcept {
  std::array<Q16_16, NUM_FEATURES> x{};
  if (o.features != nullptr)
    for (std::size_t i = 0; i < NUM_FEATURES; ++i) x[i] = Q16_16::from_int((*o.features)[i]);
  return x;
}

/// The table "coder": one active entry, the hashed state id.
template <std::size_t Memory>
struct StateCoder {
  static_assert(Memory >= 1 && Memory <= (std::size_t{1} << 24), "Memory entries per action in [1, 2^24]");
  static constexpr std::size_t NUM_ACTIVE = 1;
  static constexpr std::size_t MEMORY = Memory;
  using Tiles = std::array<std::uint32_t, 1>;
  static constexpr void active_tiles(std::uint32_t state, Tiles& out) noexcept {
    out[0] = hash_state(state, static_cast<std::uint32_t>(Memory));
  }
  static constexpr void active_tiles(const Observation& o, Tiles& out) noexcept { active_tiles(o.state, out); }
};

template <class W, std::size_t Memory>
struct AgentSpec {
  using Weight = W;
  using Coder = StateCoder<Memory>;
  static constexpr std::size_t NUM_ACTIONS = mario::NUM_ACTIONS;
  static constexpr LearnerKind LEARNER = LearnerKind::q_learning;
  static constexpr std::size_t TRACE_CAPACITY = 1;
};

/// The Mario agent with selector Sel (epsilon-greedy: no prior; PprSelector<Model>: CHAT).
template <class W, std::size_t Memory, class Sel = EpsilonGreedy<unit_t<W>>>
using Agent = chatrl::Agent<AgentSpec<W, Memory>, Sel>;

/// The Q-table's bytes (the learner's trace index and scratch come on top: sizeof(Agent)).
template <class W, std::size_t Memory>
inline constexpr std::size_t RAM_BYTES = NUM_ACTIONS * Memory * sizeof(W);

/// CHAT section 5: alpha = 1 / (10 x 32), gamma = 0.9, lambda = 0 (one-step).
template <class W>
constexpr LearnerParams<unit_t<W>> default_params() noexcept {
  using Unit = unit_t<W>;
  return {Unit::from_ratio(1, 320), Unit::from_ratio(9, 10), Unit{}, Unit::from_ratio(1, 100)};
}
/// CHAT section 5's exploration: epsilon = 0.1, ties at random (TieBreak::lowest: the research notes'
/// section 4.3 reference learner).
template <class W>
constexpr EpsilonGreedy<unit_t<W>> default_selector(TieBreak ties = TieBreak::random) noexcept {
  return EpsilonGreedy<unit_t<W>>(unit_t<W>::from_ratio(1, 10), ties);
}

/// The engine as chatrl::run_episode's environment: one decision per tick, the tick's reward.
template <class S>
class Episode {
 public:
  constexpr explicit Episode(Env<S>& env) noexcept : env_(&env) {}
  Observation observation() const noexcept { return {env_->state(), &env_->features()}; }
  Transition<std::int32_t> transition(std::size_t action) noexcept {
    const std::int32_t r = env_->step(action);
    return {r, env_->done()};
  }

 private:
  Env<S>* env_;
};

/// Plays and learns one episode on level from its start; bounded by the time limit.
template <class S, class A>
EpisodeResult run_episode(Env<S>& env, const Level& level, A& agent, Mode start_mode = Mode::fire) noexcept {
  env.reset(level, start_mode);
  Episode<S> episode(env);
  chatrl::run_episode(episode, agent, static_cast<std::uint32_t>(TIME_LIMIT_TICKS + 1));
  return episode_result(env);
}

/// One episode of the greedy policy on Q (ties to the lowest action), learning nothing (Figure 2's "without prior").
template <class S, class A>
EpisodeResult run_greedy_episode(Env<S>& env, const Level& level, const A& agent, Mode start_mode = Mode::fire) noexcept {
  env.reset(level, start_mode);
  for (std::int32_t t = 0; t < TIME_LIMIT_TICKS + 1 && !env.done(); ++t) env.step(agent.greedy_action(env.state()));
  return episode_result(env);
}

/// The fixed-point agent of the MCU demo: Q16.16 Q values, 2^12 entries per action (192 KiB).
using FixedAgent = Agent<Q16_16, std::size_t{1} << 12>;

}  // namespace chatrl::domains::mario
