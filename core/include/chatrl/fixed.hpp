// SPDX-License-Identifier: MIT
// fixed.hpp: the Q-format number Fixed<Rep, FracBits, Overflow, Rounding>. A value is raw / 2^FracBits
// held in a signed Rep of at most 32 bits; every product and quotient is formed in int64_t and then
// rounded (round_nearest: half away from zero; truncate: toward -inf) and narrowed (saturate, the
// default, or wrap, two's complement). No operation has undefined behaviour: overflow saturates or
// wraps, division by zero saturates toward the dividend's sign (0/0 = 0), NaN converts to 0.
// Cost: an add is one integer add and an overflow branch (saturate) or a clamp (wrap); a multiply one 32x32->64
// multiply, a rounding shift and a clamp.
#pragma once

#include <cstdint>
#include <limits>
#include <type_traits>

namespace chatrl {

/// Overflow policies: saturate clamps to [min, max]; wrap keeps the low bits (two's complement).
struct saturate {};
struct wrap {};
/// Rounding policies for products, quotients and conversions: to nearest (ties away from zero) or floor.
struct round_nearest {};
struct truncate {};

namespace detail {

template <class Rep, class Overflow>
[[gnu::always_inline]] constexpr Rep narrow(std::int64_t v) noexcept {
  if constexpr (std::is_same_v<Overflow, saturate>) {
    if (v > std::numeric_limits<Rep>::max()) return std::numeric_limits<Rep>::max();
    if (v < std::numeric_limits<Rep>::min()) return std::numeric_limits<Rep>::min();
    return static_cast<Rep>(v);
  } else {
    static_assert(std::is_same_v<Overflow, wrap>, "Overflow must be chatrl::saturate or chatrl::wrap");
    using U = std::make_unsigned_t<Rep>;
    const U bits = static_cast<U>(static_cast<std::uint64_t>(v));
    // Two's complement reinterpretation without implementation-defined narrowing.
    constexpr U sign = static_cast<U>(U{1} << (std::numeric_limits<U>::digits - 1));
    return (bits & sign) ? static_cast<Rep>(-static_cast<std::int64_t>(static_cast<U>(~bits)) - 1)
                         : static_cast<Rep>(bits);
  }
}

/// v / 2^shift with the rounding policy; shift in [0, 62]. Right shifts of negative int64 are arithmetic on
/// every compiler chatrl supports (and defined so from C++20).
template <class Rounding>
constexpr std::int64_t shift_round(std::int64_t v, int shift) noexcept {
  if (shift <= 0) return v;
  if constexpr (std::is_same_v<Rounding, round_nearest>) {
    const std::int64_t half = std::int64_t{1} << (shift - 1);
    // round before the shift: >> floors, and that bias drains weights over 1e8 updates. Ties away from zero,
    // branch-free: for v < 0, -floor((-v + half) / 2^shift) = floor((v + half - 1) / 2^shift) (as -floor(x) =
    // floor(-x + 1 - 2^-shift) on multiples of 2^-shift), and v >> 63 is that -1 (0 for v >= 0).
    return (v + half + (v >> 63)) >> shift;
  } else {
    static_assert(std::is_same_v<Rounding, truncate>, "Rounding must be chatrl::round_nearest or chatrl::truncate");
    return v >> shift;
  }
}

/// c ? -v : v by a mask, for a condition that is data (a quotient's sign): GCC compiles the ternary to a branch,
/// which mispredicts about half the time on such conditions. The same value as the ternary.
[[gnu::always_inline]] constexpr std::int64_t negate_if(bool c, std::int64_t v) noexcept {
  const std::int64_t m = -static_cast<std::int64_t>(c);
  return (v ^ m) - m;  // v for m = 0, ~v + 1 = -v for m = -1 (v > INT64_MIN)
}

/// Rounded integer quotient n / d, d != 0.
template <class Rounding>
constexpr std::int64_t div_round(std::int64_t n, std::int64_t d) noexcept {
  if constexpr (std::is_same_v<Rounding, round_nearest>) {
    const bool neg = (n < 0) != (d < 0);
    const std::uint64_t un = n < 0 ? std::uint64_t{0} - static_cast<std::uint64_t>(n) : static_cast<std::uint64_t>(n);
    const std::uint64_t ud = d < 0 ? std::uint64_t{0} - static_cast<std::uint64_t>(d) : static_cast<std::uint64_t>(d);
    const std::uint64_t q = (un + ud / 2) / ud;
    return negate_if(neg, static_cast<std::int64_t>(q));  // without a branch: +3 % Keepaway steps a second
  } else {
    std::int64_t q = n / d;
    if ((n % d != 0) && ((n < 0) != (d < 0))) --q;  // floor
    return q;
  }
}

}  // namespace detail

template <class Rep, int FracBits, class Overflow = saturate, class Rounding = round_nearest>
class Fixed {
  static_assert(std::is_signed_v<Rep> && std::is_integral_v<Rep>,
                "Fixed needs a signed integer Rep: Q values and TD errors go negative");
  static_assert(sizeof(Rep) <= 4, "Fixed forms products in int64_t, so Rep holds at most 32 bits");
  static_assert(FracBits >= 0 && FracBits < std::numeric_limits<Rep>::digits,
                "FracBits must leave at least the sign bit to Rep");

