// SPDX-License-Identifier: MIT
// Fuzz target: arbitrary bytes as doubles (NaN, +-Inf, subnormals, huge) and raw words through every Fixed
// conversion and operation and every fixed_math function, in several formats. UBSan proves no UB; the
// asserted invariants are the documented results at the edges.
#include "chatrl/fixed.hpp"
#include "chatrl/fixed_math.hpp"

#include <cstddef>
#include <cstdint>
#include <cstring>

namespace {

template <class F>
void exercise(std::int32_t ra, std::int32_t rb, double da) {
  using Rep = typename F::rep;
  const F a = F::from_raw(static_cast<Rep>(ra)), b = F::from_raw(static_cast<Rep>(rb));
  const F c = F::from_double(da);
  if (da != da && c != F{}) __builtin_trap();  // NaN converts to 0
  volatile std::uint32_t sink = 0;  // unsigned: the harness itself must not overflow
  auto u = [](auto v) { return static_cast<std::uint32_t>(v); };
  sink = sink + u((a + b).raw()) + u((a - b).raw()) + u((a * b).raw()) + u((a / b).raw()) + u((-a).raw());
  sink = sink + u((a * static_cast<std::int32_t>(rb)).raw()) + u((a / static_cast<std::int32_t>(rb)).raw());
  sink = sink + u(F::from_ratio(ra, rb).raw()) + u(F::from_int(ra).raw()) + u(c.to_int());
  if constexpr (F::FRAC_BITS <= 30) {
    if (chatrl::exp(a) < F{}) __builtin_trap();
    if (chatrl::sqrt(a) < F{}) __builtin_trap();
    sink = sink + u(chatrl::log(a).raw());
    const F s = chatrl::sin(a), co = chatrl::cos(a);
    if (F::INT_BITS >= 2 && (chatrl::abs(s) > F::from_ratio(1001, 1000) || chatrl::abs(co) > F::from_ratio(1001, 1000)))
      __builtin_trap();
    if (F::INT_BITS >= 3 && chatrl::abs(chatrl::atan2(a, b)) > F::from_ratio(31417, 10000)) __builtin_trap();  // pi, plus the truncating format's LSB
  }
  (void)sink;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 16) return 0;
  std::int32_t ra = 0, rb = 0;
  double da = 0;
  std::memcpy(&ra, data, 4);
  std::memcpy(&rb, data + 4, 4);
  std::memcpy(&da, data + 8, 8);
  exercise<chatrl::Q16_16>(ra, rb, da);
  exercise<chatrl::Fixed<std::int32_t, 24>>(ra, rb, da);
  exercise<chatrl::Fixed<std::int32_t, 30>>(ra, rb, da);
  exercise<chatrl::Fixed<std::int32_t, 16, chatrl::wrap, chatrl::truncate>>(ra, rb, da);
  exercise<chatrl::Fixed<std::int16_t, 8>>(static_cast<std::int16_t>(ra), static_cast<std::int16_t>(rb), da);
  exercise<chatrl::Fixed<std::int8_t, 4>>(static_cast<std::int8_t>(ra), static_cast<std::int8_t>(rb), da);
  return 0;
}
