// SPDX-License-Identifier: MIT
// agent.hpp: the Mountain Car learner of Sutton & Barto's Figure 10.1/10.2: semi-gradient SARSA over 8
// tilings of 8x8 tiles (tiles3 offsets) spanning [-1.2, 0.5] x [-0.07, 0.07], hashed into 4096 weights per
// action, alpha = 0.5/8, epsilon = 0 (zero weights are optimistic against a reward of -1), gamma = 1.
// Agent<S, W> is the whole agent for state scalar S and weight type W (Fixed on the MCU path, Real<double>
// as reference); run_episode plays and learns one episode. RAM (fixed): 3 x 4096 x 4 B weights + traces.
#pragma once

#include "chatrl/domains/mountain_car/mountain_car.hpp"
#include "chatrl/fixed.hpp"
#include "chatrl/ppr.hpp"
#include "chatrl/rng.hpp"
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

inline constexpr std::size_t TRACE_CAPACITY = 512;
inline constexpr std::uint32_t MAX_EPISODE_STEPS = 10000;

template <class S, class W>
struct Agent {
  using Coder = TileCoder<CmacSpec>;
  using Learner = LinearLearner<W, NUM_ACTIONS, CmacSpec::MEMORY, Coder::NUM_ACTIVE, TRACE_CAPACITY>;
  using Unit = typename Learner::Unit;

  /// Sutton & Barto's settings; lambda = 0 is one-step SARSA (their Figure 10.2).
  static constexpr LearnerParams<Unit> default_params() noexcept {
    return {Unit::from_ratio(1, 2), Unit::one(), Unit{}, Unit::from_ratio(1, 100)};
  }

  explicit Agent(LearnerParams<Unit> p = default_params(), Unit epsilon = Unit{}) noexcept
      : learner(p), epsilon_(epsilon) {}

  /// Plays one episode from the car's current state, learning online; returns its length in steps
  /// (at most max_steps; an episode cut there gets no terminal update).
  std::uint32_t run_episode(MountainCar<S>& car, Pcg32& rng, std::uint32_t max_steps = MAX_EPISODE_STEPS) noexcept {
    typename Coder::Tiles tiles{};
    typename Learner::Values q{};
    Coder::active_tiles(car.observation(), tiles);
    std::size_t action = choose(tiles, q, rng);
    learner.start(tiles, action, q);
    const W reward = W::from_int(-1);
    while (car.steps() < max_steps) {
      if (car.step(action)) {
        learner.end(reward);
        break;
      }
      Coder::active_tiles(car.observation(), tiles);
      action = choose(tiles, q, rng);
      learner.step(reward, Unit::one(), tiles, action, q);
    }
    return car.steps();
  }

  Learner learner;

 private:
  std::size_t choose(const typename Coder::Tiles& tiles, typename Learner::Values& q, Pcg32& rng) noexcept {
    learner.values(tiles, q);
    bool explored = false;
    return epsilon_greedy(q, epsilon_, rng, explored);
  }
  Unit epsilon_;
};

/// The fixed-point agent of the MCU demos: Q8.24 state, Q16.16 weights.
using FixedAgent = Agent<Fixed<std::int32_t, 24>, Q16_16>;

}  // namespace chatrl::domains::mountain_car
