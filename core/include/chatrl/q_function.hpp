// SPDX-License-Identifier: MIT
// q_function.hpp: linear action values over tile features, Q(s, a) = sum of w[a][i] over the active tiles i.
// One weight table per action, NUM_ACTIONS x MEMORY entries of Weight, sized at compile time and zeroed
// at construction (zero initial Q, as in the keepaway framework and Sutton & Barto's Mountain Car).
// RAM: NUM_ACTIONS * MEMORY * sizeof(Weight) + 8 B. Cost of value(): NUM_ACTIVE loads and saturating adds; values()
// walks the tiles once for all actions, so the actions' add chains overlap. For saturating Fixed weights the table
// keeps a bound on every |raw| it has held: while NUM_ACTIVE times that bound fits the Rep, no partial sum can
// saturate and the sums are plain integer adds (no clamp on the add chain), with the same result.
#pragma once

#include "chatrl/fixed.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <type_traits>
#include <utility>

namespace chatrl {

template <class Weight, std::size_t NumActions, std::size_t Memory>
class QFunction {
  static_assert(NumActions >= 1, "a Q-function needs at least one action");
  static_assert(Memory >= 1, "a Q-function needs at least one weight per action");

 public:
  using weight_type = Weight;
  static constexpr std::size_t NUM_ACTIONS = NumActions;
  static constexpr std::size_t MEMORY = Memory;

  /// Q(s, a) for the tiles of s; an index outside the table is clamped into it (hot paths are total).
  template <std::size_t N>
  constexpr Weight value(const std::array<std::uint32_t, N>& tiles, std::size_t action) const noexcept {
    const auto& w = weights_[clamp_action(action)];
    if constexpr (BOUNDED) {
      if (sums_fit(N)) {
        std::int32_t sum = 0;  // every partial sum within the Rep (sums_fit): 32-bit adds, also on a 32-bit core
        for (std::uint32_t t : tiles) sum += w[clamp_index(t)].raw();
        return Weight::from_raw(static_cast<typename Weight::rep>(sum));
      }
    }
    Weight sum{};
    for (std::uint32_t t : tiles) sum += w[clamp_index(t)];
    return sum;
  }

  /// All action values of s into out, equal to value(tiles, a) for each a: one pass over the tiles, each
  /// action's sum still in tile order (the adds saturate, so the order is part of the result).
  template <std::size_t N>
  constexpr void values(const std::array<std::uint32_t, N>& tiles, std::array<Weight, NumActions>& out) const noexcept {
    if constexpr (BOUNDED) {
      if (sums_fit(N)) {
        std::array<std::int32_t, NumActions> sum{};
        for (std::uint32_t t : tiles) {
          const std::uint32_t i = clamp_index(t);
          for (std::size_t a = 0; a < NumActions; ++a) sum[a] += weights_[a][i].raw();
        }
        for (std::size_t a = 0; a < NumActions; ++a) out[a] = Weight::from_raw(static_cast<typename Weight::rep>(sum[a]));
        return;
      }
    }
    std::array<Weight, NumActions> sum{};
    for (std::uint32_t t : tiles) {
      const std::uint32_t i = clamp_index(t);
      for (std::size_t a = 0; a < NumActions; ++a) sum[a] += weights_[a][i];
    }
    out = sum;
  }

  constexpr Weight weight(std::size_t action, std::uint32_t index) const noexcept {
    return weights_[clamp_action(action)][clamp_index(index)];
  }
  [[gnu::always_inline]] constexpr void add(std::size_t action, std::uint32_t index, Weight delta) noexcept {
    auto& w = weights_[clamp_action(action)][clamp_index(index)];
    w += delta;
    widen(w);
  }
  constexpr void set(std::size_t action, std::uint32_t index, Weight v) noexcept {
    auto& w = weights_[clamp_action(action)][clamp_index(index)];
    w = v;
    widen(w);
  }
  constexpr void clear() noexcept {
    for (auto& row : weights_)
      for (auto& w : row) w = Weight{};
    bound_ = 0;
  }

  /// The weight table, action-major, for export and checksums.
  constexpr const std::array<std::array<Weight, Memory>, NumActions>& table() const noexcept { return weights_; }

 private:
  static constexpr std::size_t clamp_action(std::size_t a) noexcept { return a < NumActions ? a : NumActions - 1; }
  static constexpr std::uint32_t clamp_index(std::uint32_t i) noexcept {
    return i < Memory ? i : static_cast<std::uint32_t>(Memory - 1);
  }

  /// Saturating Fixed weights: the sums take the plain-add path when no partial sum can reach the clamp.
  static constexpr bool BOUNDED = is_saturating_fixed_v<Weight>;
  /// A sum of n weights, each |raw| <= bound_, has every partial sum within [-max, max] (Rep's min is -max - 1):
  /// each saturating add then returns its exact sum, and the plain adds give the same value.
  constexpr bool sums_fit(std::size_t n) const noexcept {
    if constexpr (BOUNDED) {
      constexpr std::int64_t REP_MAX = std::numeric_limits<typename Weight::rep>::max();
      return n <= static_cast<std::size_t>(REP_MAX) && bound_ * static_cast<std::int64_t>(n) <= REP_MAX;
    } else {
      return false;
    }
  }
  [[gnu::always_inline]] constexpr void widen(Weight w) noexcept {
    if constexpr (BOUNDED) {
      // |raw| in 32 bits (the Rep has at most 32): one compare with the bound's low word on a 32-bit core
      const auto r = static_cast<std::uint32_t>(w.raw());
      const std::uint32_t m = w.raw() < 0 ? 0u - r : r;
      if (m > bound_) bound_ = m;
    }
  }

  std::array<std::array<Weight, Memory>, NumActions> weights_{};
  std::int64_t bound_ = 0;  ///< saturating Fixed: at least every |raw| the table holds (0 otherwise, unused)
};

/// A QFunction several learners update together (the keepaway framework's "hive mind": its keepers'
/// LinearSarsaAgents on one weight table in shared memory): the QFunction interface a LinearLearner uses,
/// forwarded to a table the owner keeps alive. Not a copy: every learner holding one sees every update.
template <class Q>
class SharedQ {
 public:
  using weight_type = typename Q::weight_type;
  using table_type = Q;
  static constexpr std::size_t NUM_ACTIONS = Q::NUM_ACTIONS;
  static constexpr std::size_t MEMORY = Q::MEMORY;

  constexpr explicit SharedQ(Q& q) noexcept : q_(&q) {}

  template <std::size_t N>
  constexpr weight_type value(const std::array<std::uint32_t, N>& tiles, std::size_t action) const noexcept {
    return q_->value(tiles, action);
  }
  template <std::size_t N>
  constexpr void values(const std::array<std::uint32_t, N>& tiles,
                        std::array<weight_type, NUM_ACTIONS>& out) const noexcept {
    q_->values(tiles, out);
  }
  constexpr weight_type weight(std::size_t action, std::uint32_t index) const noexcept {
    return q_->weight(action, index);
  }
  constexpr void add(std::size_t action, std::uint32_t index, weight_type delta) noexcept { q_->add(action, index, delta); }
  constexpr void set(std::size_t action, std::uint32_t index, weight_type v) noexcept { q_->set(action, index, v); }
  constexpr auto table() const noexcept -> decltype(std::declval<const Q&>().table()) { return q_->table(); }
  /// The shared table itself.
  constexpr const Q& shared() const noexcept { return *q_; }

 private:
  Q* q_;
};

}  // namespace chatrl
