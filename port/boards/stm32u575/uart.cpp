// SPDX-License-Identifier: MIT
// stm32u575/uart.cpp: the STM32U575's USART1 for uart_console.cpp: TX on PA9 (alternate function 7), which the
// NUCLEO-U575ZI-Q wires to its ST-LINK's virtual COM port; 115200 8N1. Clock: the core comes out of reset on MSIS
// at 4 MHz and USART1's kernel clock defaults to PCLK2 = 4 MHz, so init only gates the clocks on, muxes the pin
// and sets BRR = 4 MHz / 115200 = 35 (0.8 % fast); a real application would raise the clock (voltage scaling,
// PLL1, flash wait states) first and recompute BRR. Non-secure register aliases (TZEN = 0). Addresses and fields:
// RM0456, sections 2.3 (memory map), 11.8 (RCC AHB2ENR1, APB2ENR), 13.4 (GPIO) and 67.8 (USART). Built, never run.
#include "../uart.hpp"

#include <cstdint>

namespace {

constexpr std::uintptr_t RCC = 0x46020C00;  // AHB2ENR1 +0x8C, APB2ENR +0xA4
constexpr std::uint32_t AHB2ENR1_GPIOAEN = 1U << 0, APB2ENR_USART1EN = 1U << 14;
constexpr std::uintptr_t GPIOA = 0x42020000;  // MODER +0x00, AFRH +0x24
constexpr std::uint32_t PA9_MODER_SHIFT = 18, MODER_ALTERNATE = 2, PA9_AFRH_SHIFT = 4, AF7_USART1 = 7;
constexpr std::uintptr_t USART1 = 0x40013800;  // CR1 +0x00, BRR +0x0C, ISR +0x1C, TDR +0x28
constexpr std::uint32_t CR1_UE = 1U << 0, CR1_TE = 1U << 3, ISR_TXE = 1U << 7, ISR_TC = 1U << 6;
constexpr std::uint32_t BRR_115200_AT_4MHZ = 35;

}  // namespace

namespace chatrl::board {

void uart_init() noexcept {
  reg(RCC + 0x8C) |= AHB2ENR1_GPIOAEN;
  reg(RCC + 0xA4) |= APB2ENR_USART1EN;
  const std::uint32_t enabled = reg(RCC + 0xA4);  // read back: the clock is on before the first USART access
  static_cast<void>(enabled);
  reg(GPIOA + 0x00) = (reg(GPIOA + 0x00) & ~(3U << PA9_MODER_SHIFT)) | MODER_ALTERNATE << PA9_MODER_SHIFT;
  reg(GPIOA + 0x24) = (reg(GPIOA + 0x24) & ~(0xFU << PA9_AFRH_SHIFT)) | AF7_USART1 << PA9_AFRH_SHIFT;
  reg(USART1 + 0x0C) = BRR_115200_AT_4MHZ;
  reg(USART1 + 0x00) = CR1_TE | CR1_UE;
}

void uart_put(std::uint8_t byte) noexcept {
  while ((reg(USART1 + 0x1C) & ISR_TXE) == 0U) {
  }
  reg(USART1 + 0x28) = byte;
}

void uart_drain() noexcept {
  while ((reg(USART1 + 0x1C) & ISR_TC) == 0U) {
  }
}

}  // namespace chatrl::board
