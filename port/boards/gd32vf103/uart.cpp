// SPDX-License-Identifier: MIT
// gd32vf103/uart.cpp: the GD32VF103's USART0 for uart_console.cpp: TX on PA9, 115200 8N1. Clock: the chip comes
// out of reset on the 8 MHz internal RC oscillator (IRC8M) with the APB2 bus undivided, so init gates the clocks
// on, sets PA9 to alternate-function push-pull and BAUD = 8 MHz / 115200 = 69.4 -> 69 (0.6 % fast); a real
// application would start the PLL (up to 108 MHz) and recompute BAUD. The register layout is STM32F1-style.
// Addresses and fields: GD32VF103 user manual, sections 5.3 (RCU APB2EN), 7.5 (GPIO CTL1) and 16.4 (USART).
// Built by the host build, never run.
#include "../uart.hpp"

#include <cstdint>

namespace {

constexpr std::uintptr_t RCU_APB2EN = 0x40021018;
constexpr std::uint32_t APB2EN_PAEN = 1U << 2, APB2EN_USART0EN = 1U << 14;
constexpr std::uintptr_t GPIOA_CTL1 = 0x40010804;  // pins 8-15, four bits each: CTL (2) then MD (2)
constexpr std::uint32_t PA9_SHIFT = 4, AF_PUSH_PULL_50MHZ = 0xB;
constexpr std::uintptr_t USART0 = 0x40013800;  // STAT +0x0, DATA +0x4, BAUD +0x8, CTL0 +0xC
constexpr std::uint32_t STAT_TBE = 1U << 7, STAT_TC = 1U << 6, CTL0_UEN = 1U << 13, CTL0_TEN = 1U << 3;
constexpr std::uint32_t BAUD_115200_AT_8MHZ = 69;

}  // namespace

namespace chatrl::board {

void uart_init() noexcept {
  reg(RCU_APB2EN) |= APB2EN_PAEN | APB2EN_USART0EN;
  reg(GPIOA_CTL1) = (reg(GPIOA_CTL1) & ~(0xFU << PA9_SHIFT)) | AF_PUSH_PULL_50MHZ << PA9_SHIFT;
  reg(USART0 + 0x8) = BAUD_115200_AT_8MHZ;
  reg(USART0 + 0xC) = CTL0_UEN | CTL0_TEN;
}

void uart_put(std::uint8_t byte) noexcept {
  while ((reg(USART0 + 0x0) & STAT_TBE) == 0U) {
  }
  reg(USART0 + 0x4) = byte;
}

void uart_drain() noexcept {
  while ((reg(USART0 + 0x0) & STAT_TC) == 0U) {
  }
}

}  // namespace chatrl::board
