// SPDX-License-Identifier: MIT
// ppr.hpp: action selection. epsilon_greedy() breaks ties at random. Ppr is probabilistic policy reuse
// exactly as CHAT's Algorithm 1 (Wang & Taylor 2017): with probability phi ask the confidence model; if its
// confidence >= threshold take its action, else the default action a0; otherwise epsilon-greedy on Q.
// phi <- phi * phi_decay after every step (the paper's text); per-episode decay and "fall back to Q below the
// threshold" (Tabular_QL's reading) are options. Every branch taken is counted. Draws per step: one for
// reuse, one for exploration, one for a tie. Cost: one model query per reuse; no heap.
#pragma once

#include "chatrl/confidence/model.hpp"
#include "chatrl/fixed.hpp"
#include "chatrl/rng.hpp"

#include <array>
#include <cstddef>
#include <cstdint>

namespace chatrl {

/// Probabilities for PPR on the fixed path: Q1.30, truncating, so phi * 0.999 strictly decreases to 0
/// instead of sticking where rounding to nearest would give phi back (at 500 LSB for 0.999).
using Probability = Fixed<std::int32_t, 30, saturate, truncate>;

/// The probability type that goes with a scalar: Probability for every Fixed, the type itself otherwise
/// (the Real reference).
template <class S>
struct probability_format {
  using type = S;
};
template <class R, int F, class O, class Rd>
struct probability_format<Fixed<R, F, O, Rd>> {
  using type = Probability;
};
template <class S>
using probability_t = typename probability_format<S>::type;

/// argmax_a values[a], ties broken uniformly at random (one draw only when there is a tie).
template <class V, std::size_t N>
constexpr std::size_t greedy(const std::array<V, N>& values, Pcg32& rng) noexcept {
  static_assert(N >= 1, "greedy needs at least one action");
  V best = values[0];
  std::uint32_t ties = 1;
  for (std::size_t a = 1; a < N; ++a) {
    if (best < values[a]) {
      best = values[a];
      ties = 1;
    } else if (values[a] == best) {
      ++ties;
    }
  }
  if (ties == 1) {
    for (std::size_t a = 0; a < N; ++a)
      if (values[a] == best) return a;
  }
  std::uint32_t pick = rng.below(ties);
  for (std::size_t a = 0; a < N; ++a) {
    if (values[a] == best) {
      if (pick == 0) return a;
      --pick;
    }
  }
  return 0;
}

/// With probability epsilon a uniformly random action, else greedy(). explored tells which.
template <class P, class V, std::size_t N>
constexpr std::size_t epsilon_greedy(const std::array<V, N>& values, P epsilon, Pcg32& rng, bool& explored) noexcept {
  explored = rng.uniform01<P>() < epsilon;
  if (explored) return rng.below(static_cast<std::uint32_t>(N));
  return greedy(values, rng);
}

enum class PprBranch : std::uint8_t { model, default_action, explore, exploit };
enum class PhiDecay : std::uint8_t { per_step, per_episode };
enum class LowConfidence : std::uint8_t { default_action, own_policy };

template <class P, class Confidence>
struct PprParams {
  P phi0;                        ///< initial reuse probability (Algorithm 1: phi0 = phi_decay)
  P phi_decay;                   ///< phi <- phi * phi_decay
  Confidence threshold;          ///< T: the model's action is taken where confidence >= T
  std::size_t default_action;    ///< a0, taken when the model is asked but not confident
  P epsilon;                     ///< exploration when the model is not asked
  PhiDecay decay = PhiDecay::per_step;
  LowConfidence low_confidence = LowConfidence::default_action;
};

struct PprCounts {
  std::uint64_t model = 0, default_action = 0, explore = 0, exploit = 0;
  constexpr std::uint64_t total() const noexcept { return model + default_action + explore + exploit; }
};

template <class P, class Confidence>
class Ppr {
 public:
  constexpr explicit Ppr(PprParams<P, Confidence> p) noexcept : params_(p), phi_(p.phi0) {}

  /// One decision (Algorithm 1, lines 5-16), then phi decays (line 20) when decay is per step.
  template <class Model, class S, std::size_t NF, class V, std::size_t NA>
  constexpr std::size_t select(const Model& model, const std::array<S, NF>& state, const std::array<V, NA>& q,
                               Pcg32& rng, PprBranch& branch) noexcept {
    static_assert(Model::NUM_ACTIONS == NA, "the model and the Q-function must agree on the actions");
    static_assert(Model::NUM_FEATURES == NF, "the model reads the agent's state vector");
    std::size_t action = 0;
    if (rng.uniform01<P>() < phi_) {
      const auto pred = model.predict(state);
      if (!(pred.confidence < params_.threshold)) {
        action = pred.action < NA ? pred.action : NA - 1;
        branch = PprBranch::model;
      } else if (params_.low_confidence == LowConfidence::default_action) {
        action = params_.default_action < NA ? params_.default_action : NA - 1;
        branch = PprBranch::default_action;
      } else {
        action = own(q, rng, branch);
      }
    } else {
      action = own(q, rng, branch);
    }
    count(branch);
    if (params_.decay == PhiDecay::per_step) phi_ = phi_ * params_.phi_decay;
    return action;
  }

  /// Call at the end of every episode (decays phi when decay is per episode).
  constexpr void end_episode() noexcept {
    if (params_.decay == PhiDecay::per_episode) phi_ = phi_ * params_.phi_decay;
  }

  constexpr P phi() const noexcept { return phi_; }
  constexpr const PprCounts& counts() const noexcept { return counts_; }
  constexpr const PprParams<P, Confidence>& params() const noexcept { return params_; }

 private:
  template <class V, std::size_t NA>
  constexpr std::size_t own(const std::array<V, NA>& q, Pcg32& rng, PprBranch& branch) noexcept {
    bool explored = false;
    const std::size_t a = epsilon_greedy(q, params_.epsilon, rng, explored);
    branch = explored ? PprBranch::explore : PprBranch::exploit;
    return a;
  }
  constexpr void count(PprBranch b) noexcept {
    switch (b) {
      case PprBranch::model: ++counts_.model; break;
      case PprBranch::default_action: ++counts_.default_action; break;
      case PprBranch::explore: ++counts_.explore; break;
      case PprBranch::exploit: ++counts_.exploit; break;
    }
  }

  PprParams<P, Confidence> params_;
  P phi_;
  PprCounts counts_{};
};

}  // namespace chatrl
