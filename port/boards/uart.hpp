// SPDX-License-Identifier: MIT
// uart.hpp: the three calls a board's uart.cpp (port/boards/<board>/) gives uart_console.cpp: clocks, pins and
// the UART set up for 115200 8N1 transmit, one blocking byte out, and a wait until the shift register is empty.
// Each is a handful of register writes; `reg` is the one volatile access they all use.
#pragma once

#include <cstdint>

namespace chatrl::board {

void uart_init() noexcept;
void uart_put(std::uint8_t byte) noexcept;
void uart_drain() noexcept;

/// The 32-bit memory-mapped register at `address`.
inline volatile std::uint32_t& reg(std::uintptr_t address) noexcept {
  return *reinterpret_cast<volatile std::uint32_t*>(address);
}

}  // namespace chatrl::board
