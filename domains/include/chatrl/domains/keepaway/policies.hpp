// SPDX-License-Identifier: MIT
// keepaway/policies.hpp: the benchmark keeper policies of the framework (KA HandCodedAgent.cc; research notes
// 3.5): random (uniform over Hold and the N - 1 passes at every decision), hold (always Hold) and hand (Hold while
// the nearest taker is over 5 m away; else the best of Hold = 90 and Pass k = 4 x (teammate's distance to its
// nearest taker) + (smallest angle at K1 between teammate and a taker, degrees); ties go to the lower action).
// Each is a Brain for Players::decide: start / step / end, ignoring rewards. No heap; random keeps a Pcg32.
#pragma once

#include "chatrl/domains/keepaway/features.hpp"
#include "chatrl/domains/keepaway/spec.hpp"
#include "chatrl/rng.hpp"

#include <cstddef>
#include <cstdint>

namespace chatrl::domains::keepaway {

inline constexpr std::uint64_t AGENT_STREAM = 0x6b7779336167656eULL;  // "kwy3agen"

enum class PolicyKind : std::uint8_t { random, hold, hand };

constexpr const char* to_string(PolicyKind p) noexcept {
  switch (p) {
    case PolicyKind::random: return "random";
    case PolicyKind::hold: return "hold";
    case PolicyKind::hand: return "hand";
  }
  return "invalid policy";
}

/// The hand-coded rule of the 2005 benchmark (HandCodedAgent) on team T's state variables.
template <class T = Team3v2, class S>
constexpr std::size_t hand_action(const Features<S, T>& f) noexcept {
  using K = Skill<S>;
  if (f[T::K1_T_AT] > K::HAND_HOLD_DIST_M) return 0;
  std::size_t best = 0;
  S best_score = K::HAND_HOLD_SCORE;
  for (std::size_t k = 1; k < T::NUM_ACTIONS; ++k) {
    const S score = f[T::K_T_MIN_AT + (k - 1)] * K::HAND_DIST_WEIGHT + f[T::K_ANG_MIN_AT + (k - 1)];
    if (score > best_score) {
      best_score = score;
      best = k;
    }
  }
  return best;
}

template <class S, class T = Team3v2>
class BenchmarkPolicy {
 public:
  using Team = T;
  constexpr BenchmarkPolicy(PolicyKind kind, std::uint64_t seed) noexcept : kind_(kind), rng_(seed, AGENT_STREAM) {}

  std::size_t start(int, const Features<S, T>& f) noexcept { return act(f); }
  std::size_t step(int, std::int32_t, const Features<S, T>& f) noexcept { return act(f); }
  void end(int, std::int32_t) noexcept {}

  std::size_t act(const Features<S, T>& f) noexcept {
    switch (kind_) {
      case PolicyKind::random: return rng_.below(static_cast<std::uint32_t>(T::NUM_ACTIONS));
      case PolicyKind::hold: return 0;
      case PolicyKind::hand: return hand_action<T>(f);
    }
    return 0;
  }

 private:
  PolicyKind kind_;
  Pcg32 rng_;
};

}  // namespace chatrl::domains::keepaway
