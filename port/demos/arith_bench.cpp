// SPDX-License-Identifier: MIT
// arith_bench.cpp: what the integer building blocks cost on each core, measured by bench/mcu/insn-count.sh
// --program arith-bench (issue 22: "a 64-bit product on a core without a 64-bit multiply is measured, not assumed
// cheap"). Cortex-M0+ has only MULS (32 x 32 -> low 32), so every int32 x int32 -> int64 product is libgcc's
// __aeabi_lmul or an inlined four-partial-product sequence; Cortex-M3/M4/M7/M33 have SMULL/SMLAL; RV32IM has
// MUL + MULH. Over 32 pseudo-random operand pairs each window times one operation: the 64-bit product, a
// multiply-accumulate of two products into int64 (the GPHAT row kernel's step), a Q16.16 multiply (product,
// rounding, saturation: Fixed's operator*), a 64 x 64 -> 64 product (PCG32's state step), a 32-bit unsigned
// division (M0+ has no divider: __aeabi_uidiv) and one PCG32 draw. Operands are read through volatile so no
// call is folded. The printed lines are labels and a checksum of the results, so ctest also diffs host and MCU.
#include <chatrl/detail/arm_dsp.hpp>
#include <chatrl/fixed.hpp>
#include <chatrl/port/io.hpp>
#include <chatrl/rng.hpp>

#include <cstdint>

namespace {

using chatrl::port::measure;  // one counting window per call, announced by "bench <label>"

constexpr std::uint64_t SEED = 20261224;
constexpr std::uint32_t CALLS = 32;
constexpr std::uint32_t CALIBRATION_WINDOWS = 4;

std::uint64_t mix(std::uint64_t sum, std::uint64_t v) noexcept { return (sum ^ v) * 0x100000001B3ULL; }

volatile std::int32_t operand_a = 0;
volatile std::int32_t operand_b = 0;
volatile std::int32_t operand_c = 0;
volatile std::int32_t operand_d = 0;
volatile std::uint64_t operand_wide = 0;

}  // namespace

int main() {
  for (std::uint32_t i = 0; i < CALIBRATION_WINDOWS; ++i) measure("empty", [] {});
  chatrl::Pcg32 rng(SEED);
  std::uint64_t sum = 0;
  for (std::uint32_t call = 0; call < CALLS; ++call) {
    operand_a = static_cast<std::int32_t>(rng.next_u32());
    operand_b = static_cast<std::int32_t>(rng.next_u32());
    operand_c = static_cast<std::int32_t>(rng.next_u32());
    operand_d = static_cast<std::int32_t>(rng.next_u32());
    operand_wide = std::uint64_t{rng.next_u32()} << 32 | rng.next_u32();
    std::int64_t product = 0;
    measure("mul_32x32_to_64", [&] {
      product = std::int64_t{operand_a} * operand_b;
      chatrl::port::do_not_optimize(product);
    });
    sum = mix(sum, static_cast<std::uint64_t>(product));
    std::int64_t acc = product;
    measure("mac_2x_32x32_to_64", [&] {
      const std::int32_t w[2] = {operand_a, operand_b};
      const std::int32_t d[2] = {operand_c, operand_d};
      acc = chatrl::detail::smlal_pair<0>(acc, w, d);
      chatrl::port::do_not_optimize(acc);
    });
    sum = mix(sum, static_cast<std::uint64_t>(acc));
    chatrl::Q16_16 q{};
    measure("mul_q16_16", [&] {
      q = chatrl::Q16_16::from_raw(operand_a) * chatrl::Q16_16::from_raw(operand_c);
      chatrl::port::do_not_optimize(q);
    });
    sum = mix(sum, static_cast<std::uint32_t>(q.raw()));
    std::uint64_t wide = 0;
    measure("mul_64x64_to_64", [&] {
      wide = operand_wide * 6364136223846793005ULL;
      chatrl::port::do_not_optimize(wide);
    });
    sum = mix(sum, wide);
    std::uint32_t quotient = 0;
    measure("div_u32", [&] {
      quotient = static_cast<std::uint32_t>(operand_a) / (static_cast<std::uint32_t>(operand_b) | 1U);
      chatrl::port::do_not_optimize(quotient);
    });
    sum = mix(sum, quotient);
    std::uint32_t draw = 0;
    measure("pcg32_next", [&] {
      draw = rng.next_u32();
      chatrl::port::do_not_optimize(draw);
    });
    sum = mix(sum, draw);
  }
  chatrl::port::Line{}.text("calls ").uint(CALLS).text(" checksum ").uint(sum).end();
  return 0;
}
