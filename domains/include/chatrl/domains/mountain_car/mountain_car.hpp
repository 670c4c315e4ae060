// SPDX-License-Identifier: MIT
// mountain_car.hpp: the Mountain Car task (Sutton & Barto, Reinforcement Learning, 2nd ed., Example 10.1):
//   v <- clip(v + 0.001 A - 0.0025 cos(3 x), -0.07, 0.07),  x <- clip(x + v, -1.2, 0.5),  A in {-1, 0, +1};
// v is zeroed at the left wall, the episode ends when x reaches 0.5, and the reward is -1 per step. Starts
// at x ~ U[-0.6, -0.4), v = 0. Scalar-generic: Fixed<int32_t, 24> on the MCU path (resolution 6e-8 against
// the 1e-3 thrust), Real<double> as the reference. State: 2 scalars; cost per step: one cosine.
#pragma once

#include "chatrl/episode.hpp"
#include "chatrl/fixed.hpp"
#include "chatrl/fixed_math.hpp"
#include "chatrl/rng.hpp"

#include <array>
#include <cstddef>
#include <cstdint>

namespace chatrl::domains::mountain_car {

inline constexpr std::size_t NUM_ACTIONS = 3;    // reverse, coast, forward
inline constexpr std::size_t NUM_FEATURES = 2;   // position, velocity

/// Sutton & Barto's constants, as exact ratios so no float reaches the MCU.
template <class S>
struct Constants {
  static constexpr S MIN_POSITION = S::from_ratio(-12, 10);
  static constexpr S MAX_POSITION = S::from_ratio(5, 10);
  static constexpr S MAX_SPEED = S::from_ratio(7, 100);
  static constexpr S THRUST = S::from_ratio(1, 1000);
  static constexpr S GRAVITY = S::from_ratio(25, 10000);
  static constexpr S START_LOW = S::from_ratio(-6, 10);
  static constexpr S START_HIGH = S::from_ratio(-4, 10);
};

template <class S>
class MountainCar {
 public:
  using Scalar = S;
  using Observation = std::array<S, NUM_FEATURES>;
  using C = Constants<S>;

  constexpr void reset(Pcg32& rng) noexcept {
    position_ = rng.uniform<S>(C::START_LOW, C::START_HIGH);
    velocity_ = S{};
    steps_ = 0;
  }
  /// Places the car (tests and reproducible starts).
  constexpr void place(S position, S velocity) noexcept {
    position_ = position;
    velocity_ = velocity;
    steps_ = 0;
  }

  /// Applies action 0 (reverse), 1 (coast) or 2 (forward; larger values clamp to 2). Returns true at the goal.
  constexpr bool step(std::size_t action) noexcept {
    const std::int32_t thrust = static_cast<std::int32_t>(action < NUM_ACTIONS ? action : NUM_ACTIONS - 1) - 1;
    velocity_ += C::THRUST * thrust - C::GRAVITY * cos(position_ * 3);
    velocity_ = clamp(velocity_, -C::MAX_SPEED, C::MAX_SPEED);
    position_ += velocity_;
    if (position_ < C::MIN_POSITION) {
      position_ = C::MIN_POSITION;
      velocity_ = S{};
    }
    if (position_ > C::MAX_POSITION) position_ = C::MAX_POSITION;
    ++steps_;
    return done();
  }

  /// One step as chatrl::run_episode reads it: reward -1, terminal at the goal.
  constexpr Transition<std::int32_t> transition(std::size_t action) noexcept { return {-1, step(action)}; }

  constexpr bool done() const noexcept { return !(position_ < C::MAX_POSITION); }
  constexpr Observation observation() const noexcept { return {position_, velocity_}; }
  constexpr S position() const noexcept { return position_; }
  constexpr S velocity() const noexcept { return velocity_; }
  constexpr std::uint32_t steps() const noexcept { return steps_; }

 private:
  static constexpr S clamp(S v, S lo, S hi) noexcept { return v < lo ? lo : (hi < v ? hi : v); }

  S position_{};
  S velocity_{};
  std::uint32_t steps_ = 0;
};

}  // namespace chatrl::domains::mountain_car
