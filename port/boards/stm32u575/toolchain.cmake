# SPDX-License-Identifier: MIT
# stm32u575/toolchain.cmake: chatrl on an ST STM32U575 (Cortex-M33, FPv5 single precision, hard-float ABI; the
# same flags as port/mcu/toolchain-cortex-m33.cmake), console on USART1 = the NUCLEO-U575ZI-Q's ST-LINK virtual COM
# port (PA9 = TX, 115200 8N1; uart.cpp). The worked example of port/README.md "Porting to a real board": the host
# build builds it (never runs it) and elf-checks it. Flash programs/<name>.elf with STM32CubeProgrammer or
# openocd (`program <elf> verify reset`).
set(CHATRL_MCU_CPU_FLAGS "-mcpu=cortex-m33 -mthumb -mfloat-abi=hard -mfpu=fpv5-sp-d16")
set(CHATRL_MCU_BOARD stm32u575)
set(CHATRL_MCU_BOARD_DIR ${CMAKE_CURRENT_LIST_DIR})
set(CHATRL_MCU_CONSOLE ${CMAKE_CURRENT_LIST_DIR}/../uart_console.cpp ${CMAKE_CURRENT_LIST_DIR}/uart.cpp)
set(CHATRL_MCU_NO_EMULATOR ON)
include(${CMAKE_CURRENT_LIST_DIR}/../../mcu/toolchain-common.cmake)
