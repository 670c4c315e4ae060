// SPDX-License-Identifier: MIT
// spec.hpp: the Mountain Car agent of Sutton & Barto's Figure 10.1/10.2 as a chatrl::Agent spec:
// semi-gradient SARSA over 8 tilings of 8x8 tiles (tiles3 offsets) spanning [-1.2, 0.5] x [-0.07, 0.07], hashed
// into 4096 weights per action, alpha = 0.5/8, epsilon = 0 (zero weights are optimistic against a reward of -1),
// gamma = 1. Agent<W> is the whole agent for weight type W (Fixed on the MCU path, Real<double> as reference);
// chatrl::run_episode(car, agent, MAX_EPISODE_STEPS) plays and learns one episode.
// RAM (Q16.16): 3 x 4096 x 4 B weights + traces.
#pragma once

#include "chatrl/agent.hpp"
#include "chatrl/domains/mountain_car/mountain_car.hpp"
#include "chatrl/fixed.hpp"
#include "chatrl/sarsa.hpp"
#include "chatrl/tile_coding.hpp"

#include <array>
#include <cstddef>
#include <cstdint>

namespace chatrl::domains::mountain_car {

/// 8 tilings of 8x8: one tile spans an eighth of each range (Sutton & Barto's scale 8 / (0.5 + 1.2)).
struct CmacSpec {
  static constexpr std::size_t NUM_INPUTS = NUM_FEATURES;
  static constexpr std::size_t NUM_TILINGS = 8;
  static constexpr std::size_t MEMORY = 4096;
  static constexpr TileLayout LAYOUT = TileLayout::joint;
  static constexpr std::array<Q16_16, NUM_INPUTS> WIDTHS = {Q16_16::from_ratio(17, 80), Q16_16::from_ratio(14, 800)};
  static constexpr std::array<std::uint32_t, NUM_INPUTS> WRAP_TILES = {0, 0};
};

inline constexpr std::uint32_t MAX_EPISODE_STEPS = 10000;

/// The agent's spec: SARSA(lambda) on the CMAC, weights (and Q values) in W.
template <class W>
struct AgentSpec {
  using Weight = W;
  using Coder = TileCoder<CmacSpec>;
  static constexpr std::size_t NUM_ACTIONS = mountain_car::NUM_ACTIONS;
  static constexpr LearnerKind LEARNER = LearnerKind::sarsa;
  static constexpr std::size_t TRACE_CAPACITY = 512;
};

template <class W>
using Agent = chatrl::Agent<AgentSpec<W>>;

/// Sutton & Barto's settings; lambda = 0 is one-step SARSA (their Figure 10.2).
template <class W>
constexpr LearnerParams<unit_t<W>> default_params() noexcept {
  using Unit = unit_t<W>;
  return {Unit::from_ratio(1, 2), Unit::one(), Unit{}, Unit::from_ratio(1, 100)};
}

/// Sutton & Barto's agent on the caller's generator (epsilon 0 unless given).
template <class W>
inline Agent<W> make_agent(Pcg32& random, LearnerParams<unit_t<W>> p = default_params<W>(),
                             unit_t<W> epsilon = unit_t<W>{}) noexcept {
  return Agent<W>(p, EpsilonGreedy<unit_t<W>>(epsilon), random);
}

/// The fixed-point agent of the MCU demos: Q16.16 weights (the car's state is Q8.24).
using FixedAgent = Agent<Q16_16>;
using FixedState = Fixed<std::int32_t, 24>;

}  // namespace chatrl::domains::mountain_car
