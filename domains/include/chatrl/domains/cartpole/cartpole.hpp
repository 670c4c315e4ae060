// SPDX-License-Identifier: MIT
// cartpole.hpp: the cart-pole balancing task (Barto, Sutton & Anderson 1983) with the constants and the Euler
// integrator of Gym's CartPole-v1 (gym/envs/classic_control/cartpole.py): g 9.8 m/s^2, cart 1.0 kg, pole 0.1 kg,
// half-length 0.5 m, force +-10 N, tau 0.02 s; failure when |theta| > 12 degrees or |x| > 2.4 m; reward +1 per
// step (the failing step included); episodes are cut after 500 steps (a truncation, not a terminal state);
// starts uniform in +-0.05 on x, x_dot, theta, theta_dot. Scalar-generic: Fixed<int32_t, 24> on the MCU path
// (integer-only), Real<double> as the reference. State: 4 scalars + a step count (20 B in Q8.24); cost per step:
// one sin/cos pair (fixed_math.hpp), 10 multiplies, 4 divisions by a Fixed and 4 by the integer 50 (1 / tau).
#pragma once

#include "chatrl/episode.hpp"
#include "chatrl/fixed.hpp"
#include "chatrl/fixed_math.hpp"
#include "chatrl/rng.hpp"

#include <array>
#include <cstddef>
#include <cstdint>

namespace chatrl::domains::cartpole {

inline constexpr std::size_t NUM_ACTIONS = 2;   // 0: push left (-10 N), 1: push right (+10 N), as CartPole-v1
inline constexpr std::size_t NUM_FEATURES = 4;  // x (m), x_dot (m/s), theta (rad, 0 upright), theta_dot (rad/s)
inline constexpr std::uint32_t MAX_EPISODE_STEPS = 500;  // CartPole-v1's max_episode_steps (TimeLimit)
/// The Pcg32 stream of Cartpole's learn / eval / record runs: seed s draws from Pcg32(s, STREAM) (resets, exploration,
/// slips); `chat-bench experiment` uses the runner's streams (runner.hpp).
inline constexpr std::uint64_t STREAM = 0x63617274706f6c65ULL;  // "cartpole"

/// The MCU path's state format, Q8.24: range +-128, resolution 6.0e-8. Range: before failure |thetaacc| < 18
/// rad/s^2 and |xacc| < 12 m/s^2, so |theta_dot| < sqrt(2 x 18 x 0.42 rad) < 4 rad/s (theta_dot^2 < 16) and
/// |x_dot| < sqrt(2 x 12 x 4.8 m) < 11 m/s: every intermediate stays far inside +-128, and saturation keeps the
/// step total past failure. Resolution: one step from a given state is within 2e-7 of double's (tests), where
/// Q16.16's 1.5e-5 would be 1.5 % of the smallest increments (tau x_dot near rest, 1e-3). The upright pole
/// amplifies any difference about 50x a second, so fixed and double trajectories from one start agree to 2e-5
/// for 1 s under the same actions, and then part (as two doubles rounded differently would).
using State = Fixed<std::int32_t, 24>;

/// CartPole-v1's constants, as exact ratios so no float reaches the MCU.
template <class S>
struct Constants {
  static constexpr S GRAVITY = S::from_ratio(98, 10);         // m/s^2
  static constexpr S MASS_CART = S::from_int(1);              // kg
  static constexpr S MASS_POLE = S::from_ratio(1, 10);        // kg
  static constexpr S TOTAL_MASS = S::from_ratio(11, 10);      // kg
  static constexpr S HALF_LENGTH = S::from_ratio(5, 10);      // m ("length" in cartpole.py: half the pole)
  static constexpr S POLE_MASS_LENGTH = S::from_ratio(5, 100);  // kg m, MASS_POLE * HALF_LENGTH
  static constexpr S FORCE = S::from_int(10);                 // N
  static constexpr S TAU = S::from_ratio(2, 100);             // s per step (0.02; Q8.24 holds it 1e-6 short)
  /// 1 / tau: the step divides by this integer (one rounding, exact to half an LSB) instead of multiplying by
  /// the rounded TAU, whose 1e-6 relative shortfall would be a bias of every increment.
  static constexpr std::int32_t STEPS_PER_SECOND = 50;
  static constexpr S FOUR_THIRDS = S::from_ratio(4, 3);
  /// 12 * 2 * pi / 360 = pi / 15 rad, to 11 digits (1e-12 below the Q8.24 resolution of 6e-8).
  static constexpr S THETA_LIMIT = S::from_ratio(20943951024LL, 100000000000LL);
  static constexpr S X_LIMIT = S::from_ratio(24, 10);         // m
  static constexpr S START_LOW = S::from_ratio(-5, 100);
  static constexpr S START_HIGH = S::from_ratio(5, 100);
};

template <class S>
class CartPole {
 public:
  using Scalar = S;
  using Observation = std::array<S, NUM_FEATURES>;
  using C = Constants<S>;

