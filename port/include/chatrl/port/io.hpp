// SPDX-License-Identifier: MIT
// io.hpp: the whole platform interface a chatrl program needs: write bytes to the console, exit with a status,
// and mark an instruction-counting window. One header, two implementations chosen by CMake (chatrl::port):
// port/host/io.cpp (fwrite to stdout) and port/mcu/io.cpp (raw Arm semihosting, `bkpt 0xab`). No heap, no
// exceptions, no printf: newlib-nano's printf reaches malloc, and the MCU link fails on any heap use.
// The formatting helpers below are header-only and constexpr (checked by static_assert on every target): print_*
// format into a 20-byte stack buffer, and Line builds a whole line (LINE_CAPACITY bytes) for one write() call,
// which on the MCU is one semihosting trap. No 64-bit division: Cortex-M0/M3/M4 have none in hardware.
#pragma once

#include <cstddef>
#include <cstdint>

namespace chatrl::port {

/// Writes n bytes to the console (host stdout; on the MCU the semihosting console). Never fails visibly.
void write(const char* data, std::size_t n) noexcept;

/// Flushes the console and ends the program with status `code` (0..255; on QEMU the process exit status).
[[noreturn]] void exit(int code) noexcept;

/// Decimal digits of a 64-bit value, sign included: 20 for INT64_MIN, 20 for UINT64_MAX.
inline constexpr std::size_t MAX_DECIMAL_DIGITS = 20;

namespace detail {

/// value / 10, and value % 10 into `remainder`, by long division over 16-bit limbs: only 32-bit divisions, so a
/// Cortex-M program that prints 64-bit numbers does not link libgcc's __udivmoddi4 (700 bytes of flash).
constexpr std::uint64_t div10(std::uint64_t value, std::uint32_t& remainder) noexcept {
  std::uint64_t quotient = 0;
  std::uint32_t r = 0;
  for (int shift = 48; shift >= 0; shift -= 16) {
    const std::uint32_t limb = (r << 16) | static_cast<std::uint32_t>((value >> shift) & 0xFFFFU);  // < 10 * 2^16
    quotient |= static_cast<std::uint64_t>(limb / 10U) << shift;
    r = limb % 10U;
  }
  remainder = r;
  return quotient;
}

}  // namespace detail

/// Writes `value` in decimal into `out` (no terminator) and returns the number of characters written.
constexpr std::size_t format_uint(std::uint64_t value, char (&out)[MAX_DECIMAL_DIGITS]) noexcept {
  char reversed[MAX_DECIMAL_DIGITS] = {};
  std::size_t n = 0;
  do {  // do/while: zero prints as "0"
    std::uint32_t digit = 0;
    if (value <= 0xFFFFFFFFU) {  // the common case: one hardware udiv per digit
      const auto v32 = static_cast<std::uint32_t>(value);
      digit = v32 % 10U;
      value = v32 / 10U;
    } else {
      value = detail::div10(value, digit);
    }
    reversed[n++] = static_cast<char>('0' + static_cast<int>(digit));
  } while (value != 0U && n < MAX_DECIMAL_DIGITS);
  for (std::size_t i = 0; i < n; ++i) out[i] = reversed[n - 1 - i];
  return n;
}

/// Signed variant of format_uint; INT64_MIN is handled without overflow (magnitude taken in unsigned).
constexpr std::size_t format_int(std::int64_t value, char (&out)[MAX_DECIMAL_DIGITS]) noexcept {
  if (value >= 0) return format_uint(static_cast<std::uint64_t>(value), out);
  const std::uint64_t magnitude = std::uint64_t{0} - static_cast<std::uint64_t>(value);
  char digits[MAX_DECIMAL_DIGITS] = {};
  const std::size_t n = format_uint(magnitude, digits);  // at most 19 digits: INT64_MIN is 9.2e18
  out[0] = '-';
  for (std::size_t i = 0; i < n && i + 1 < MAX_DECIMAL_DIGITS; ++i) out[i + 1] = digits[i];
  return n + 1;
}

namespace detail {

constexpr bool formats_as(std::int64_t value, const char* text) noexcept {
  char digits[MAX_DECIMAL_DIGITS] = {};
  const std::size_t n = format_int(value, digits);
  for (std::size_t i = 0; i < n; ++i)
    if (text[i] != digits[i]) return false;
  return text[n] == '\0';
}
static_assert(formats_as(0, "0") && formats_as(-1, "-1") && formats_as(4294967296LL, "4294967296"),
              "format_int: zero, sign and the 32-bit boundary (where the limb division takes over)");
static_assert(formats_as(-9223372036854775807LL - 1, "-9223372036854775808"),
              "format_int: INT64_MIN, whose magnitude only fits in unsigned");

}  // namespace detail

/// Length of a NUL-terminated string (constexpr, no <cstring>).
constexpr std::size_t text_length(const char* text) noexcept {
  std::size_t n = 0;
  while (text[n] != '\0') ++n;
  return n;
}

/// Writes a NUL-terminated string.
inline void print(const char* text) noexcept { write(text, text_length(text)); }

/// Writes a signed integer in decimal.
inline void print_int(std::int64_t value) noexcept {
  char digits[MAX_DECIMAL_DIGITS] = {};
  write(digits, format_int(value, digits));
}

/// Writes an unsigned integer in decimal.
inline void print_uint(std::uint64_t value) noexcept {
  char digits[MAX_DECIMAL_DIGITS] = {};
  write(digits, format_uint(value, digits));
}

/// One output line assembled on the stack and written with a single write(); text past the capacity is dropped
/// (and the line ends "...") rather than overflowing. Usage: `Line{}.text("steps ").uint(n).end();`
class Line {
public:
  static constexpr std::size_t LINE_CAPACITY = 128;

