// SPDX-License-Identifier: MIT
// rp2040/uart.cpp: the RP2040's UART0 (an Arm PL011) for uart_console.cpp: TX on GPIO0 (pin 1 of the Pico),
// 115200 8N1. Clock: after boot2 the chip still runs from the ring oscillator (a few MHz, +-50 %: no use for a
// UART), so init starts the 12 MHz crystal oscillator, switches clk_ref to it (clk_sys's reset source is clk_ref,
// so the core follows) and enables clk_peri = clk_sys; a real application would start the PLLs here. Then the IO
// and pad banks and UART0 leave reset. Addresses and fields: RP2040 datasheet, sections 2.14 (resets), 2.15 and
// 2.16 (clocks, XOSC), 2.19 (GPIO) and 4.2 (UART). Built by the host build, never run (no RP2040 in QEMU).
#include "../uart.hpp"

#include <cstdint>

namespace {

constexpr std::uintptr_t RESETS = 0x4000C000;    // RESET +0x0, RESET_DONE +0x8
constexpr std::uintptr_t ATOMIC_CLEAR = 0x3000;  // every APB register's write-1-to-clear alias
constexpr std::uint32_t RESET_IO_BANK0 = 1U << 5, RESET_PADS_BANK0 = 1U << 8, RESET_UART0 = 1U << 22;
constexpr std::uintptr_t XOSC = 0x40024000;  // CTRL +0x0, STATUS +0x4, STARTUP +0xC
constexpr std::uint32_t XOSC_RANGE_1_15MHZ = 0xAA0, XOSC_ENABLE = 0xFABU << 12, XOSC_STABLE = 1U << 31;
constexpr std::uint32_t XOSC_STARTUP_DELAY = 47;  // (12 MHz / 1000 + 128) / 256: about 1 ms
constexpr std::uintptr_t CLOCKS = 0x40008000;     // CLK_REF_CTRL +0x30, CLK_REF_SELECTED +0x38, CLK_PERI_CTRL +0x48
constexpr std::uint32_t CLK_REF_SRC_XOSC = 2, CLK_PERI_ENABLE = 1U << 11;  // CLK_PERI AUXSRC 0: clk_sys
constexpr std::uintptr_t IO_BANK0_GPIO0_CTRL = 0x40014004;
constexpr std::uint32_t FUNCSEL_UART = 2;
constexpr std::uintptr_t UART0 = 0x40034000;  // DR +0x0, FR +0x18, IBRD +0x24, FBRD +0x28, LCR_H +0x2C, CR +0x30
constexpr std::uint32_t FR_TXFF = 1U << 5, FR_BUSY = 1U << 3;
constexpr std::uint32_t LCR_H_8BIT_FIFO = 3U << 5 | 1U << 4, CR_UARTEN_TXE = 1U << 0 | 1U << 8;
constexpr std::uint32_t IBRD_115200 = 6, FBRD_115200 = 33;  // 12 MHz / (16 x 115200) = 6.5104: 6 + 33/64

}  // namespace

namespace chatrl::board {

void uart_init() noexcept {
  reg(XOSC + 0xC) = XOSC_STARTUP_DELAY;
  reg(XOSC + 0x0) = XOSC_RANGE_1_15MHZ | XOSC_ENABLE;
  while ((reg(XOSC + 0x4) & XOSC_STABLE) == 0U) {
  }
  reg(CLOCKS + 0x30) = CLK_REF_SRC_XOSC;
  while ((reg(CLOCKS + 0x38) & (1U << CLK_REF_SRC_XOSC)) == 0U) {
  }
  reg(CLOCKS + 0x48) = CLK_PERI_ENABLE;
  const std::uint32_t blocks = RESET_IO_BANK0 | RESET_PADS_BANK0 | RESET_UART0;
  reg(RESETS + ATOMIC_CLEAR) = blocks;
  while ((reg(RESETS + 0x8) & blocks) != blocks) {
  }
  reg(UART0 + 0x24) = IBRD_115200;
  reg(UART0 + 0x28) = FBRD_115200;
  reg(UART0 + 0x2C) = LCR_H_8BIT_FIFO;  // also latches the divisors
  reg(UART0 + 0x30) = CR_UARTEN_TXE;
  reg(IO_BANK0_GPIO0_CTRL) = FUNCSEL_UART;
}

void uart_put(std::uint8_t byte) noexcept {
  while ((reg(UART0 + 0x18) & FR_TXFF) != 0U) {
  }
  reg(UART0 + 0x0) = byte;
}

void uart_drain() noexcept {
  while ((reg(UART0 + 0x18) & FR_BUSY) != 0U) {
  }
}

}  // namespace chatrl::board
