// SPDX-License-Identifier: MIT
// q_function.hpp: linear action values over tile features, Q(s, a) = sum of w[a][i] over the active tiles i.
// One weight table per action, NUM_ACTIONS x MEMORY entries of Weight, sized at compile time and zeroed
// at construction (zero initial Q, as in the keepaway framework and Sutton & Barto's Mountain Car).
// RAM: NUM_ACTIONS * MEMORY * sizeof(Weight). Cost of value(): NUM_ACTIVE loads and saturating adds; values()
// walks the tiles once for all actions, so the actions' add chains overlap.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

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
    Weight sum{};
    for (std::uint32_t t : tiles) sum += w[clamp_index(t)];
    return sum;
  }

  /// All action values of s into out, equal to value(tiles, a) for each a: one pass over the tiles, each
  /// action's sum still in tile order (the adds saturate, so the order is part of the result).
  template <std::size_t N>
  constexpr void values(const std::array<std::uint32_t, N>& tiles, std::array<Weight, NumActions>& out) const noexcept {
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
  constexpr void add(std::size_t action, std::uint32_t index, Weight delta) noexcept {
    auto& w = weights_[clamp_action(action)][clamp_index(index)];
    w += delta;
  }
  constexpr void set(std::size_t action, std::uint32_t index, Weight v) noexcept {
    weights_[clamp_action(action)][clamp_index(index)] = v;
  }
  constexpr void clear() noexcept {
    for (auto& row : weights_)
      for (auto& w : row) w = Weight{};
  }

  /// The weight table, action-major, for export and checksums.
  constexpr const std::array<std::array<Weight, Memory>, NumActions>& table() const noexcept { return weights_; }

 private:
  static constexpr std::size_t clamp_action(std::size_t a) noexcept { return a < NumActions ? a : NumActions - 1; }
  static constexpr std::uint32_t clamp_index(std::uint32_t i) noexcept {
    return i < Memory ? i : static_cast<std::uint32_t>(Memory - 1);
  }

  std::array<std::array<Weight, Memory>, NumActions> weights_{};
};

}  // namespace chatrl
