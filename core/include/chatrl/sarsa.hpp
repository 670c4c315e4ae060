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
// lambda = 0 (with min_trace > 0) takes a one-step path with the same arithmetic: the traces would be exactly
// one on the last state's distinct tiles, so it keeps those tiles instead of a trace list and adds one product
// to each; given the caller's Q(s', .) it evaluates Q only when a' = a (the one row the update moved).
// RAM: the weights (or, with a SharedQ table, a pointer to weights shared with other learners), the trace list,
// NUM_ACTIVE x 4 B of last tiles and a MEMORY-bit dedup map (NUM_ACTIVE > 1).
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

/// Table: the learner's own QFunction (the default), or a SharedQ over one that other learners update too.
template <class Weight, std::size_t NumActions, std::size_t Memory, std::size_t NumActive, std::size_t TraceCapacity,
          LearnerKind Kind = LearnerKind::sarsa, class Table = QFunction<Weight, NumActions, Memory>>
class LinearLearner {
 public:
  using Unit = unit_t<Weight>;
  using Q = Table;
  using Tiles = std::array<std::uint32_t, NumActive>;
  using Values = std::array<Weight, NumActions>;
  using TraceList = Traces<Unit, TraceCapacity, NumActions * Memory>;
  static constexpr std::size_t NUM_ACTIONS = NumActions;
  static constexpr std::size_t NUM_ACTIVE = NumActive;
  static_assert(TraceCapacity >= NumActive, "the trace list must hold at least one state's tiles");

  static_assert(Table::NUM_ACTIONS == NumActions && Table::MEMORY == Memory, "the table's shape is the learner's");

  /// A learner with its own zeroed table.
  constexpr explicit LinearLearner(LearnerParams<Unit> p) noexcept
      : params_(p), alpha_n_(alpha_n_of(p)), alpha_one_(mul<Unit>(alpha_n_, Unit::one())), one_step_(one_step_of(p)) {}
  /// A learner on `table` (a SharedQ: the table other learners update too).
  constexpr LinearLearner(LearnerParams<Unit> p, Table table) noexcept
      : params_(p),
        alpha_n_(alpha_n_of(p)),
        alpha_one_(mul<Unit>(alpha_n_, Unit::one())),
        one_step_(one_step_of(p)),
        q_(table) {}

  constexpr const Q& q() const noexcept { return q_; }
  constexpr Q& q() noexcept { return q_; }
  /// The eligibility traces; always empty on the one-step path (lambda = 0), which keeps the last tiles instead.
  constexpr const TraceList& traces() const noexcept { return traces_; }
  constexpr const LearnerParams<Unit>& params() const noexcept { return params_; }

  /// Q(s, .) for action selection.
  constexpr void values(const Tiles& tiles, Values& out) const noexcept { q_.values(tiles, out); }

  /// First decision of an episode: remember Q(s, a) and trace (s, a).
  constexpr void start(const Tiles& tiles, std::size_t action) noexcept {
    start_with(tiles, action, q_.value(tiles, action));
  }
  /// The same, with q = values(tiles) computed on the current weights (the caller's action selection).
  constexpr void start(const Tiles& tiles, std::size_t action, const Values& q) noexcept {
    start_with(tiles, action, q[clamp_action(action)]);
  }

  /// A later decision: r is the reward since the last decision, discount = gamma^tau (Unit::one() for
  /// gamma = 1), (tiles, action) the new state and the action chosen there; greedy tells Q-learning
  /// whether that action was greedy.
  constexpr void step(Weight reward, Unit discount, const Tiles& tiles, std::size_t action,
                      bool greedy = true) noexcept {
    if constexpr (Kind == LearnerKind::sarsa) {
      const Weight q_a = q_.value(tiles, action);
      step_with(reward, discount, tiles, action, q_a, q_a, greedy);
    } else {
      Values v{};
      q_.values(tiles, v);
      step(reward, discount, tiles, action, v, greedy);
    }
  }
  /// The same, with q = values(tiles) computed on the current weights, i.e. since the last start / step /
  /// end (the caller's action selection): saves the Q evaluations of s'. Another q gives another update.
  constexpr void step(Weight reward, Unit discount, const Tiles& tiles, std::size_t action, const Values& q,
                      bool greedy = true) noexcept {
    const Weight q_a = q[clamp_action(action)];
    if constexpr (Kind == LearnerKind::sarsa) {
      step_with(reward, discount, tiles, action, q_a, q_a, greedy);
    } else {
      Weight target = q[0];
      for (std::size_t a = 1; a < NumActions; ++a)
        if (target < q[a]) target = q[a];
      step_with(reward, discount, tiles, action, target, q_a, greedy);
    }
  }

  /// Terminal transition: r is the reward since the last decision; the terminal value is 0.
  constexpr void end(Weight reward) noexcept {
    update(reward - q_last_);
    traces_.clear();
    traced_ = false;
  }

