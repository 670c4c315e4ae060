// SPDX-License-Identifier: MIT
// io.cpp (MCU): chatrl::port over raw semihosting (the core's trap, chatrl_semihost: `bkpt 0xab` on Cortex-M in
// startup.c, slli/ebreak/srai on RISC-V in startup_riscv.c; the operations are the same Arm semihosting ones), so
// no libc stdio or syscalls are linked and the heap stays unreachable. Console output opens ":tt" once
// (SYS_OPEN, mode 4 = "w") and uses SYS_WRITE with a length, so any byte sequence goes out unchanged; exit uses
// SYS_EXIT_EXTENDED (QEMU returns the code as its own exit status). Without a debugger or emulator attached, the
// trap faults: a real board needs a probe with semihosting, or a UART version of this file (port/boards/).
#include <chatrl/port/io.hpp>

#include "runtime.h"

#include <cstdint>

namespace {

constexpr std::uintptr_t SYS_OPEN = 0x01;
constexpr std::uintptr_t SYS_WRITE0 = 0x04;
constexpr std::uintptr_t SYS_WRITE = 0x05;
constexpr std::uintptr_t SYS_EXIT_EXTENDED = 0x20;
constexpr std::uintptr_t OPEN_MODE_W = 4;  // fopen mode "w"
constexpr std::uintptr_t ADP_STOPPED_APPLICATION_EXIT = 0x20026;

// Handle 0 is a valid semihosting handle, so a flag (not a sentinel value) says whether ":tt" is open yet.
bool console_open = false;
std::uintptr_t console_handle = 0;

}  // namespace

/// Ends the run with `code` through SYS_EXIT_EXTENDED. Also used by runtime.c after main returns.
extern "C" void chatrl_port_exit(int code) {
  const std::uintptr_t exit_block[2] = {ADP_STOPPED_APPLICATION_EXIT, static_cast<std::uintptr_t>(code)};
  static_cast<void>(chatrl_semihost(SYS_EXIT_EXTENDED, exit_block));
  for (;;) {  // only reached without a semihosting host: stay here rather than run off the end
    __asm__ volatile("wfi");
  }
}

extern "C" void chatrl_port_diagnostic(const char* text) { static_cast<void>(chatrl_semihost(SYS_WRITE0, text)); }

namespace chatrl::port {

void write(const char* data, std::size_t n) noexcept {
  if (n == 0) return;
  if (!console_open) {
    static constexpr char TT[] = ":tt";
    const std::uintptr_t open_block[3] = {reinterpret_cast<std::uintptr_t>(TT), OPEN_MODE_W, sizeof(TT) - 1};
    console_handle = chatrl_semihost(SYS_OPEN, open_block);
    console_open = true;
  }
  const std::uintptr_t write_block[3] = {console_handle, reinterpret_cast<std::uintptr_t>(data), n};
  static_cast<void>(chatrl_semihost(SYS_WRITE, write_block));  // returns bytes not written: nowhere to retry
}

void exit(int code) noexcept { chatrl_port_exit(code); }

}  // namespace chatrl::port
