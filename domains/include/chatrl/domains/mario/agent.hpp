// SPDX-License-Identifier: MIT
// agent.hpp: the Mario learner of CHAT section 5: one-step Q-learning, alpha = 1/(10 x 32), epsilon = 0.1,
// gamma = 0.9, Q0 = 0, one decision per engine tick, reward = change of the intermediate reward. The
// 27-feature state id (< 9.06e8) is hashed into a table of Memory entries per action (a template
// parameter): LinearLearner with one active "tile" is exactly a hashed Q-table. RAM: 12 x Memory x 4 B
// (Memory = 2^14: 768 KiB; 2^12: 192 KiB). run_episode plays and learns one episode; no heap.
#pragma once

#include "chatrl/domains/mario/features.hpp"
#include "chatrl/domains/mario/level.hpp"
#include "chatrl/domains/mario/policies.hpp"
#include "chatrl/domains/mario/spec.hpp"
#include "chatrl/fixed.hpp"
#include "chatrl/ppr.hpp"
#include "chatrl/rng.hpp"
#include "chatrl/sarsa.hpp"
#include "chatrl/tile_coding.hpp"

#include <array>
#include <cstddef>
#include <cstdint>

namespace chatrl::domains::mario {

/// How greedy ties are broken: at random (ppr.hpp's greedy) or toward the lowest action id (the research
/// notes' section 4.3 reference learner).
enum class TieBreak : std::uint8_t { random, lowest };

/// Index of state id s in a table of `memory` entries: a 32-bit mix (murmur3's finaliser), then modulo.
constexpr std::uint32_t hash_state(std::uint32_t s, std::uint32_t memory) noexcept {
  return chatrl::detail::fmix32(s) % memory;
}

template <class W, std::size_t Memory, class S = Px>
struct Agent {
  static_assert(Memory >= 1 && Memory <= (std::size_t{1} << 24), "Memory entries per action in [1, 2^24]");
  using Learner = LinearLearner<W, NUM_ACTIONS, Memory, 1, 1, LearnerKind::q_learning>;
  using Unit = typename Learner::Unit;
  using Tiles = typename Learner::Tiles;
  using Values = typename Learner::Values;
  static constexpr std::size_t MEMORY = Memory;
  static constexpr std::size_t RAM_BYTES = NUM_ACTIONS * Memory * sizeof(W);

  /// CHAT section 5: alpha = 1 / (10 x 32), gamma = 0.9, lambda = 0 (one-step).
  static constexpr LearnerParams<Unit> default_params() noexcept {
    return {Unit::from_ratio(1, 320), Unit::from_ratio(9, 10), Unit{}, Unit::from_ratio(1, 100)};
  }

  explicit Agent(LearnerParams<Unit> p = default_params(), Unit epsilon = Unit::from_ratio(1, 10),
                 TieBreak ties = TieBreak::random) noexcept
      : learner(p), epsilon_(epsilon), ties_(ties) {}

  /// Plays one episode on level from its start, learning online; the loop is bounded by the time limit.
  EpisodeResult run_episode(Env<S>& env, const Level& level, Pcg32& rng, Mode start_mode = Mode::fire) noexcept {
    return learn_episode(env, level, start_mode, [&](const Tiles& tiles, Values& q, bool& greedy) {
      return choose(tiles, q, rng, greedy);
    });
  }

  /// One episode with CHAT's probabilistic policy reuse (Algorithm 1): ppr decides, per tick, between the
  /// confidence model (its action where confident, else a0) and epsilon-greedy on Q; Q-learning learns from
  /// whatever was executed. The model reads the 27 features as Q16.16 integers.
  template <class Model, class P>
  EpisodeResult run_episode_ppr(Env<S>& env, const Level& level, Pcg32& rng, Ppr<P, typename Model::Confidence>& ppr,
                                const Model& model, Mode start_mode = Mode::fire) noexcept {
    const EpisodeResult r = learn_episode(env, level, start_mode, [&](const Tiles& tiles, Values& q, bool& greedy) {
      return choose_ppr(tiles, q, env.features(), rng, ppr, model, greedy);
    });
    ppr.end_episode();
    return r;
  }

