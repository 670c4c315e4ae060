// SPDX-License-Identifier: MIT
// detail/arm_dsp.hpp: the Armv7E-M DSP operations the int8 kernels pack their MACs into (ACLE __sxtb16, __smlad,
// __qsub; Cortex-M4/M7), and DspPortable, a bit-exact C++ model of the same operations that any target runs (host
// tests check the packed kernels with it against the generic ones; Cortex-M3 has no DSP and runs the generic
// kernels). The one place in core that reads a target macro: ACLE's __ARM_FEATURE_DSP / __ARM_FEATURE_SIMD32 are
// the only compile-time sign of these instructions, so this header chooses DspNative by them and nothing else
// does (a kernel picks its path with `if constexpr (HAS_ARM_DSP)`). Semantics (Arm ARM, Armv7-M): a word holds
// four int8 lanes, byte 0 lowest; sxtb16 sign-extends bytes 0 and 2 into two int16 halves, sxtb16_ror8 bytes 1
// and 3; smlad adds lo*lo + hi*hi to an int32 modulo 2^32; qsub is the int32 difference saturated.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>

#if defined(__ARM_FEATURE_DSP) && defined(__ARM_FEATURE_SIMD32)
#include <arm_acle.h>
#define CHATRL_DETAIL_ARM_DSP 1
#else
#define CHATRL_DETAIL_ARM_DSP 0
#endif
#if defined(__ARM_FEATURE_SAT)
#include <arm_acle.h>
#define CHATRL_DETAIL_ARM_SAT 1
#else
#define CHATRL_DETAIL_ARM_SAT 0
#endif
#if defined(__thumb2__)
#define CHATRL_DETAIL_ARM_THUMB2 1
#else
#define CHATRL_DETAIL_ARM_THUMB2 0
#endif

