# SPDX-License-Identifier: MIT
# toolchain-common.cmake: the arm-none-eabi settings shared by toolchain-cortex-m4.cmake and -m3.cmake. Those
# files set CHATRL_MCU_CPU_FLAGS and CHATRL_MCU_BOARD, then include this one. Flags follow the research notes:
# no exceptions, RTTI or thread-safe statics (no libstdc++ runtime support needed), one section per function
# and object so --gc-sections drops what is unused, newlib-nano, and no crt0 (port/mcu/startup.c is the start-up).
# Compiler checks build a static library, so they need neither the linker script nor the start-up code.
set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR arm)

set(CMAKE_C_COMPILER arm-none-eabi-gcc)
set(CMAKE_CXX_COMPILER arm-none-eabi-g++)
set(CMAKE_ASM_COMPILER arm-none-eabi-gcc)
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)

set(_chatrl_common_flags "${CHATRL_MCU_CPU_FLAGS} -ffunction-sections -fdata-sections")
set(CMAKE_C_FLAGS_INIT "${_chatrl_common_flags}")
set(CMAKE_CXX_FLAGS_INIT "${_chatrl_common_flags} -fno-exceptions -fno-rtti -fno-threadsafe-statics")
set(CMAKE_ASM_FLAGS_INIT "${CHATRL_MCU_CPU_FLAGS}")
set(CMAKE_EXE_LINKER_FLAGS_INIT "${CHATRL_MCU_CPU_FLAGS} --specs=nano.specs -nostartfiles -Wl,--gc-sections")

# Never pick up host headers or libraries (a host -I/usr/include breaks newlib's headers).
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)

find_program(CHATRL_QEMU_ARM qemu-system-arm)
if(CHATRL_QEMU_ARM)
  include(${CMAKE_CURRENT_LIST_DIR}/qemu.cmake)
  chatrl_qemu_command(CMAKE_CROSSCOMPILING_EMULATOR "${CHATRL_MCU_BOARD}" "${CHATRL_QEMU_ARM}")
endif()
