// SPDX-License-Identifier: MIT
// startup.c: reset and fault handling for chatrl on Cortex-M (the research notes' start-up variant B, no crt0).
// Reset: enable the FPU on FPU builds (CPACR, before any FP instruction), copy .data from its flash load image,
// zero .bss, run the C++ constructors (__libc_init_array), call main and leave through semihosting with main's
// status. Any other exception (fault, NMI, stray SVC/SysTick) prints its number and exits with status 99, so a
// crash ends a QEMU run at once instead of hanging until the test timeout. The reserved stack is painted at reset
// and its high-water mark printed after main (SYS_WRITE0: QEMU's stderr, never the compared stdout). Written in
// C because ISO C++ forbids calling main. Also defines the runtime symbols a -nostartfiles C++ link expects.
#include <stddef.h>
#include <stdint.h>

int main(void);
void __libc_init_array(void);
void Reset_Handler(void);
void Fault_Handler(void);

// Defined in io.cpp: one raw semihosting call, and exit through SYS_EXIT_EXTENDED.
uintptr_t chatrl_semihost(uintptr_t op, const void* block);
_Noreturn void chatrl_port_exit(int code);

// From the linker script (sections.ld).
extern uint32_t __stack_top;
extern uint32_t __data_start;
extern uint32_t __data_end;
extern const uint32_t __data_load;
extern uint32_t __bss_start__;
extern uint32_t __bss_end__;
extern char __stack_size[];  // an absolute symbol: its address is the reserved stack size in bytes

enum { FAULT_EXIT_STATUS = 99, SYS_WRITE0 = 0x04 };
static const uint32_t STACK_PAINT = 0xC5A5C5A5u;

typedef union {
  void (*handler)(void);
  const void* stack_top;
} Vector;

// The 16 system vectors; no external interrupt is ever enabled, so the IRQ part of the table is omitted.
__attribute__((section(".isr_vector"), used)) const Vector chatrl_vector_table[16] = {
    {.stack_top = &__stack_top},
    {.handler = Reset_Handler},
    {.handler = Fault_Handler},  // NMI
    {.handler = Fault_Handler},  // HardFault
    {.handler = Fault_Handler},  // MemManage
    {.handler = Fault_Handler},  // BusFault
    {.handler = Fault_Handler},  // UsageFault
    {.handler = 0},
    {.handler = 0},
    {.handler = 0},
    {.handler = 0},
    {.handler = Fault_Handler},  // SVCall
    {.handler = Fault_Handler},  // DebugMonitor
    {.handler = 0},
    {.handler = Fault_Handler},  // PendSV
    {.handler = Fault_Handler},  // SysTick
};

static uint32_t* stack_limit(void) {
  return (uint32_t*)((uintptr_t)&__stack_top - (uintptr_t)__stack_size);
}

// Fills the reserved stack below the current frame (64 bytes of margin) with STACK_PAINT.
static void paint_stack(void) {
  uintptr_t sp = 0;
  __asm__ volatile("mov %0, sp" : "=r"(sp));
  for (volatile uint32_t* p = stack_limit(); (uintptr_t)p < sp - 64u; ++p) *p = STACK_PAINT;
}

// Writes "chatrl: stack high-water N of M bytes\n": N counts from the top to the lowest overwritten word.
static void report_stack(void) {
  const volatile uint32_t* p = stack_limit();
  while (p < &__stack_top && *p == STACK_PAINT) ++p;
  const uint32_t used = (uint32_t)((uintptr_t)&__stack_top - (uintptr_t)p);
  char message[64];  // filled by hand: an initialiser would pull in memcpy and memset
  size_t n = 0;
  for (const char* head = "chatrl: stack high-water "; *head != '\0';) message[n++] = *head++;
  const uint32_t values[2] = {used, (uint32_t)(uintptr_t)__stack_size};
  for (int k = 0; k < 2; ++k) {
    char digits[10];
    size_t d = 0;
    uint32_t v = values[k];
    do {
      digits[d++] = (char)('0' + v % 10u);
      v /= 10u;
    } while (v != 0u && d < sizeof digits);
    while (d > 0) message[n++] = digits[--d];
    const char* tail = k == 0 ? " of " : " bytes\n";
    while (*tail != '\0') message[n++] = *tail++;
  }
  message[n] = '\0';
  (void)chatrl_semihost(SYS_WRITE0, message);
}

void Reset_Handler(void) {
#if defined(__ARM_FP)
  // CPACR (0xE000ED88): full access to CP10/CP11, or the first FP instruction takes a NOCP UsageFault.
  volatile uint32_t* const cpacr = (volatile uint32_t*)0xE000ED88u;
  *cpacr |= 0xFu << 20;
  __asm__ volatile("dsb\n\tisb" ::: "memory");
#endif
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

void Fault_Handler(void) {
  uint32_t ipsr = 0;
  __asm__ volatile("mrs %0, ipsr" : "=r"(ipsr));
  // "chatrl: exception NNN\n" built by hand: no stdio here.
  char message[] = "chatrl: exception 000\n";
  const uint32_t number = ipsr & 0x1FFu;
  message[18] = (char)('0' + (number / 100u) % 10u);
  message[19] = (char)('0' + (number / 10u) % 10u);
  message[20] = (char)('0' + number % 10u);
  (void)chatrl_semihost(SYS_WRITE0, message);
  chatrl_port_exit(FAULT_EXIT_STATUS);
}

// Runtime symbols for -nostartfiles: __libc_init_array calls _init; static objects with destructors register
// them through __aeabi_atexit with &__dso_handle. A program ends through semihosting and never runs static
// destructors, so registration is a no-op and needs no atexit table (newlib's may allocate).
void* __dso_handle = 0;
void _init(void) {}
void _fini(void) {}
int __aeabi_atexit(void* object, void (*destructor)(void*), void* dso_handle) {
  (void)object;
  (void)destructor;
  (void)dso_handle;
  return 0;
}
void __cxa_pure_virtual(void) { Fault_Handler(); }
