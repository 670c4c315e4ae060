// SPDX-License-Identifier: MIT
// episode.hpp: one learning episode of an Agent (agent.hpp) on an environment. An environment is any type with
//   Obs observation() const;                       // what the agent's coder (and model) read
//   Transition<R> transition(std::size_t action);  // one decision's outcome
// where R is an integer (converted exactly with Weight::from_int) or a chatrl scalar (converted with
// convert<Weight>). A terminal transition gets the terminal update; an episode cut at max_decisions gets none
// (Agent::truncate). The caller resets the environment first. No heap; the loop is bounded by max_decisions.
#pragma once

#include "chatrl/fixed.hpp"

#include <cstddef>
#include <cstdint>
#include <type_traits>

namespace chatrl {

template <class R>
struct Transition {
  R reward{};                  ///< reward summed over the decision's primitive steps
  bool terminal = false;       ///< the episode ended in a terminal state (value 0)
  std::uint32_t duration = 1;  ///< primitive steps the decision lasted (SMDP tau)
};

struct EpisodeOutcome {
  std::uint32_t decisions = 0;  ///< transitions taken
  bool terminal = false;        ///< false: cut at max_decisions
};

/// A reward of any supported type in the agent's Weight format.
template <class W, class R>
constexpr W reward_as(R r) noexcept {
  if constexpr (std::is_integral_v<R>) {
    return W::from_int(static_cast<std::int64_t>(r));
  } else {
    return convert<W>(r);
  }
}

/// Plays and learns one episode from the environment's current state.
template <class Env, class Agent>
constexpr EpisodeOutcome run_episode(Env& env, Agent& agent, std::uint32_t max_decisions) noexcept {
  using W = typename Agent::Weight;
  EpisodeOutcome out{};
  std::size_t action = agent.start(env.observation());
  while (out.decisions < max_decisions) {
    const auto t = env.transition(action);
    ++out.decisions;
    if (t.terminal) {
      agent.end(reward_as<W>(t.reward));
      out.terminal = true;
      return out;
    }
    action = agent.step(reward_as<W>(t.reward), t.duration, env.observation());
  }
  agent.truncate();
  return out;
}

/// Plays one episode greedily (Agent::act), learning nothing; returns what run_episode would. With the agent's
/// random tie rule act() draws from the agent's generator on a tie (use TieBreak::lowest for a draw-free episode).
template <class Env, class Agent>
constexpr EpisodeOutcome run_greedy_episode(Env& env, Agent& agent, std::uint32_t max_decisions) noexcept {
  EpisodeOutcome out{};
  while (out.decisions < max_decisions) {
    const auto t = env.transition(agent.act(env.observation()));
    ++out.decisions;
    if (t.terminal) {
      out.terminal = true;
      return out;
    }
  }
  return out;
}

}  // namespace chatrl