 public:
  using rep = Rep;
  using overflow = Overflow;
  using rounding = Rounding;
  static constexpr int FRAC_BITS = FracBits;
  static constexpr int INT_BITS = std::numeric_limits<Rep>::digits - FracBits;  // excluding the sign
  static constexpr std::int64_t ONE_RAW = std::int64_t{1} << FracBits;

  constexpr Fixed() noexcept = default;

  [[gnu::always_inline]] static constexpr Fixed from_raw(Rep raw) noexcept { return Fixed(raw, raw_tag{}); }
  /// Saturating (or wrapping) conversion from a 64-bit integer value.
  [[gnu::always_inline]] static constexpr Fixed from_wide_raw(std::int64_t raw) noexcept {
    return from_raw(detail::narrow<Rep, Overflow>(raw));
  }
  static constexpr Fixed from_int(std::int64_t v) noexcept {
    constexpr std::int64_t lim = std::int64_t{1} << (62 - FracBits);  // keeps v << FracBits in int64
    if (v >= lim) return max();
    if (v <= -lim) return min();
    return from_wide_raw(v * ONE_RAW);
  }
  /// num / den, rounded; den == 0 saturates toward the sign of num (0/0 is 0). Integer only: use it for
  /// constants on the MCU path.
  static constexpr Fixed from_ratio(std::int64_t num, std::int64_t den) noexcept {
    if (den == 0) return num > 0 ? max() : (num < 0 ? min() : Fixed{});
    constexpr std::int64_t lim = std::int64_t{1} << (62 - FracBits);
    if (num >= lim || num <= -lim) return from_wide_raw(detail::div_round<Rounding>(num, den) * ONE_RAW);
    return from_wide_raw(detail::div_round<Rounding>(num * ONE_RAW, den));
  }
  /// From a double: rounded, saturated; NaN gives 0. constexpr, so a literal costs no float code on the MCU
  /// when used in a constant expression (constexpr variable, template argument).
  static constexpr Fixed from_double(double v) noexcept {
    if (!(v == v)) return Fixed{};  // NaN
    const double scaled = v * static_cast<double>(ONE_RAW);
    // Out-of-range doubles (and +-Inf) saturate under either policy: wrapping a double has no useful meaning.
    if (scaled >= static_cast<double>(std::numeric_limits<Rep>::max())) return max();
    if (scaled <= static_cast<double>(std::numeric_limits<Rep>::min())) return min();
    if constexpr (std::is_same_v<Rounding, round_nearest>) {
      const double r = scaled >= 0 ? scaled + 0.5 : scaled - 0.5;
      return from_raw(static_cast<Rep>(static_cast<std::int64_t>(r)));  // truncation toward zero after +-0.5
    } else {
      const auto t = static_cast<std::int64_t>(scaled);
      return from_raw(static_cast<Rep>(static_cast<double>(t) > scaled ? t - 1 : t));
    }
  }

  static constexpr Fixed max() noexcept { return from_raw(std::numeric_limits<Rep>::max()); }
  static constexpr Fixed min() noexcept { return from_raw(std::numeric_limits<Rep>::min()); }
  static constexpr Fixed lsb() noexcept { return from_raw(Rep{1}); }
  static constexpr Fixed zero() noexcept { return Fixed{}; }
  static constexpr Fixed one() noexcept { return from_int(1); }