  constexpr std::size_t last_action() const noexcept { return last_action_; }

 private:
  static constexpr Unit alpha_n_of(const LearnerParams<Unit>& p) noexcept {
    return p.alpha / static_cast<std::int32_t>(NumActive);
  }
  /// lambda = 0 decays every trace to 0 after its one update, and a positive minimum then drops it: the list
  /// holds only the last state's tiles (min_trace <= 0 would keep zero traces, so no fast path).
  static constexpr bool one_step_of(const LearnerParams<Unit>& p) noexcept {
    return p.lambda == Unit{} && Unit{} < p.min_trace;
  }
  static constexpr std::size_t clamp_action(std::size_t a) noexcept { return a < NumActions ? a : NumActions - 1; }

  constexpr void start_with(const Tiles& tiles, std::size_t action, Weight q_a) noexcept {
    traces_.clear();
    last_action_ = action;
    q_last_ = q_a;
    if (one_step_) {
      remember(tiles, action);
    } else {
      set_traces(tiles, action);
    }
  }

  /// target: Q(s', a') (SARSA) or max_a Q(s', a) (Q-learning); q_a: Q(s', a'), both before the update.
  constexpr void step_with(Weight reward, Unit discount, const Tiles& tiles, std::size_t action, Weight target,
                           Weight q_a, bool greedy) noexcept {
    const Weight delta = reward + mul<Weight>(target, discount) - q_last_;
    if (one_step_) {
      // The update moves only the last action's weights, so Q(s', a') can change only if a' is that action:
      // recompute it then, else q_a is still exact.
      update(delta);
      const bool moved = traced_ && clamp_action(action) == last_action_;
      last_action_ = action;
      q_last_ = moved ? q_.value(tiles, action) : q_a;
      remember(tiles, action);
      return;
    }
    update(delta);
    if constexpr (Kind == LearnerKind::q_learning) {
      if (!greedy) traces_.clear();
    }
    traces_.decay(mul<Unit>(discount, params_.lambda), params_.min_trace);
    last_action_ = action;
    q_last_ = q_.value(tiles, action);  // recomputed: the update may have moved it
    set_traces(tiles, action);
  }

  constexpr void update(Weight delta) noexcept {
    if (one_step_) {
      // The traces would be one on each distinct last tile of the last action: the same step for each, once
      // per distinct tile (a tile hashed twice in one state has one replacing trace).
      if (!traced_) return;
      const Weight step = mul<Weight>(delta, alpha_one_);
      if constexpr (NumActive == 1) {
        q_.add(last_action_, last_tiles_[0], step);
      } else {
        const std::size_t action = last_action_;  // a local: the stores to the table cannot alias it
        for (std::uint32_t t : last_tiles_) {
          const std::uint32_t i = clamp_index(t);
          const std::uint32_t bit = std::uint32_t{1} << (i % 32);
          if ((seen_[i / 32] & bit) == 0) {
            seen_[i / 32] |= bit;
            q_.add(action, i, step);
          }
        }
        for (std::uint32_t t : last_tiles_) seen_[clamp_index(t) / 32] = 0;
      }
      return;
    }
    for (std::size_t i = 0; i < traces_.size(); ++i) {
      const auto& e = traces_[i];
      const Unit alpha_e = mul<Unit>(alpha_n_, e.value);
      q_.add(e.key / Memory, static_cast<std::uint32_t>(e.key % Memory), mul<Weight>(delta, alpha_e));
    }
  }

  /// The one-step path's trace list: the tiles themselves, deduplicated when the update reads them.
  constexpr void remember(const Tiles& tiles, std::size_t action) noexcept {
    traced_ = action < NumActions;
    last_tiles_ = tiles;
  }
  static constexpr std::uint32_t clamp_index(std::uint32_t t) noexcept {
    return t < Memory ? t : static_cast<std::uint32_t>(Memory - 1);
  }
  constexpr void set_traces(const Tiles& tiles, std::size_t action) noexcept {
    for (std::uint32_t t : tiles) {
      for (std::size_t a = 0; a < NumActions; ++a) {
        const auto key = static_cast<std::uint32_t>(a * Memory + clamp_index(t));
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
  Unit alpha_one_;  ///< alpha_n_ * e for e = 1, rounded as update() rounds it
  bool one_step_;
  bool traced_ = false;  ///< one-step path: last_tiles_ hold the traced state (set_traces() set some key)
  Table q_{};
  TraceList traces_{};
  Tiles last_tiles_{};
  std::array<std::uint32_t, (NumActive > 1 ? (Memory + 31) / 32 : 0)> seen_{};  ///< dedup bitmap, all zero between calls
  std::size_t last_action_ = 0;
  Weight q_last_{};
};

}  // namespace chatrl
