// SPDX-License-Identifier: MIT
// startup_riscv.c: reset and trap handling for chatrl on RV32 (machine mode, no crt0, no interrupts). _start sits
// in .isr_vector, which sections.ld places first in FLASH: QEMU's `virt` board with -bios none jumps to the start
// of RAM (0x80000000), a real part to its reset address. It jumps to its link address (absolute, so an image
// started from an alias of its flash runs where it was linked), sets sp to the linker script's stack top, points
// mtvec at the trap handler and hands over to runtime.c (.data, .bss, constructors, main, exit). Any trap (illegal
// instruction, misaligned or faulting access, stray ecall) prints mcause and exits with status 99. Also the RISC-V
// semihosting trap: `slli x0, x0, 0x1f; ebreak; srai x0, x0, 7`, three uncompressed instructions that must not
// straddle a page (so 16-byte aligned), operation in a0, argument block in a1 (RISC-V semihosting spec 0.2).
#include <stdint.h>

#include "runtime.h"

void chatrl_riscv_trap(void);

// The entry point: no C before sp exists. The mtvec target must be 4-byte aligned (direct mode: low bits 0).
// `.option arch, +zicsr`: binutils 2.40 wants Zicsr named for CSR instructions, and naming it in -march would
// make GCC 12 miss the rv32imac/ilp32 multilib (-print-multi-directory falls back to the default).
__asm__(
    "  .section .isr_vector, \"ax\", @progbits\n"
    "  .globl _start\n"
    "_start:\n"
    "  lui t0, %hi(1f)\n"  // to the link address: a part may boot from an alias (GD32VF103: flash at 0x0)
    "  jalr x0, %lo(1f)(t0)\n"
    "1:\n"
    "  la sp, __stack_top\n"
    "  la t0, chatrl_riscv_trap_entry\n"
    "  .option push\n"
    "  .option arch, +zicsr\n"
    "  csrw mtvec, t0\n"
    "  .option pop\n"
    "  j chatrl_runtime_start\n"
    "  .text\n"
    "  .balign 4\n"
    "chatrl_riscv_trap_entry:\n"
    "  j chatrl_riscv_trap\n");

uintptr_t chatrl_semihost(uintptr_t op, const void* block) {
  uintptr_t result = 0;
  // The moves pin a0/a1 without register variables; "memory": the host reads the block. QEMU recognises the
  // ebreak only between the two marker shifts, all three 32-bit.
  __asm__ volatile(
      "mv a0, %1\n\tmv a1, %2\n\t"
      ".option push\n\t.option norvc\n\t.balign 16\n\t"
      "slli x0, x0, 0x1f\n\tebreak\n\tsrai x0, x0, 7\n\t"
      ".option pop\n\tmv %0, a0"
      : "=r"(result)
      : "r"(op), "r"(block)
      : "a0", "a1", "memory");
  return result;
}

uintptr_t chatrl_stack_pointer(void) {
  uintptr_t sp = 0;
  __asm__ volatile("mv %0, sp" : "=r"(sp));
  return sp;
}

// A trap is always fatal here. A second trap inside the handler (an ebreak with no semihosting host) parks the
// core: there is nobody to report to.
void chatrl_riscv_trap(void) {
  static volatile int in_trap = 0;
  if (in_trap) {
    for (;;) __asm__ volatile("wfi");
  }
  in_trap = 1;
  uint32_t mcause = 0;
  __asm__ volatile(".option push\n\t.option arch, +zicsr\n\tcsrr %0, mcause\n\t.option pop" : "=r"(mcause));
  chatrl_report_exception(mcause & 0x7FFFFFFFu);
}