  constexpr Rep raw() const noexcept { return raw_; }
  /// Floor of the value (toward -inf).
  constexpr std::int32_t to_int() const noexcept { return static_cast<std::int32_t>(raw_ >> FracBits); }
  /// Nearest integer, ties away from zero.
  constexpr std::int32_t round_to_int() const noexcept {
    return static_cast<std::int32_t>(detail::shift_round<round_nearest>(raw_, FracBits));
  }
  /// Host-side view; exact for every value.
  constexpr double to_double() const noexcept { return static_cast<double>(raw_) / static_cast<double>(ONE_RAW); }

  /// Conversion from another format, rounded and saturated.
  template <class R2, int F2, class O2, class Rd2>
  static constexpr Fixed from(Fixed<R2, F2, O2, Rd2> other) noexcept {
    const std::int64_t r = other.raw();
    if constexpr (F2 >= FracBits) {
      return from_wide_raw(detail::shift_round<Rounding>(r, F2 - FracBits));
    } else {
      return from_wide_raw(r * (std::int64_t{1} << (FracBits - F2)));
    }
  }

  /// Saturating: the Rep's own add with an overflow test (one add and a branch, also on a 32-bit core), which
  /// overflows exactly when the exact sum is outside the Rep, above it iff b > 0. Wrapping: the low bits.
  [[gnu::always_inline]] friend constexpr Fixed operator+(Fixed a, Fixed b) noexcept {
    if constexpr (std::is_same_v<Overflow, saturate>) {
      Rep r{};
      if (__builtin_add_overflow(a.raw_, b.raw_, &r)) return b.raw_ > 0 ? max() : min();
      return from_raw(r);
    } else {
      return from_wide_raw(std::int64_t{a.raw_} + std::int64_t{b.raw_});
    }
  }
  /// As operator+: the exact difference is above the Rep iff b < 0.
  [[gnu::always_inline]] friend constexpr Fixed operator-(Fixed a, Fixed b) noexcept {
    if constexpr (std::is_same_v<Overflow, saturate>) {
      Rep r{};
      if (__builtin_sub_overflow(a.raw_, b.raw_, &r)) return b.raw_ < 0 ? max() : min();
      return from_raw(r);
    } else {
      return from_wide_raw(std::int64_t{a.raw_} - std::int64_t{b.raw_});
    }
  }
  friend constexpr Fixed operator-(Fixed a) noexcept { return from_wide_raw(-std::int64_t{a.raw_}); }
  friend constexpr Fixed operator*(Fixed a, Fixed b) noexcept {
    return from_wide_raw(detail::shift_round<Rounding>(std::int64_t{a.raw_} * std::int64_t{b.raw_}, FracBits));
  }
  friend constexpr Fixed operator/(Fixed a, Fixed b) noexcept {
    if (b.raw_ == 0) return a.raw_ > 0 ? max() : (a.raw_ < 0 ? min() : Fixed{});
    return from_wide_raw(detail::div_round<Rounding>(std::int64_t{a.raw_} * ONE_RAW, std::int64_t{b.raw_}));
  }
  /// Multiply by an integer (exact before narrowing).
  friend constexpr Fixed operator*(Fixed a, std::int32_t k) noexcept {
    return from_wide_raw(std::int64_t{a.raw_} * std::int64_t{k});
  }
  /// Divide by a non-zero integer, rounded; k == 0 saturates like operator/.
  friend constexpr Fixed operator/(Fixed a, std::int32_t k) noexcept {
    if (k == 0) return a.raw_ > 0 ? max() : (a.raw_ < 0 ? min() : Fixed{});
    return from_wide_raw(detail::div_round<Rounding>(a.raw_, k));
  }
  [[gnu::always_inline]] constexpr Fixed& operator+=(Fixed b) noexcept { return *this = *this + b; }
  [[gnu::always_inline]] constexpr Fixed& operator-=(Fixed b) noexcept { return *this = *this - b; }
  constexpr Fixed& operator*=(Fixed b) noexcept { return *this = *this * b; }
  constexpr Fixed& operator/=(Fixed b) noexcept { return *this = *this / b; }

