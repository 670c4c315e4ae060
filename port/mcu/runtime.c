// SPDX-License-Identifier: MIT
// runtime.c: the core-independent half of chatrl's start-up (no crt0), shared by every MCU target. The core's
// reset code (startup.c on Cortex-M, startup_riscv.c on RISC-V) sets up the stack and any FPU, then calls
// chatrl_runtime_start(): copy .data from its flash load image, zero .bss, paint the reserved stack, run the C++
// constructors (__libc_init_array), call main, write the stack high-water mark on the console's diagnostic line
// (semihosting SYS_WRITE0: QEMU's stderr, never the compared stdout) and leave through its exit with main's
// status. Written in C because ISO C++ forbids calling main. Also defines the runtime symbols a -nostartfiles C++
// link expects and the instruction-counting markers chatrl_bench_begin/end (declared in <chatrl/port/io.hpp>).
#include <stddef.h>
#include <stdint.h>

#include "runtime.h"

int main(void);
void __libc_init_array(void);

// From the linker script (sections.ld).
extern uint32_t __stack_top;
extern uint32_t __data_start;
extern uint32_t __data_end;
extern const uint32_t __data_load;
extern uint32_t __bss_start__;
extern uint32_t __bss_end__;
extern char __stack_size[];  // an absolute symbol: its address is the reserved stack size in bytes

static const uint32_t STACK_PAINT = 0xC5A5C5A5u;

static uint32_t* stack_limit(void) {
  return (uint32_t*)((uintptr_t)&__stack_top - (uintptr_t)__stack_size);
}

// Fills the reserved stack below the current frame (64 bytes of margin) with STACK_PAINT.
static void paint_stack(void) {
  const uintptr_t sp = chatrl_stack_pointer();
  for (volatile uint32_t* p = stack_limit(); (uintptr_t)p < sp - 64u; ++p) *p = STACK_PAINT;
}

// Appends the decimal digits of v to message at n; returns the new length.
static size_t append_uint(char* message, size_t n, uint32_t v) {
  char digits[10];
  size_t d = 0;
  do {
    digits[d++] = (char)('0' + v % 10u);
    v /= 10u;
  } while (v != 0u && d < sizeof digits);
  while (d > 0) message[n++] = digits[--d];
  return n;
}

static size_t append_text(char* message, size_t n, const char* text) {
  while (*text != '\0') message[n++] = *text++;
  return n;
}

// Writes "chatrl: stack high-water N of M bytes\n": N counts from the top to the lowest overwritten word.
static void report_stack(void) {
  const volatile uint32_t* p = stack_limit();
  while (p < &__stack_top && *p == STACK_PAINT) ++p;
  const uint32_t used = (uint32_t)((uintptr_t)&__stack_top - (uintptr_t)p);
  char message[64];  // filled by hand: an initialiser would pull in memcpy and memset
  size_t n = append_text(message, 0, "chatrl: stack high-water ");
  n = append_uint(message, n, used);
  n = append_text(message, n, " of ");
  n = append_uint(message, n, (uint32_t)(uintptr_t)__stack_size);
  n = append_text(message, n, " bytes\n");
  message[n] = '\0';
  chatrl_port_diagnostic(message);
}

void chatrl_runtime_start(void) {
  // volatile pointers: keep these loops from being turned into memcpy/memset calls before .data exists.
  const volatile uint32_t* src = &__data_load;
  for (volatile uint32_t* dst = &__data_start; dst < &__data_end;) *dst++ = *src++;
  for (volatile uint32_t* dst = &__bss_start__; dst < &__bss_end__;) *dst++ = 0u;
  paint_stack();
  __libc_init_array();
  const int status = main();
  report_stack();
  chatrl_port_exit(status);
}

void chatrl_report_exception(uint32_t number) {
  // "chatrl: exception NNNN\n" built by hand: no stdio here.
  char message[32];
  size_t n = append_text(message, 0, "chatrl: exception ");
  n = append_uint(message, n, number);
  n = append_text(message, n, "\n");
  message[n] = '\0';
  chatrl_port_diagnostic(message);
  chatrl_port_exit(CHATRL_FAULT_EXIT_STATUS);
}

// Runtime symbols for -nostartfiles: __libc_init_array calls _init; static objects with destructors register
// them through __aeabi_atexit (Arm EABI) or __cxa_atexit (RISC-V) with &__dso_handle. A program ends through
// semihosting and never runs static destructors, so registration is a no-op and needs no atexit table (newlib's
// may allocate). --gc-sections drops whichever of the two the target does not call.
void* __dso_handle = 0;
void _init(void) {}
void _fini(void) {}
int __aeabi_atexit(void* object, void (*destructor)(void*), void* dso_handle) {
  (void)object;
  (void)destructor;
  (void)dso_handle;
  return 0;
}
int __cxa_atexit(void (*destructor)(void*), void* object, void* dso_handle) {
  (void)object;
  (void)destructor;
  (void)dso_handle;
  return 0;
}
void __cxa_pure_virtual(void) { chatrl_report_exception(CHATRL_PURE_VIRTUAL_EXCEPTION); }

// noipa keeps GCC's identical-code folding from merging the two markers into one address.
__attribute__((noinline, noipa, used)) void chatrl_bench_begin(void) { __asm__ volatile("" ::: "memory"); }
__attribute__((noinline, noipa, used)) void chatrl_bench_end(void) { __asm__ volatile("" ::: "memory"); }
