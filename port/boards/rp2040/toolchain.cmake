# SPDX-License-Identifier: MIT
# rp2040/toolchain.cmake: chatrl on a Raspberry Pi RP2040 (Cortex-M0+, Armv6-M), console on UART0 (GPIO0 = TX,
# 115200 8N1; uart.cpp). The worked example of port/README.md "Porting to a real board": the host build builds
# it (never runs it: no RP2040 under QEMU) and elf-checks it as Armv6-M. Use: cmake -B build/rp2040
# -DCMAKE_TOOLCHAIN_FILE=port/boards/rp2040/toolchain.cmake -DCMAKE_BUILD_TYPE=MinSizeRel; then link the
# pico-sdk's boot2 in front (rp2040.ld) or load programs/<name>.elf with a probe (openocd/pyOCD `load`).
set(CHATRL_MCU_CPU_FLAGS "-mcpu=cortex-m0plus -mthumb")
set(CHATRL_MCU_BOARD rp2040)
set(CHATRL_MCU_BOARD_DIR ${CMAKE_CURRENT_LIST_DIR})
set(CHATRL_MCU_CONSOLE ${CMAKE_CURRENT_LIST_DIR}/../uart_console.cpp ${CMAKE_CURRENT_LIST_DIR}/uart.cpp)
set(CHATRL_MCU_ISA armv6-m)
set(CHATRL_MCU_NO_EMULATOR ON)
include(${CMAKE_CURRENT_LIST_DIR}/../../mcu/toolchain-common.cmake)