  friend constexpr bool operator==(Fixed a, Fixed b) noexcept { return a.raw_ == b.raw_; }
  friend constexpr bool operator!=(Fixed a, Fixed b) noexcept { return a.raw_ != b.raw_; }
  friend constexpr bool operator<(Fixed a, Fixed b) noexcept { return a.raw_ < b.raw_; }
  friend constexpr bool operator<=(Fixed a, Fixed b) noexcept { return a.raw_ <= b.raw_; }
  friend constexpr bool operator>(Fixed a, Fixed b) noexcept { return a.raw_ > b.raw_; }
  friend constexpr bool operator>=(Fixed a, Fixed b) noexcept { return a.raw_ >= b.raw_; }

 private:
  struct raw_tag {};
  constexpr Fixed(Rep raw, raw_tag) noexcept : raw_(raw) {}

  Rep raw_{};
};

/// The library's general-purpose format: range +-32768, resolution 1.5e-5.
using Q16_16 = Fixed<std::int32_t, 16>;
/// Higher-resolution format for values in [-128, 128): probabilities, confidences, traces.
using Q8_24 = Fixed<std::int32_t, 24>;

template <class T>
struct is_fixed : std::false_type {};
template <class R, int F, class O, class Rd>
struct is_fixed<Fixed<R, F, O, Rd>> : std::true_type {};
template <class T>
inline constexpr bool is_fixed_v = is_fixed<T>::value;

/// A Fixed format that saturates: the fast paths whose proofs need monotone narrowing (wrapping is not).
template <class T>
struct is_saturating_fixed : std::false_type {};
template <class R, int F, class Rd>
struct is_saturating_fixed<Fixed<R, F, saturate, Rd>> : std::true_type {};
template <class T>
inline constexpr bool is_saturating_fixed_v = is_saturating_fixed<T>::value;

/// The format a scalar type uses for quantities in [-2, 2): probabilities, step sizes, traces, discounts.
/// For Fixed it is Q1.30 (resolution 9.3e-10, so alpha / 416 tiles = 1.2e-4 keeps 17 significant bits);
/// host/real.hpp maps Real<T> to itself.
template <class S>
struct unit_format;
template <class R, int F, class O, class Rd>
struct unit_format<Fixed<R, F, O, Rd>> {
  using type = Fixed<std::int32_t, 30, O, Rd>;
};
template <class S>
using unit_t = typename unit_format<S>::type;

template <class R, int F, class O, class Rd>
constexpr Fixed<R, F, O, Rd> abs(Fixed<R, F, O, Rd> x) noexcept {
  return x.raw() < 0 ? -x : x;
}
template <class R, int F, class O, class Rd>
constexpr Fixed<R, F, O, Rd> min(Fixed<R, F, O, Rd> a, Fixed<R, F, O, Rd> b) noexcept {
  return b < a ? b : a;
}
template <class R, int F, class O, class Rd>
constexpr Fixed<R, F, O, Rd> max(Fixed<R, F, O, Rd> a, Fixed<R, F, O, Rd> b) noexcept {
  return a < b ? b : a;
}

/// Product of two numbers in any formats, rounded once into To (the mixed-format multiply, e.g. a Q16.16 TD
/// error times a Q1.30 step size). Both raw values fit in int32, so the exact product fits in int64.
template <class To, class Ra, int Fa, class Oa, class Rda, class Rb, int Fb, class Ob, class Rdb>
constexpr To mul(Fixed<Ra, Fa, Oa, Rda> a, Fixed<Rb, Fb, Ob, Rdb> b) noexcept {
  const std::int64_t p = std::int64_t{a.raw()} * std::int64_t{b.raw()};
  constexpr int shift = Fa + Fb - To::FRAC_BITS;
  if constexpr (shift >= 0) {
    return To::from_wide_raw(detail::shift_round<typename To::rounding>(p, shift));
  } else {
    return To::from_wide_raw(p * (std::int64_t{1} << (-shift)));
  }
}

/// Conversion between Fixed formats (rounded, saturated); Real's overload lives in host/real.hpp.
template <class To, class R, int F, class O, class Rd>
constexpr To convert(Fixed<R, F, O, Rd> x) noexcept {
  if constexpr (is_fixed_v<To>) {
    return To::from(x);
  } else {
    return To::from_double(x.to_double());
  }
}

}  // namespace chatrl
