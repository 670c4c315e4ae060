// SPDX-License-Identifier: MIT
// keepaway/demonstrators.hpp: scripted stand-ins for the human demonstrators of CHAT's Table 1, each a Brain
// for Players::decide over the team's state variables (13 for 3v2), each with its own Pcg32 stream:
//   simple-response   holds until the nearest taker is within simple_close_m, then passes to the more open
//                     teammate (the hand-coded pass score: 4 x teammate-to-taker distance + open angle);
//   complex-strategy  passes more often: it reacts from complex_close_m, and picks uniformly among every
//                     rational action (score within complex_margin of the best, Hold scored as the hand rule's
//                     90), so the same state does not always give the same action;
//   novice            simple-response, except that novice_random_per_mille of every 1000 decisions are
//                     uniformly random ("only slightly better than random").
// The parameters are calibrated in this simulator to Table 1's mean durations (README, "Demonstrators");
// the learned-policy demonstrator is a trained LearningKeepers with learning switched off. No heap.
#pragma once

#include "chatrl/domains/keepaway/features.hpp"
#include "chatrl/domains/keepaway/policies.hpp"
#include "chatrl/domains/keepaway/spec.hpp"
#include "chatrl/rng.hpp"

#include <cstddef>
#include <cstdint>

namespace chatrl::domains::keepaway {

enum class DemonstratorKind : std::uint8_t { simple_response, complex_strategy, novice };

constexpr const char* to_string(DemonstratorKind d) noexcept {
  switch (d) {
    case DemonstratorKind::simple_response: return "simple-response";
    case DemonstratorKind::complex_strategy: return "complex-strategy";
    case DemonstratorKind::novice: return "novice";
  }
  return "invalid demonstrator";
}

inline constexpr std::uint64_t DEMONSTRATOR_STREAM = 0x64656d6f6e737472ULL;  // "demonstr"

/// The demonstrators' knobs. The defaults were picked by sweeps in this simulator (v19 rules, 500 episodes each,
/// seed 7) for Table 1's means, and picked again when the framework's close intercept and the 150 ms see cadence
/// became the default: simple_close_m in {3, 3.5, 4, 4.1, 4.25, 4.5, 5} gave 10.97, 11.39, 11.01, 11.10, 10.64,
/// 9.70, 8.85 s; complex (close, margin) in {(8, 36), (8, 20), (7, 36), (6, 36), (6, 28), (6, 20), (5, 36)} gave
/// 8.42, 8.83, 8.56, 9.68, 9.26, 10.12, 9.91 s; novice with 70 random decisions per mille (and simple_close_m
/// 4.25) 7.13 s, with 55 7.27 s. (Before that change: 5 m, (8 m, 36) and 70: 11.3, 10.3 and 8.0 s.)
template <class S>
struct DemonstratorParams {
  S simple_close_m = S::from_ratio(17, 4);
  S complex_close_m = S::from_int(6);
  S complex_margin = S::from_int(20);
  std::uint32_t novice_random_per_mille = 70;
};

template <class S, class T = Team3v2>
class Demonstrator {
  static constexpr std::size_t NUM_ACTIONS = T::NUM_ACTIONS;

 public:
  using Team = T;
  constexpr Demonstrator(DemonstratorKind kind, std::uint64_t seed,
                         DemonstratorParams<S> params = DemonstratorParams<S>{}) noexcept
      : kind_(kind), p_(params), rng_(seed, DEMONSTRATOR_STREAM) {}

  std::size_t start(int, const Features<S, T>& f) noexcept { return act(f); }
  std::size_t step(int, std::int32_t, const Features<S, T>& f) noexcept { return act(f); }
  void end(int, std::int32_t) noexcept {}

  std::size_t act(const Features<S, T>& f) noexcept {
    switch (kind_) {
      case DemonstratorKind::simple_response: return simple(f);
      case DemonstratorKind::complex_strategy: return complex(f);
      case DemonstratorKind::novice:
        if (rng_.below(1000) < p_.novice_random_per_mille) return rng_.below(static_cast<std::uint32_t>(NUM_ACTIONS));
        return simple(f);
    }
    return 0;
  }

 private:
  /// The hand-coded rule's score of each action: Hold 90, Pass k 4 x dist(K_k+1, nearest taker) + open angle.
  static constexpr std::array<S, NUM_ACTIONS> scores(const Features<S, T>& f) noexcept {
    using K = Skill<S>;
    std::array<S, NUM_ACTIONS> s{};
    s[0] = K::HAND_HOLD_SCORE;
    for (std::size_t k = 1; k < NUM_ACTIONS; ++k)
      s[k] = f[T::K_T_MIN_AT + (k - 1)] * K::HAND_DIST_WEIGHT + f[T::K_ANG_MIN_AT + (k - 1)];
    return s;
  }
  /// The best-scored pass (ties: the nearer teammate).
  constexpr std::size_t simple(const Features<S, T>& f) const noexcept {
    if (f[T::K1_T_AT] > p_.simple_close_m) return 0;
    const auto s = scores(f);
    std::size_t best = 1;
    for (std::size_t k = 2; k < NUM_ACTIONS; ++k)
      if (s[k] > s[best]) best = k;
    return best;
  }
  std::size_t complex(const Features<S, T>& f) noexcept {
    if (f[T::K1_T_AT] > p_.complex_close_m) return 0;
    const auto s = scores(f);
    S best = s[0];
    for (const S& v : s) best = max(best, v);
    std::array<std::size_t, NUM_ACTIONS> rational{};
    std::uint32_t n = 0;
    for (std::size_t a = 0; a < NUM_ACTIONS; ++a)
      if (!(s[a] < best - p_.complex_margin)) rational[n++] = a;
    return rational[rng_.below(n)];
  }

  DemonstratorKind kind_;
  DemonstratorParams<S> p_;
  Pcg32 rng_;
};

}  // namespace chatrl::domains::keepaway
