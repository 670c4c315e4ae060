// SPDX-License-Identifier: MIT
// io.cpp (host): chatrl::port on a hosted OS. write() is fwrite to stdout and exit() flushes and calls
// std::exit, so a host run prints exactly the bytes the MCU run prints through semihosting; ctest diffs them.
// The bench markers are empty and noipa, as on the MCU, so the same program source links on both.
#include <chatrl/port/io.hpp>

#include <cstdio>
#include <cstdlib>

namespace chatrl::port {

void write(const char* data, std::size_t n) noexcept {
  if (n != 0) static_cast<void>(std::fwrite(data, 1, n, stdout));
}

void exit(int code) noexcept {
  static_cast<void>(std::fflush(stdout));
  std::exit(code);
}

}  // namespace chatrl::port

// noipa keeps GCC's identical-code folding from merging the two markers into one address.
#if defined(__clang__)
#define CHATRL_PORT_MARKER __attribute__((noinline, used))
#else
#define CHATRL_PORT_MARKER __attribute__((noinline, noipa, used))
#endif

extern "C" CHATRL_PORT_MARKER void chatrl_bench_begin(void) noexcept { __asm__ volatile("" ::: "memory"); }
extern "C" CHATRL_PORT_MARKER void chatrl_bench_end(void) noexcept { __asm__ volatile("" ::: "memory"); }
