# SPDX-License-Identifier: MIT
# gd32vf103/toolchain.cmake: chatrl on a GigaDevice GD32VF103 (RV32IMAC: the same flags, compiler and picolibc as
# port/mcu/toolchain-rv32.cmake), console on USART0 (PA9 = TX, 115200 8N1; uart.cpp). The worked example of
# port/README.md "Porting to a real board": the host build builds it (never runs it) and elf-checks it. Flash
# programs/<name>.elf with openocd (a JTAG probe) or dfu-util after objcopy -O binary (BOOT0 high: USB DFU).
set(CHATRL_MCU_BOARD gd32vf103)
set(CHATRL_MCU_BOARD_DIR ${CMAKE_CURRENT_LIST_DIR})
set(CHATRL_MCU_CONSOLE ${CMAKE_CURRENT_LIST_DIR}/../uart_console.cpp ${CMAKE_CURRENT_LIST_DIR}/uart.cpp)
set(CHATRL_MCU_NO_EMULATOR ON)
include(${CMAKE_CURRENT_LIST_DIR}/../../mcu/toolchain-rv32.cmake)
