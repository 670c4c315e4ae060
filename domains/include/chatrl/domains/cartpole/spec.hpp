// SPDX-License-Identifier: MIT
// cartpole/spec.hpp: the Cartpole learner as a chatrl::Agent spec: SARSA(lambda) over one joint CMAC on
// (x, x_dot, theta, theta_dot), 16 tilings of tiles 0.8 m x 1.0 m/s x 0.07 rad x 0.7 rad/s (6 tiles across the
// track, 6 across the 24 degrees the pole may lean), hashed into 4096 weights per action; alpha 0.5 (over the 16
// active tiles), lambda 0.8, gamma 0.99, epsilon 0.05. Tuned on seeds 101-110 (domains/cartpole/README.md):
// zero weights are pessimistic against +1 per step, so an epsilon below 0.05 lets some trials lock onto the first
// action they valued; lambda 0.8 steadies the last episodes. Agent<W> is the whole agent for weight type W (Q16.16
// on the MCU path, Real<double> as reference); chatrl::run_episode(env, agent, MAX_EPISODE_STEPS) learns one
// episode. RAM (Q16.16): 32 KiB weights + 20 KiB traces (512 entries and a slot per key) + 0.6 KiB (tiles, dedup).
#pragma once

#include "chatrl/agent.hpp"
#include "chatrl/domains/cartpole/cartpole.hpp"
#include "chatrl/fixed.hpp"
#include "chatrl/rng.hpp"
#include "chatrl/sarsa.hpp"
#include "chatrl/tile_coding.hpp"

#include <array>
#include <cstddef>
#include <cstdint>

namespace chatrl::domains::cartpole {

/// One joint tiling group over the 4 state variables (tiles3 offsets); widths in the variables' units.
struct CmacSpec {
  static constexpr std::size_t NUM_INPUTS = NUM_FEATURES;
  static constexpr std::size_t NUM_TILINGS = 16;
  static constexpr std::size_t MEMORY = 4096;  // weights per action: 16 tilings x ~ 1,000 tiles visited, hashed
  static constexpr TileLayout LAYOUT = TileLayout::joint;
  static constexpr std::array<Q16_16, NUM_INPUTS> WIDTHS = {Q16_16::from_ratio(8, 10), Q16_16::from_int(1),
                                                            Q16_16::from_ratio(7, 100), Q16_16::from_ratio(7, 10)};
  static constexpr std::array<std::uint32_t, NUM_INPUTS> WRAP_TILES = {0, 0, 0, 0};  // nothing is periodic
};

/// The agent's spec: SARSA(lambda) on the CMAC, weights (and Q values) in W.
template <class W>
struct AgentSpec {
  using Weight = W;
  using Coder = TileCoder<CmacSpec>;
  static constexpr std::size_t NUM_ACTIONS = cartpole::NUM_ACTIONS;
  static constexpr LearnerKind LEARNER = LearnerKind::sarsa;
  /// gamma * lambda = 0.79 a step drops a trace below 0.01 after 20 steps: at most 20 x 16 = 320 live traces.
  static constexpr std::size_t TRACE_CAPACITY = 512;
};

template <class W>
using Agent = chatrl::Agent<AgentSpec<W>>;

/// alpha 0.5 (divided by the 16 active tiles), gamma 0.99, lambda 0.8, traces dropped below 0.01.
template <class W>
constexpr LearnerParams<unit_t<W>> default_params() noexcept {
  using Unit = unit_t<W>;
  return {Unit::from_ratio(1, 2), Unit::from_ratio(99, 100), Unit::from_ratio(8, 10), Unit::from_ratio(1, 100)};
}

/// Exploration rate of the no-prior learner.
template <class W>
constexpr unit_t<W> default_epsilon() noexcept {
  return unit_t<W>::from_ratio(5, 100);
}

/// The no-prior learner on the caller's generator (which may drive the cart's resets too).
template <class W>
inline Agent<W> make_agent(Pcg32& random, LearnerParams<unit_t<W>> p = default_params<W>(),
                             unit_t<W> epsilon = default_epsilon<W>()) noexcept {
  return Agent<W>(p, EpsilonGreedy<unit_t<W>>(epsilon), random);
}

/// The fixed-point agent of the MCU path: Q16.16 weights (the cart's state is Q8.24, State).
using FixedAgent = Agent<Q16_16>;

}  // namespace chatrl::domains::cartpole
