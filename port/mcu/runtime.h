/* SPDX-License-Identifier: MIT */
/* runtime.h: what the core-specific start-up files (startup.c for Cortex-M, startup_riscv.c for RISC-V), the
 * shared runtime (runtime.c) and the console (io.cpp, or a board's port/boards/uart_console.cpp) say to each
 * other. Each core's file defines the semihosting trap and the stack-pointer read, the console the output, the
 * diagnostic line and exit; runtime.c the rest. A C header, included from C and C++. */
#ifndef CHATRL_PORT_MCU_RUNTIME_H
#define CHATRL_PORT_MCU_RUNTIME_H

#include <stdint.h>

#ifdef __cplusplus
#define CHATRL_NORETURN [[noreturn]]
extern "C" {
#else
#define CHATRL_NORETURN _Noreturn
#endif

/* A fault, NMI or stray exception ends the run with this status (so a crash ends a QEMU run at once). */
enum { CHATRL_FAULT_EXIT_STATUS = 99, CHATRL_PURE_VIRTUAL_EXCEPTION = 999 };

/* One semihosting call: operation `op`, argument block `block`; returns the host's result (Arm: bkpt 0xab with
 * r0/r1; RISC-V: the slli/ebreak/srai sequence with a0/a1). Defined by the core's start-up file. */
uintptr_t chatrl_semihost(uintptr_t op, const void* block);

/* Writes a NUL-terminated diagnostic line (stack high-water mark, fault report) outside the program's output:
 * semihosting SYS_WRITE0 (QEMU's stderr, never the compared stdout) in io.cpp, the UART on a real board
 * (port/boards/uart_console.cpp). Defined by the console. */
void chatrl_port_diagnostic(const char* text);

/* The current stack pointer. Defined by the core's start-up file. */
uintptr_t chatrl_stack_pointer(void);

/* Ends the run with `code` (semihosting SYS_EXIT_EXTENDED in io.cpp; a board parks the core). Defined by the
 * console. */
CHATRL_NORETURN void chatrl_port_exit(int code);

/* After the core's reset set-up: .data, .bss, stack paint, constructors, main, exit. Never returns. */
CHATRL_NORETURN void chatrl_runtime_start(void);

/* Writes "chatrl: exception <number>" to stderr and exits with CHATRL_FAULT_EXIT_STATUS. */
CHATRL_NORETURN void chatrl_report_exception(uint32_t number);

#ifdef __cplusplus
}
#endif

#endif
