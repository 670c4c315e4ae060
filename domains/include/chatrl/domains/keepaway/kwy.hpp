// SPDX-License-Identifier: MIT
// keepaway/kwy.hpp: the framework's episode log (.kwy; rcssserver logger.cpp writeKeepawayLog, KA
// tools/example.kwy): a '#' header naming the team and region sizes, then one line per episode "episode\tstart\tend\tduration\t{o|t}\n" in
// cycles, so the framework's winsum/hist tools read chatrl's logs. Formatting writes into a caller buffer
// (no heap, no stdio): same records -> byte-identical text on every target.
#pragma once

#include "chatrl/domains/keepaway/sim.hpp"
#include "chatrl/domains/keepaway/state.hpp"

#include <array>
#include <cstddef>
#include <cstdint>

namespace chatrl::domains::keepaway {

/// Longest line: four 10-digit numbers (plus signs), four tabs, the cause and a newline.
inline constexpr std::size_t KWY_LINE_MAX = 64;

namespace detail {
/// The .kwy header of team T: "# Keepers: N", "# Takers:  M", "# Region:  L x L", then the field descriptions.
template <class T>
struct KwyHeader {
  static constexpr const char FIELDS[] =
      "#\n"
      "# Description of Fields:\n"
      "# 1) Episode number\n"
      "# 2) Start time in simulator steps (100ms)\n"
      "# 3) End time in simulator steps (100ms)\n"
      "# 4) Duration in simulator steps (100ms)\n"
      "# 5) (o)ut of bounds / (t)aken away\n"
      "#\n";
  static constexpr std::size_t CAPACITY = 64 + sizeof FIELDS;
  static constexpr std::array<char, CAPACITY> make() noexcept {
    std::array<char, CAPACITY> out{};
    std::size_t n = 0;
    auto put = [&](const char* text) {
      for (std::size_t i = 0; text[i] != '\0' && n + 1 < CAPACITY; ++i) out[n++] = text[i];
    };
    auto put_num = [&](int v) {
      char digits[4] = {};
      std::size_t k = 0;
      do {
        digits[k++] = static_cast<char>('0' + v % 10);
        v /= 10;
      } while (v != 0 && k < sizeof digits);
      while (k > 0 && n + 1 < CAPACITY) out[n++] = digits[--k];
    };
    put("# Keepers: ");
    put_num(T::NUM_KEEPERS);
    put("\n# Takers:  ");
    put_num(T::NUM_TAKERS);
    put("\n# Region:  ");
    put_num(T::REGION_M);
    put(" x ");
    put_num(T::REGION_M);
    put("\n");
    put(FIELDS);
    return out;
  }
  static constexpr std::array<char, CAPACITY> TEXT = make();
};
}  // namespace detail

/// The .kwy header of team T as a NUL-terminated string (rcssserver writeKeepawayLog's header).
template <class T = Team3v2>
constexpr const char* kwy_header() noexcept {
  return detail::KwyHeader<T>::TEXT.data();
}

/// The 3v2 header.
inline constexpr const char* KWY_HEADER = detail::KwyHeader<Team3v2>::TEXT.data();

namespace detail {
/// Appends the decimal digits of v at out[n..]; returns the new length (bounded by cap).
constexpr std::size_t put_int(char* out, std::size_t n, std::size_t cap, std::int64_t v) noexcept {
  char digits[24] = {};
  std::size_t k = 0;
  const bool neg = v < 0;
  std::uint64_t u = neg ? std::uint64_t{0} - static_cast<std::uint64_t>(v) : static_cast<std::uint64_t>(v);
  do {
    digits[k++] = static_cast<char>('0' + static_cast<int>(u % 10));
    u /= 10;
  } while (u != 0 && k < sizeof(digits));
  if (neg && n < cap) out[n++] = '-';
  while (k > 0 && n < cap) out[n++] = digits[--k];
  return n;
}
}  // namespace detail

/// Formats one episode line into out (capacity cap >= KWY_LINE_MAX); returns its length, no terminator.
constexpr std::size_t format_kwy_line(const EpisodeRecord& r, char* out, std::size_t cap) noexcept {
  std::size_t n = 0;
  n = detail::put_int(out, n, cap, r.episode);
  if (n < cap) out[n++] = '\t';
  n = detail::put_int(out, n, cap, r.start);
  if (n < cap) out[n++] = '\t';
  n = detail::put_int(out, n, cap, r.end);
  if (n < cap) out[n++] = '\t';
  n = detail::put_int(out, n, cap, r.duration());
  if (n < cap) out[n++] = '\t';
  if (n < cap) out[n++] = end_code(r.cause);
  if (n < cap) out[n++] = '\n';
  return n;
}

}  // namespace chatrl::domains::keepaway
