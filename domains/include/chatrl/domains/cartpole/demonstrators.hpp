// SPDX-License-Identifier: MIT
// cartpole/demonstrators.hpp: two scripted demonstrators for CHAT on Cartpole, both linear state feedback
// u = k_x x + k_xd x_dot + k_th theta + k_thd theta_dot, pushing right (action 1) when u > 0, that slip like a
// person: with probability NOISE_PER_MILLE / 1000 per step the action is a fair coin instead. `pd` is a well-tuned
// PD controller on the pole and the cart (gains 0.5, 1, 10, 1.5: it balances the 500 steps of nearly every
// episode); `mediocre` is a pole-only controller with too little damping (gains 0, 0, 10, 0.1: a damping time of 0.01 s
// against the PD's 0.15 s), so the pole's swing grows until it falls, after about 85 steps (README: measured means). Integer-only
// on the Fixed path: gains are exact ratios, the noise is Pcg32::below. Stateless; cost: 4 multiplies, 1-2 draws.
#pragma once

#include "chatrl/domains/cartpole/cartpole.hpp"
#include "chatrl/fixed.hpp"
#include "chatrl/rng.hpp"

#include <array>
#include <cstddef>
#include <cstdint>

namespace chatrl::domains::cartpole {

/// A linear controller's gains in thousandths (per metre, per m/s, per radian, per rad/s) and its slip rate.
struct Gains {
  std::int32_t x_milli, x_dot_milli, theta_milli, theta_dot_milli;
  std::uint32_t noise_per_mille;  ///< probability (in 1/1000) that a step's action is a fair coin
};

/// Well tuned: brings the pole up and the cart back to the centre; 5 % of the steps are a coin flip.
inline constexpr Gains PD_GAINS = {500, 1000, 10000, 1500, 50};
/// Too little damping (theta_dot gain 0.1 against the PD's 1.5) and no cart feedback; the same 5 % slips.
inline constexpr Gains MEDIOCRE_GAINS = {0, 0, 10000, 100, 50};

enum class Demonstrator : std::uint8_t { pd, mediocre };

constexpr const char* to_string(Demonstrator d) noexcept {
  switch (d) {
    case Demonstrator::pd: return "pd";
    case Demonstrator::mediocre: return "mediocre";
  }
  return "invalid demonstrator";
}

constexpr Gains gains_of(Demonstrator d) noexcept { return d == Demonstrator::pd ? PD_GAINS : MEDIOCRE_GAINS; }

/// A linear state-feedback controller over S (Fixed or Real), with its gains converted once.
template <class S>
class LinearController {
 public:
  constexpr explicit LinearController(Gains g) noexcept
      : k_{S::from_ratio(g.x_milli, 1000), S::from_ratio(g.x_dot_milli, 1000), S::from_ratio(g.theta_milli, 1000),
           S::from_ratio(g.theta_dot_milli, 1000)},
        noise_per_mille_(g.noise_per_mille) {}
  constexpr explicit LinearController(Demonstrator d) noexcept : LinearController(gains_of(d)) {}

  /// The noiseless action: 1 (push right) when u > 0, else 0.
  constexpr std::size_t decide(const std::array<S, NUM_FEATURES>& s) const noexcept {
    const S u = k_[0] * s[0] + k_[1] * s[1] + k_[2] * s[2] + k_[3] * s[3];
    return S{} < u ? 1 : 0;
  }
  /// The demonstrated action: one draw for the slip (always), a second for the coin when it slips.
  constexpr std::size_t act(const std::array<S, NUM_FEATURES>& s, Pcg32& rng) const noexcept {
    if (rng.below(1000) < noise_per_mille_) return rng.below(2);
    return decide(s);
  }

 private:
  std::array<S, NUM_FEATURES> k_;
  std::uint32_t noise_per_mille_;
};

/// One episode of a controller from a fresh reset (drawn from rng, as are the slips); returns its steps (<= 500).
template <class S>
constexpr std::uint32_t run_controller_episode(CartPole<S>& env, const LinearController<S>& c, Pcg32& rng) noexcept {
  env.reset(rng);
  while (env.steps() < MAX_EPISODE_STEPS)
    if (env.step(c.act(env.observation(), rng))) break;
  return env.steps();
}

}  // namespace chatrl::domains::cartpole
