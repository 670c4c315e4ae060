// SPDX-License-Identifier: MIT
// sarsa.hpp: linear SMDP SARSA(lambda) and Q-learning over tile features (Sutton & Barto 1998; the keepaway
// framework's LinearSarsaAgent: start / step / end). The caller encodes the state into tiles and picks the
// next action (ppr.hpp); the learner keeps the last Q(s, a), updates every traced weight by
//   w += (alpha / NUM_ACTIVE) * delta * e,   delta = r + discount * Q(s', a') - Q(s, a)
// where r is the reward summed over the macro-action and discount = gamma^tau for its tau steps (SMDP), and
// sets replacing traces for the new (s', a') (clearing the other actions' traces on those tiles). Q-learning
// uses max_a' Q(s', a') and cuts the traces after an exploratory action (Watkins). Formats: Weight for
// Q and delta; Unit (unit_t<Weight>, Q1.30 for Fixed) for alpha / n, gamma, lambda and traces, so a step
// of 1.2e-4 keeps 17 significant bits. Cost per step: NUM_ACTIONS + 1 Q evaluations, two multiplies per trace.
#pragma once

#include "chatrl/fixed.hpp"
#include "chatrl/q_function.hpp"
#include "chatrl/traces.hpp"

#include <array>
#include <cstddef>
#include <cstdint>

namespace chatrl {

enum class LearnerKind : std::uint8_t { sarsa, q_learning };

/// Learning parameters; Unit is unit_t<Weight> (a number in [-2, 2)).
template <class Unit>
struct LearnerParams {
  Unit alpha;       ///< step size, divided by the number of active tiles
  Unit gamma;       ///< discount per primitive step
  Unit lambda;      ///< trace decay; 0 gives one-step SARSA / Q-learning
  Unit min_trace;   ///< traces below this are dropped (keepaway framework: 0.01)
};

template <class Weight, std::size_t NumActions, std::size_t Memory, std::size_t NumActive, std::size_t TraceCapacity,
          LearnerKind Kind = LearnerKind::sarsa>
class LinearLearner {
 public:
  using Unit = unit_t<Weight>;
  using Q = QFunction<Weight, NumActions, Memory>;
  using Tiles = std::array<std::uint32_t, NumActive>;
  using Values = std::array<Weight, NumActions>;
  using TraceList = Traces<Unit, TraceCapacity, NumActions * Memory>;
  static constexpr std::size_t NUM_ACTIONS = NumActions;
  static constexpr std::size_t NUM_ACTIVE = NumActive;
  static_assert(TraceCapacity >= NumActive, "the trace list must hold at least one state's tiles");

  constexpr explicit LinearLearner(LearnerParams<Unit> p) noexcept
      : params_(p), alpha_n_(p.alpha / static_cast<std::int32_t>(NumActive)) {}

  constexpr const Q& q() const noexcept { return q_; }
  constexpr Q& q() noexcept { return q_; }
  constexpr const TraceList& traces() const noexcept { return traces_; }
  constexpr const LearnerParams<Unit>& params() const noexcept { return params_; }

  /// Q(s, .) for action selection.
  constexpr void values(const Tiles& tiles, Values& out) const noexcept { q_.values(tiles, out); }

  /// First decision of an episode: remember Q(s, a) and trace (s, a).
  constexpr void start(const Tiles& tiles, std::size_t action) noexcept {
    traces_.clear();
    last_action_ = action;
    q_last_ = q_.value(tiles, action);
    set_traces(tiles, action);
  }

  /// A later decision: r is the reward since the last decision, discount = gamma^tau (Unit::one() for
  /// gamma = 1), (tiles, action) the new state and the action chosen there; greedy tells Q-learning
  /// whether that action was greedy.
  constexpr void step(Weight reward, Unit discount, const Tiles& tiles, std::size_t action,
                      bool greedy = true) noexcept {
    Weight target{};
    if constexpr (Kind == LearnerKind::sarsa) {
      target = q_.value(tiles, action);
    } else {
      Values v{};
      q_.values(tiles, v);
      target = v[0];
      for (std::size_t a = 1; a < NumActions; ++a)
        if (target < v[a]) target = v[a];
    }
    const Weight delta = reward + mul<Weight>(target, discount) - q_last_;
    update(delta);
    if constexpr (Kind == LearnerKind::q_learning) {
      if (!greedy) traces_.clear();
    }
    traces_.decay(mul<Unit>(discount, params_.lambda), params_.min_trace);
    last_action_ = action;
    q_last_ = q_.value(tiles, action);  // recomputed: the update may have moved it
    set_traces(tiles, action);
  }

  /// Terminal transition: r is the reward since the last decision; the terminal value is 0.
  constexpr void end(Weight reward) noexcept {
    update(reward - q_last_);
    traces_.clear();
  }

  constexpr std::size_t last_action() const noexcept { return last_action_; }

 private:
  constexpr void update(Weight delta) noexcept {
    for (std::size_t i = 0; i < traces_.size(); ++i) {
      const auto& e = traces_[i];
      const Unit alpha_e = mul<Unit>(alpha_n_, e.value);
      q_.add(e.key / Memory, static_cast<std::uint32_t>(e.key % Memory), mul<Weight>(delta, alpha_e));
    }
  }
  constexpr void set_traces(const Tiles& tiles, std::size_t action) noexcept {
    for (std::uint32_t t : tiles) {
      for (std::size_t a = 0; a < NumActions; ++a) {
        const auto key = static_cast<std::uint32_t>(a * Memory + (t < Memory ? t : Memory - 1));
        if (a == action) {
          traces_.set(key, Unit::one());
        } else {
          traces_.erase(key);
        }
      }
    }
  }

  LearnerParams<Unit> params_;
  Unit alpha_n_;
  Q q_{};
  TraceList traces_{};
  std::size_t last_action_ = 0;
  Weight q_last_{};
};

}  // namespace chatrl
