// SPDX-License-Identifier: MIT
// keepaway/agent.hpp: the learning keepers, the framework's LinearSarsaAgent (KA; research notes 5.2-5.3) on
// chatrl's core: each keeper owns one SMDP SARSA(lambda) learner over the 13 state variables x 32 tilings
// (416 active tiles, the framework's widths), epsilon-greedy with random ties; reward = cycles since the
// keeper's last decision, gamma = 1. It is a Brain for Players::decide (start / step / end).
// RAM: NUM_KEEPERS x (3 x Memory x sizeof(W) weights + 3 x Memory x 2 B trace index + TRACE_CAPACITY x 8 B
// + 416 x 4 B last tiles + Memory / 8 B); for Memory = 2^14 and Q16.16 weights, 3 x 300 KB. Cost per decision:
// 416 hashes, 3 Q sums (shared by action selection and the update), at most 416 weight updates (lambda = 0).
#pragma once

#include "chatrl/domains/keepaway/features.hpp"
#include "chatrl/domains/keepaway/policies.hpp"
#include "chatrl/domains/keepaway/spec.hpp"
#include "chatrl/fixed.hpp"
#include "chatrl/ppr.hpp"
#include "chatrl/rng.hpp"
#include "chatrl/sarsa.hpp"
#include "chatrl/tile_coding.hpp"

#include <array>
#include <cstddef>
#include <cstdint>

namespace chatrl::domains::keepaway {

/// Room for one state's tiles with lambda = 0 (both parameter sets); more only matters for lambda > 0.
inline constexpr std::size_t TRACE_CAPACITY = 1024;
inline constexpr std::size_t DEFAULT_MEMORY = std::size_t{1} << 14;

enum class ParamSet : std::uint8_t { paper, framework };

constexpr const char* to_string(ParamSet p) noexcept {
  switch (p) {
    case ParamSet::paper: return "paper";
    case ParamSet::framework: return "framework";
  }
  return "invalid params";
}

/// W: weight and Q format (Q16.16 on the MCU path, Real<double> as reference).
template <class W, std::size_t Memory = DEFAULT_MEMORY>
class LearningKeepers {
 public:
  using Cmac = KeepawayCmac<Memory>;
  using Coder = TileCoder<Cmac>;
  using Learner = LinearLearner<W, NUM_ACTIONS, Memory, Coder::NUM_ACTIVE, TRACE_CAPACITY>;
  using Unit = typename Learner::Unit;
  using Tiles = typename Coder::Tiles;

  struct Params {
    LearnerParams<Unit> learner;
    Unit epsilon;
  };

  /// CHAT section 4.3: alpha 0.05, epsilon 0.1, gamma 1 (lambda not given: 0, as the framework).
  /// KA LinearSarsaAgent: alpha 0.125, epsilon 0.01, gamma 1, lambda 0, min trace 0.01.
  static constexpr Params params_of(ParamSet p) noexcept {
    if (p == ParamSet::framework)
      return {{Unit::from_ratio(1, 8), Unit::one(), Unit{}, Unit::from_ratio(1, 100)}, Unit::from_ratio(1, 100)};
    return {{Unit::from_ratio(1, 20), Unit::one(), Unit{}, Unit::from_ratio(1, 100)}, Unit::from_ratio(1, 10)};
  }

  LearningKeepers(Params p, std::uint64_t seed) noexcept
      : learners_{Learner(p.learner), Learner(p.learner), Learner(p.learner)}, epsilon_(p.epsilon),
        rng_(seed, AGENT_STREAM) {}

  /// When false, actions are greedy and nothing is learned (the framework's "learned" policy).
  void set_learning(bool on) noexcept { learning_ = on; }

  template <class S>
  std::size_t start(int keeper, const Features<S>& f) noexcept {
    Learner& l = learner(keeper);
    const std::size_t a = choose(l, f);
    if (learning_) l.start(tiles_, a, q_);
    ++decisions_;
    return a;
  }
  template <class S>
  std::size_t step(int keeper, std::int32_t reward_cycles, const Features<S>& f) noexcept {
    Learner& l = learner(keeper);
    const std::size_t a = choose(l, f);
    if (learning_) l.step(W::from_int(reward_cycles), Unit::one(), tiles_, a, q_);
    ++decisions_;
    return a;
  }
  void end(int keeper, std::int32_t reward_cycles) noexcept {
    if (learning_) learner(keeper).end(W::from_int(reward_cycles));
  }

  const Learner& learner_of(int keeper) const noexcept { return learners_[index(keeper)]; }
  std::uint64_t decisions() const noexcept { return decisions_; }

 private:
  static constexpr std::size_t index(int k) noexcept {
    return k >= 0 && k < NUM_KEEPERS ? static_cast<std::size_t>(k) : 0;
  }
  Learner& learner(int k) noexcept { return learners_[index(k)]; }

  template <class S>
  std::size_t choose(const Learner& l, const Features<S>& f) noexcept {
    Coder::active_tiles(f, tiles_);
    l.values(tiles_, q_);
    bool explored = false;
    if (!learning_) return greedy(q_, rng_);
    return epsilon_greedy(q_, epsilon_, rng_, explored);
  }

  std::array<Learner, NUM_KEEPERS> learners_;
  Unit epsilon_;
  Pcg32 rng_;
  Tiles tiles_{};
  typename Learner::Values q_{};
  bool learning_ = true;
  std::uint64_t decisions_ = 0;
};

}  // namespace chatrl::domains::keepaway