namespace chatrl::detail {

/// Portable model of the DSP operations: every result equals the instruction's, bit for bit.
struct DspPortable {
  static std::uint32_t read_s8x4(const std::int8_t* p) noexcept {
    const auto b = [p](int i) { return std::uint32_t{static_cast<std::uint8_t>(p[i])}; };
    return b(0) | b(1) << 8 | b(2) << 16 | b(3) << 24;  // little-endian, as LDR on Cortex-M
  }
  static std::uint32_t sxtb16(std::uint32_t v) noexcept {
    const auto lane = [](std::uint32_t byte) { return (byte ^ 0x80U) - 0x80U; };  // sign-extended, mod 2^32
    return (lane(v & 0xFFU) & 0xFFFFU) | (lane((v >> 16) & 0xFFU) & 0xFFFFU) << 16;
  }
  static std::uint32_t sxtb16_ror8(std::uint32_t v) noexcept { return sxtb16(v >> 8 | v << 24); }
  static std::int32_t smlad(std::uint32_t a, std::uint32_t b, std::int32_t acc) noexcept {
    const auto half = [](std::uint32_t v, int s) { return static_cast<std::int16_t>((v >> s) & 0xFFFFU); };
    const std::int32_t lo = std::int32_t{half(a, 0)} * half(b, 0), hi = std::int32_t{half(a, 16)} * half(b, 16);
    const std::uint32_t sum = static_cast<std::uint32_t>(acc) + static_cast<std::uint32_t>(lo) +
                              static_cast<std::uint32_t>(hi);  // wraps as the instruction does
    return static_cast<std::int32_t>(sum >= 0x80000000U ? static_cast<std::int64_t>(sum) - 0x100000000LL
                                                        : static_cast<std::int64_t>(sum));
  }
  static std::int32_t qsub(std::int32_t a, std::int32_t b) noexcept {
    const std::int64_t d = std::int64_t{a} - b;
    return static_cast<std::int32_t>(d > INT32_MAX ? INT32_MAX : (d < INT32_MIN ? INT32_MIN : d));
  }
  static std::int32_t smmulr(std::int32_t a, std::int32_t b) noexcept {
    return static_cast<std::int32_t>((std::int64_t{a} * b + 0x80000000LL) >> 32);  // |a b| <= 2^62: no overflow
  }
};

#if CHATRL_DETAIL_ARM_DSP
/// The instructions themselves (ACLE). read_s8x4 is one unaligned LDR (Armv7-M allows it for LDR).
struct DspNative {
  static std::uint32_t read_s8x4(const std::int8_t* p) noexcept {
    std::uint32_t v;
    std::memcpy(&v, p, sizeof v);
    return v;
  }
  static std::uint32_t sxtb16(std::uint32_t v) noexcept { return static_cast<std::uint32_t>(__sxtb16(static_cast<int8x4_t>(v))); }
  static std::uint32_t sxtb16_ror8(std::uint32_t v) noexcept {  // GCC 12 does not fold a rotate into __sxtb16
    std::uint32_t r;
    __asm__("sxtb16 %0, %1, ror #8" : "=r"(r) : "r"(v));
    return r;
  }
  static std::int32_t smlad(std::uint32_t a, std::uint32_t b, std::int32_t acc) noexcept {
    return __smlad(static_cast<int16x2_t>(a), static_cast<int16x2_t>(b), acc);
  }
  static std::int32_t qsub(std::int32_t a, std::int32_t b) noexcept { return __qsub(a, b); }
  static std::int32_t smmulr(std::int32_t a, std::int32_t b) noexcept {  // ACLE has no intrinsic for SMMULR
    std::int32_t r;
    __asm__("smmulr %0, %1, %2" : "=r"(r) : "r"(a), "r"(b));
    return r;
  }
};
inline constexpr bool HAS_ARM_DSP = true;
#else
using DspNative = DspPortable;  // never called: kernels test HAS_ARM_DSP first
inline constexpr bool HAS_ARM_DSP = false;
#endif

/// a - b saturated to int32 (QSUB on a DSP target).
constexpr std::int32_t sub_sat(std::int32_t a, std::int32_t b) noexcept {
  if constexpr (HAS_ARM_DSP) {
    if (!__builtin_is_constant_evaluated()) return DspNative::qsub(a, b);
  }
  const std::int64_t d = std::int64_t{a} - b;
  return static_cast<std::int32_t>(d > INT32_MAX ? INT32_MAX : (d < INT32_MIN ? INT32_MIN : d));
}

#if CHATRL_DETAIL_ARM_SAT
inline constexpr bool HAS_ARM_SAT = true;
#else
inline constexpr bool HAS_ARM_SAT = false;
#endif

/// v saturated to [-2^(Bits-1), 2^(Bits-1) - 1] (SSAT where ACLE's __ARM_FEATURE_SAT says so: Cortex-M3 and M4).
template <int Bits>
constexpr std::int32_t sat_bits(std::int32_t v) noexcept {
  static_assert(Bits >= 1 && Bits <= 32, "SSAT saturates to 1..32 bits");
#if CHATRL_DETAIL_ARM_SAT
  if (!__builtin_is_constant_evaluated()) return static_cast<std::int32_t>(__builtin_arm_ssat(v, Bits));  // ACLE __ssat
#endif
  constexpr std::int64_t hi = (std::int64_t{1} << (Bits - 1)) - 1, lo = -(std::int64_t{1} << (Bits - 1));
  return static_cast<std::int32_t>(v > hi ? hi : (v < lo ? lo : v));
}

#if CHATRL_DETAIL_ARM_THUMB2
inline constexpr bool HAS_ARM_THUMB2 = true;
/// acc + w[i] d[j] + w[i + 1] d[j + 1] (i = OffW, j = OffD) as two LDRDs and two SMLALs (Armv7-M: Cortex-M3 and
/// M4): GCC -Os pairs neither the loads, and instructions are what the kernels are measured by. The offsets are
/// immediates (LDRD takes 0..1020, a multiple of 4); the unused "m" operands tell the compiler which words are read.
template <std::size_t OffW, std::size_t OffD>
[[gnu::always_inline]] inline std::int64_t smlal_pair_native(std::int64_t acc, const std::int32_t* w,
                                                            const std::int32_t* d) noexcept {
  static_assert(OffW * 4 + 4 <= 1020 && OffD * 4 + 4 <= 1020, "LDRD's immediate offset is at most 1020 bytes");
  using Pair = std::int32_t[2];
  std::int32_t w0, w1, d0, d1;
  __asm__("ldrd %[w0], %[w1], [%[w], %[offw]]\n\tldrd %[d0], %[d1], [%[d], %[offd]]\n\t"
          "smlal %Q[acc], %R[acc], %[w0], %[d0]\n\tsmlal %Q[acc], %R[acc], %[w1], %[d1]"
          : [acc] "+r"(acc), [w0] "=&r"(w0), [w1] "=&r"(w1), [d0] "=r"(d0), [d1] "=r"(d1)
          : [w] "r"(w), [d] "r"(d), [offw] "n"(OffW * 4), [offd] "n"(OffD * 4),
            "m"(*reinterpret_cast<const Pair*>(w + OffW)), "m"(*reinterpret_cast<const Pair*>(d + OffD)));
  return acc;
}
#else
inline constexpr bool HAS_ARM_THUMB2 = false;
template <std::size_t OffW, std::size_t OffD>
inline std::int64_t smlal_pair_native(std::int64_t acc, const std::int32_t*, const std::int32_t*) noexcept {
  return acc;  // never called: callers test HAS_ARM_THUMB2 first
}
#endif

/// a + b modulo 2^64, as SMLAL adds: a sum whose final value fits int64 is exact whatever its partial sums do.
constexpr std::int64_t add_wrap(std::int64_t a, std::int64_t b) noexcept {
  return static_cast<std::int64_t>(static_cast<std::uint64_t>(a) + static_cast<std::uint64_t>(b));
}

/// acc + w[OffW] d[OffD] + w[OffW + 1] d[OffD + 1] modulo 2^64 (LDRD, LDRD, SMLAL, SMLAL on Armv7-M).
template <std::size_t OffW, std::size_t OffD = OffW>
[[gnu::always_inline]] constexpr std::int64_t smlal_pair(std::int64_t acc, const std::int32_t* w,
                                                         const std::int32_t* d) noexcept {
  if constexpr (HAS_ARM_THUMB2) {
    if (!__builtin_is_constant_evaluated()) return smlal_pair_native<OffW, OffD>(acc, w, d);
  }
  return add_wrap(add_wrap(acc, std::int64_t{w[OffW]} * d[OffD]), std::int64_t{w[OffW + 1]} * d[OffD + 1]);
}

/// v itself, but the compiler no longer knows how it was computed (an empty asm; 0 instructions): it keeps a
/// kernel's chosen instruction instead of folding v's shifts into a test of v.
inline std::int32_t opaque_native(std::int32_t v) noexcept {
  __asm__("" : "+r"(v));
  return v;
}
constexpr std::int32_t opaque(std::int32_t v) noexcept {
  if constexpr (HAS_ARM_THUMB2) {
    if (!__builtin_is_constant_evaluated()) return opaque_native(v);
  }
  return v;
}

/// (a b + 2^31) >> 32: the rounded high word of the product (SMMULR on a DSP target).
constexpr std::int32_t mul_hi_round(std::int32_t a, std::int32_t b) noexcept {
  if constexpr (HAS_ARM_DSP) {
    if (!__builtin_is_constant_evaluated()) return DspNative::smmulr(a, b);
  }
  return static_cast<std::int32_t>((std::int64_t{a} * b + 0x80000000LL) >> 32);
}

}  // namespace chatrl::detail

#undef CHATRL_DETAIL_ARM_DSP
#undef CHATRL_DETAIL_ARM_SAT
#undef CHATRL_DETAIL_ARM_THUMB2
