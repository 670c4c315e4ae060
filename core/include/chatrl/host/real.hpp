// SPDX-License-Identifier: MIT
// host/real.hpp: the float reference. Real<T> has Fixed's interface over float or double, so every
// numeric template in core and domains instantiates with it, instance for instance, and tests compare
// the fixed build against it. Host-only (it uses <cmath>): core and the MCU path never include it.
// Conversions mirror Fixed: from_int, from_ratio, from_double, to_int (floor), round_to_int.
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>
#include <type_traits>

namespace chatrl {

template <class T>
class Real {
  static_assert(std::is_floating_point_v<T>, "Real is the floating-point reference: T is float or double");

 public:
  using value_type = T;
  constexpr Real() noexcept = default;

  static constexpr Real from_int(std::int64_t v) noexcept { return Real(static_cast<T>(v)); }
  static constexpr Real from_ratio(std::int64_t num, std::int64_t den) noexcept {
    if (den == 0) return num > 0 ? max() : (num < 0 ? min() : Real{});
    return Real(static_cast<T>(num) / static_cast<T>(den));
  }
  static constexpr Real from_double(double v) noexcept { return Real(static_cast<T>(v)); }
  static constexpr Real max() noexcept { return Real(std::numeric_limits<T>::max()); }
  static constexpr Real min() noexcept { return Real(std::numeric_limits<T>::lowest()); }
  static constexpr Real zero() noexcept { return Real{}; }
  static constexpr Real one() noexcept { return Real(T{1}); }

  constexpr T value() const noexcept { return v_; }
  constexpr double to_double() const noexcept { return static_cast<double>(v_); }
  std::int32_t to_int() const noexcept { return static_cast<std::int32_t>(std::floor(v_)); }
  std::int32_t round_to_int() const noexcept { return static_cast<std::int32_t>(std::round(v_)); }

  friend constexpr Real operator+(Real a, Real b) noexcept { return Real(a.v_ + b.v_); }
  friend constexpr Real operator-(Real a, Real b) noexcept { return Real(a.v_ - b.v_); }
  friend constexpr Real operator-(Real a) noexcept { return Real(-a.v_); }
  friend constexpr Real operator*(Real a, Real b) noexcept { return Real(a.v_ * b.v_); }
  friend constexpr Real operator/(Real a, Real b) noexcept { return Real(a.v_ / b.v_); }
  friend constexpr Real operator*(Real a, std::int32_t k) noexcept { return Real(a.v_ * static_cast<T>(k)); }
  friend constexpr Real operator/(Real a, std::int32_t k) noexcept { return Real(a.v_ / static_cast<T>(k)); }
  constexpr Real& operator+=(Real b) noexcept { return *this = *this + b; }
  constexpr Real& operator-=(Real b) noexcept { return *this = *this - b; }
  constexpr Real& operator*=(Real b) noexcept { return *this = *this * b; }
  constexpr Real& operator/=(Real b) noexcept { return *this = *this / b; }
  friend constexpr bool operator==(Real a, Real b) noexcept { return a.v_ == b.v_; }
  friend constexpr bool operator!=(Real a, Real b) noexcept { return a.v_ != b.v_; }
  friend constexpr bool operator<(Real a, Real b) noexcept { return a.v_ < b.v_; }
  friend constexpr bool operator<=(Real a, Real b) noexcept { return a.v_ <= b.v_; }
  friend constexpr bool operator>(Real a, Real b) noexcept { return a.v_ > b.v_; }
  friend constexpr bool operator>=(Real a, Real b) noexcept { return a.v_ >= b.v_; }

 private:
  constexpr explicit Real(T v) noexcept : v_(v) {}
  T v_{};
};

using RealF = Real<float>;
using RealD = Real<double>;

template <class T>
Real<T> exp(Real<T> x) noexcept { return Real<T>::from_double(static_cast<double>(std::exp(x.value()))); }
template <class T>
Real<T> log(Real<T> x) noexcept {
  return x.value() <= T{0} ? Real<T>::min() : Real<T>::from_double(static_cast<double>(std::log(x.value())));
}
template <class T>
Real<T> sqrt(Real<T> x) noexcept {
  return x.value() <= T{0} ? Real<T>{} : Real<T>::from_double(static_cast<double>(std::sqrt(x.value())));
}
template <class T>
Real<T> sin(Real<T> x) noexcept { return Real<T>::from_double(static_cast<double>(std::sin(x.value()))); }
template <class T>
Real<T> cos(Real<T> x) noexcept { return Real<T>::from_double(static_cast<double>(std::cos(x.value()))); }
template <class T>
Real<T> atan2(Real<T> y, Real<T> x) noexcept {
  return Real<T>::from_double(static_cast<double>(std::atan2(y.value(), x.value())));
}
template <class T>
constexpr Real<T> abs(Real<T> x) noexcept { return x < Real<T>{} ? -x : x; }
template <class T>
constexpr Real<T> min(Real<T> a, Real<T> b) noexcept { return b < a ? b : a; }
template <class T>
constexpr Real<T> max(Real<T> a, Real<T> b) noexcept { return a < b ? b : a; }

template <class S>
struct unit_format;
template <class T>
struct unit_format<Real<T>> {
  using type = Real<T>;
};

/// Mixed-format product for the reference: plain multiplication.
template <class To, class T, class U>
constexpr To mul(Real<T> a, Real<U> b) noexcept {
  return To::from_double(a.to_double() * b.to_double());
}
/// Conversion from the reference to a Fixed format (rounded, saturated) or another Real.
template <class To, class T>
constexpr To convert(Real<T> x) noexcept {
  return To::from_double(x.to_double());
}

}  // namespace chatrl