  /// Appends a NUL-terminated string.
  constexpr Line& text(const char* s) noexcept {
    for (std::size_t i = 0; s[i] != '\0'; ++i) put(s[i]);
    return *this;
  }
  /// Appends a signed integer in decimal.
  constexpr Line& sint(std::int64_t value) noexcept {
    char digits[MAX_DECIMAL_DIGITS] = {};
    return append(digits, format_int(value, digits));
  }
  /// Appends an unsigned integer in decimal.
  constexpr Line& uint(std::uint64_t value) noexcept {
    char digits[MAX_DECIMAL_DIGITS] = {};
    return append(digits, format_uint(value, digits));
  }
  /// Characters so far (without the newline end() adds).
  constexpr std::size_t size() const noexcept { return size_; }
  constexpr const char* data() const noexcept { return buffer_; }
  /// Appends '\n' and writes the line.
  void end() noexcept {
    if (truncated_) {
      size_ = LINE_CAPACITY - 4;
      append("...", 3);
    }
    buffer_[size_++] = '\n';  // the last byte is reserved for it
    write(buffer_, size_);
  }

private:
  constexpr void put(char c) noexcept {
    if (size_ + 1 < LINE_CAPACITY) {
      buffer_[size_++] = c;
    } else {
      truncated_ = true;
    }
  }
  constexpr Line& append(const char* s, std::size_t n) noexcept {
    for (std::size_t i = 0; i < n; ++i) put(s[i]);
    return *this;
  }

  char buffer_[LINE_CAPACITY] = {};
  std::size_t size_ = 0;
  bool truncated_ = false;
};

/// Makes the compiler treat `value` as read and written here, so a computation measured between
/// chatrl_bench_begin() and chatrl_bench_end() is neither deleted nor moved out of the window.
template <class T>
inline void do_not_optimize(T& value) noexcept {
  __asm__ volatile("" : : "r"(&value) : "memory");
}

}  // namespace chatrl::port

extern "C" {
/// Empty, never-inlined markers: an instruction-counting QEMU plugin (port/tools/insncount.c) counts the
/// instructions executed between entering chatrl_bench_begin and entering chatrl_bench_end. On the host they
/// are no-ops. Both are defined in the port implementation, so a call can never be optimized away.
void chatrl_bench_begin(void) noexcept;
void chatrl_bench_end(void) noexcept;
}

namespace chatrl::port {

/// Runs `call` inside one instruction-counting window, announced by a "bench <label>" line: bench/mcu/insn-count.sh
/// pairs the i-th label with the i-th window. The bench programs (port/demos/*_bench.cpp) share it.
template <class Call>
void measure(const char* label, Call&& call) noexcept {
  Line{}.text("bench ").text(label).end();
  chatrl_bench_begin();
  call();
  chatrl_bench_end();
}

}  // namespace chatrl::port