  /// One episode of the greedy policy on Q, learning nothing (the paper's Figure 2 "without prior").
  EpisodeResult run_greedy_episode(Env<S>& env, const Level& level, Mode start_mode = Mode::fire) const noexcept {
    env.reset(level, start_mode);
    for (std::int32_t t = 0; t < TIME_LIMIT_TICKS + 1 && !env.done(); ++t) env.step(greedy_action(env.state()));
    return episode_result(env);
  }

  /// The greedy action in state id s (for evaluation and export).
  std::size_t greedy_action(std::uint32_t s) const noexcept {
    Tiles tiles{};
    tiles[0] = hash_state(s, static_cast<std::uint32_t>(Memory));
    typename Learner::Values q{};
    learner.values(tiles, q);
    return lowest_argmax(q);
  }

  Learner learner;

 private:
  /// One learning episode: choose(tiles, q, greedy) picks each action and leaves Q(s, .) in q, which the
  /// learner reuses; one-step Q-learning on what was executed.
  template <class Choose>
  EpisodeResult learn_episode(Env<S>& env, const Level& level, Mode start_mode, Choose choose_action) noexcept {
    env.reset(level, start_mode);
    Tiles tiles{};
    tiles[0] = hash_state(env.state(), static_cast<std::uint32_t>(Memory));
    bool greedy = true;
    Values q{};
    std::size_t action = choose_action(tiles, q, greedy);
    learner.start(tiles, action, q);
    const Unit gamma = learner.params().gamma;
    for (std::int32_t t = 0; t < TIME_LIMIT_TICKS + 1 && !env.done(); ++t) {
      const W r = W::from_int(env.step(action));
      if (env.done()) {
        learner.end(r);
        break;
      }
      tiles[0] = hash_state(env.state(), static_cast<std::uint32_t>(Memory));
      action = choose_action(tiles, q, greedy);
      learner.step(r, gamma, tiles, action, q, greedy);
    }
    return episode_result(env);
  }

  static std::size_t lowest_argmax(const typename Learner::Values& q) noexcept {
    std::size_t best = 0;
    for (std::size_t a = 1; a < NUM_ACTIONS; ++a)
      if (q[best] < q[a]) best = a;
    return best;
  }
  std::size_t choose(const Tiles& tiles, Values& q, Pcg32& rng, bool& greedy) noexcept {
    learner.values(tiles, q);
    if (ties_ == TieBreak::random) {
      bool explored = false;
      const std::size_t a = epsilon_greedy(q, epsilon_, rng, explored);
      greedy = !explored;
      return a;
    }
    greedy = !(rng.uniform01<Unit>() < epsilon_);
    return greedy ? lowest_argmax(q) : rng.below(static_cast<std::uint32_t>(NUM_ACTIONS));
  }
  template <class Model, class P>
  std::size_t choose_ppr(const Tiles& tiles, Values& q, const Features& f, Pcg32& rng,
                         Ppr<P, typename Model::Confidence>& ppr, const Model& model, bool& greedy) noexcept {
    learner.values(tiles, q);
    std::array<Q16_16, NUM_FEATURES> x{};
    for (std::size_t i = 0; i < NUM_FEATURES; ++i) x[i] = Q16_16::from_int(f[i]);
    PprBranch branch{};
    const std::size_t a = ppr.select(model, x, q, rng, branch);
    greedy = branch == PprBranch::exploit;
    return a;
  }

  Unit epsilon_;
  TieBreak ties_;
};

/// The fixed-point agent of the MCU demo: Q16.16 Q values, 2^12 entries per action (192 KiB).
using FixedAgent = Agent<Q16_16, std::size_t{1} << 12>;

}  // namespace chatrl::domains::mario
