// SPDX-License-Identifier: MIT
// traces.hpp: bounded replacing eligibility traces (Singh & Sutton 1996) for linear SARSA(lambda). A trace is
// (key, value) with key = action * MEMORY + tile index; at most Capacity are non-zero at once. A reverse
// index (one slot number per key) makes set/erase O(1). When the list is full, set() evicts the entry with
// the smallest trace (ties: the lowest slot) and counts the eviction; decay() drops traces below min_trace.
// RAM: Capacity * (4 + sizeof(Trace)) + NumKeys * sizeof(slot) bytes; slot is uint16 below 65535 entries.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <type_traits>

namespace chatrl {

template <class Trace, std::size_t Capacity, std::size_t NumKeys>
class Traces {
  static_assert(Capacity >= 1, "a trace list needs room for at least one trace");
  static_assert(NumKeys <= std::numeric_limits<std::uint32_t>::max(), "trace keys are uint32");

 public:
  using Slot = std::conditional_t<(Capacity < 0xFFFFU), std::uint16_t, std::uint32_t>;
  static constexpr Slot NONE = std::numeric_limits<Slot>::max();
  static constexpr std::size_t CAPACITY = Capacity;
  struct Entry {
    std::uint32_t key;
    Trace value;
  };

  constexpr Traces() noexcept {
    for (auto& s : slot_) s = NONE;
  }

  constexpr std::size_t size() const noexcept { return count_; }
  constexpr std::uint32_t evictions() const noexcept { return evictions_; }
  constexpr const Entry& operator[](std::size_t i) const noexcept { return entries_[i < count_ ? i : 0]; }

  constexpr void clear() noexcept {
    for (std::size_t i = 0; i < count_; ++i) slot_[entries_[i].key] = NONE;
    count_ = 0;
  }

  /// The trace of key, or zero.
  constexpr Trace get(std::uint32_t key) const noexcept {
    if (key >= NumKeys || slot_[key] == NONE) return Trace{};
    return entries_[slot_[key]].value;
  }

  /// Replacing trace: e(key) = value. A key outside [0, NumKeys) is ignored.
  constexpr void set(std::uint32_t key, Trace value) noexcept {
    if (key >= NumKeys) return;
    if (slot_[key] != NONE) {
      entries_[slot_[key]].value = value;
      return;
    }
    if (count_ == Capacity) {
      remove_at(smallest());
      ++evictions_;
    }
    entries_[count_] = Entry{key, value};
    slot_[key] = static_cast<Slot>(count_);
    ++count_;
  }

  constexpr void erase(std::uint32_t key) noexcept {
    if (key < NumKeys && slot_[key] != NONE) remove_at(slot_[key]);
  }

  /// e <- e * factor for every trace, dropping those that fall below min_trace.
  constexpr void decay(Trace factor, Trace min_trace) noexcept {
    std::size_t i = 0;
    while (i < count_) {
      entries_[i].value = entries_[i].value * factor;
      if (entries_[i].value < min_trace) {
        remove_at(i);  // moves the last entry into i: look at i again
      } else {
        ++i;
      }
    }
  }

 private:
  constexpr std::size_t smallest() const noexcept {
    std::size_t best = 0;
    for (std::size_t i = 1; i < count_; ++i)
      if (entries_[i].value < entries_[best].value) best = i;
    return best;
  }
  constexpr void remove_at(std::size_t i) noexcept {
    if (i >= count_) return;  // never taken (callers pass a live slot); it lets GCC see that count_ > 0 below
    slot_[entries_[i].key] = NONE;
    --count_;
    if (i != count_) {
      entries_[i] = entries_[count_];
      slot_[entries_[i].key] = static_cast<Slot>(i);
    }
  }

  std::array<Entry, Capacity> entries_{};
  std::array<Slot, NumKeys> slot_{};
  std::size_t count_ = 0;
  std::uint32_t evictions_ = 0;
};

}  // namespace chatrl
