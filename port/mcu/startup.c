// SPDX-License-Identifier: MIT
// startup.c: reset and fault handling for chatrl on Cortex-M (Armv6-M, Armv7-M, Armv8-M Mainline; the research
// notes' start-up variant B, no crt0). The 16 system vectors; reset enables the FPU on FPU builds (CPACR, before
// any FP instruction) and hands over to runtime.c (.data, .bss, constructors, main, exit). Any other exception
// (fault, NMI, stray SVC/SysTick) prints its number and exits with status 99, so a crash ends a QEMU run at once
// instead of hanging until the test timeout. Also the Arm semihosting trap (`bkpt 0xab`, operation in r0,
// argument block in r1), which io.cpp and runtime.c call. The same file serves M0+, M3, M4, M7 and M33: every
// instruction in it is Armv6-M (the M0+ ELF check proves it); the secure M33 of mps2-an505 boots through it too.
#include <stdint.h>

#include "runtime.h"

void Reset_Handler(void);
void Fault_Handler(void);

extern uint32_t __stack_top;  // sections.ld

typedef union {
  void (*handler)(void);
  const void* stack_top;
} Vector;

// The 16 system vectors; no external interrupt is ever enabled, so the IRQ part of the table is omitted.
// Armv8-M's SecureFault (7) and Armv6-M's missing MemManage/BusFault/UsageFault/DebugMonitor share the layout.
__attribute__((section(".isr_vector"), used)) const Vector chatrl_vector_table[16] = {
    {.stack_top = &__stack_top},
    {.handler = Reset_Handler},
    {.handler = Fault_Handler},  // NMI
    {.handler = Fault_Handler},  // HardFault
    {.handler = Fault_Handler},  // MemManage
    {.handler = Fault_Handler},  // BusFault
    {.handler = Fault_Handler},  // UsageFault
    {.handler = Fault_Handler},  // SecureFault (Armv8-M)
    {.handler = 0},
    {.handler = 0},
    {.handler = 0},
    {.handler = Fault_Handler},  // SVCall
    {.handler = Fault_Handler},  // DebugMonitor
    {.handler = 0},
    {.handler = Fault_Handler},  // PendSV
    {.handler = Fault_Handler},  // SysTick
};

uintptr_t chatrl_semihost(uintptr_t op, const void* block) {
  uintptr_t result = 0;
  // The moves pin r0/r1 without register variables; "memory": the host reads the block.
  __asm__ volatile("mov r0, %1\n\tmov r1, %2\n\tbkpt 0xab\n\tmov %0, r0"
                   : "=r"(result)
                   : "r"(op), "r"(block)
                   : "r0", "r1", "memory");
  return result;
}

uintptr_t chatrl_stack_pointer(void) {
  uintptr_t sp = 0;
  __asm__ volatile("mov %0, sp" : "=r"(sp));
  return sp;
}

void Reset_Handler(void) {
#if defined(__ARM_FP)
  // CPACR (0xE000ED88): full access to CP10/CP11, or the first FP instruction takes a NOCP UsageFault.
  volatile uint32_t* const cpacr = (volatile uint32_t*)0xE000ED88u;
  *cpacr |= 0xFu << 20;
  __asm__ volatile("dsb\n\tisb" ::: "memory");
#endif
  chatrl_runtime_start();
}

void Fault_Handler(void) {
  uint32_t ipsr = 0;
  __asm__ volatile("mrs %0, ipsr" : "=r"(ipsr));
  chatrl_report_exception(ipsr & 0x1FFu);
}
