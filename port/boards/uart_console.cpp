// SPDX-License-Identifier: MIT
// uart_console.cpp: chatrl::port over a board's UART, in place of semihosting (port/mcu/io.cpp), for the worked
// real-board examples in port/boards/<board>/. The board's uart.cpp supplies the three register-level calls
// declared in uart.hpp (init once, put one byte, wait until the last byte left); this file turns them into
// write(), exit(), and the start-up's diagnostic channel (stack high-water mark, fault reports). exit() drains the
// UART and parks the core: a board has nobody to return a status to.
#include <chatrl/port/io.hpp>

#include "../mcu/runtime.h"
#include "uart.hpp"

namespace {

bool uart_ready = false;

void uart_write(const char* data, std::size_t n) noexcept {
  if (!uart_ready) {
    chatrl::board::uart_init();
    uart_ready = true;
  }
  for (std::size_t i = 0; i < n; ++i) chatrl::board::uart_put(static_cast<std::uint8_t>(data[i]));
}

}  // namespace

extern "C" void chatrl_port_diagnostic(const char* text) {
  std::size_t n = 0;
  while (text[n] != '\0') ++n;
  uart_write(text, n);
}

extern "C" void chatrl_port_exit(int code) {
  static_cast<void>(code);
  if (uart_ready) chatrl::board::uart_drain();
  for (;;) {
    __asm__ volatile("wfi");
  }
}

namespace chatrl::port {

void write(const char* data, std::size_t n) noexcept { uart_write(data, n); }

void exit(int code) noexcept { chatrl_port_exit(code); }

}  // namespace chatrl::port