  /// A new episode: each variable uniform in [-0.05, 0.05), drawn in the order x, x_dot, theta, theta_dot.
  constexpr void reset(Pcg32& rng) noexcept {
    x_ = rng.uniform<S>(C::START_LOW, C::START_HIGH);
    x_dot_ = rng.uniform<S>(C::START_LOW, C::START_HIGH);
    theta_ = rng.uniform<S>(C::START_LOW, C::START_HIGH);
    theta_dot_ = rng.uniform<S>(C::START_LOW, C::START_HIGH);
    steps_ = 0;
  }
  /// Places the cart (tests and reproducible starts).
  constexpr void place(const Observation& s) noexcept {
    x_ = s[0];
    x_dot_ = s[1];
    theta_ = s[2];
    theta_dot_ = s[3];
    steps_ = 0;
  }

  /// One 0.02 s Euler step under action 0 (-10 N) or 1 (+10 N; larger values clamp to 1), in CartPole-v1's
  /// order (accelerations from the old state, then x, x_dot, theta, theta_dot). Returns true on failure.
  constexpr bool step(std::size_t action) noexcept {
    const S force = action >= 1 ? C::FORCE : -C::FORCE;
    const S sin_theta = sin(theta_);
    const S cos_theta = cos(theta_);
    const S temp = (force + C::POLE_MASS_LENGTH * theta_dot_ * theta_dot_ * sin_theta) / C::TOTAL_MASS;
    const S theta_acc = (C::GRAVITY * sin_theta - cos_theta * temp) /
                        (C::HALF_LENGTH * (C::FOUR_THIRDS - C::MASS_POLE * cos_theta * cos_theta / C::TOTAL_MASS));
    const S x_acc = temp - C::POLE_MASS_LENGTH * theta_acc * cos_theta / C::TOTAL_MASS;
    x_ += x_dot_ / C::STEPS_PER_SECOND;  // x += tau * x_dot, and so on
    x_dot_ += x_acc / C::STEPS_PER_SECOND;
    theta_ += theta_dot_ / C::STEPS_PER_SECOND;
    theta_dot_ += theta_acc / C::STEPS_PER_SECOND;
    ++steps_;
    return failed();
  }

  /// chatrl::run_episode's view: one step, reward +1, terminal on failure. The 500-step cap is the caller's
  /// max_decisions (run_episode(env, agent, MAX_EPISODE_STEPS) truncates there: no terminal update).
  constexpr Transition<std::int32_t> transition(std::size_t action) noexcept {
    Transition<std::int32_t> t{};
    t.terminal = step(action);
    t.reward = 1;
    return t;
  }

  /// |theta| > 12 degrees or |x| > 2.4 m (strictly, as CartPole-v1).
  constexpr bool failed() const noexcept {
    return x_ < -C::X_LIMIT || C::X_LIMIT < x_ || theta_ < -C::THETA_LIMIT || C::THETA_LIMIT < theta_;
  }
  /// The episode reached the 500-step cap without failing.
  constexpr bool truncated() const noexcept { return steps_ >= MAX_EPISODE_STEPS && !failed(); }

  constexpr Observation observation() const noexcept { return {x_, x_dot_, theta_, theta_dot_}; }
  constexpr S x() const noexcept { return x_; }
  constexpr S x_dot() const noexcept { return x_dot_; }
  constexpr S theta() const noexcept { return theta_; }
  constexpr S theta_dot() const noexcept { return theta_dot_; }
  /// Steps since reset (= the episode's return, +1 per step).
  constexpr std::uint32_t steps() const noexcept { return steps_; }

 private:
  S x_{};
  S x_dot_{};
  S theta_{};
  S theta_dot_{};
  std::uint32_t steps_ = 0;
};

}  // namespace chatrl::domains::cartpole
