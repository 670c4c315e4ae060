# SPDX-License-Identifier: MIT
# toolchain-common.cmake: the cross settings every chatrl MCU toolchain file shares. Those files set
# CHATRL_MCU_CPU_FLAGS and CHATRL_MCU_BOARD (the linker script's and QEMU machine's name) and, for a non-Arm core,
# CHATRL_MCU_TRIPLE, CHATRL_MCU_LIBC_{COMPILE,LINK}_FLAGS and CHATRL_MCU_CXX_FLAGS, then include this one. Flags follow the
# research notes: no exceptions, RTTI or thread-safe statics (no libstdc++ runtime support needed), one section
# per function and object so --gc-sections drops what is unused, a small libc (newlib-nano on Arm, picolibc on
# RISC-V), and no crt0 (port/mcu/startup*.c and runtime.c are the start-up). Compiler checks build a static
# library, so they need neither the linker script nor the start-up code.
set(CMAKE_SYSTEM_NAME Generic)
if(NOT DEFINED CHATRL_MCU_TRIPLE)
  set(CHATRL_MCU_TRIPLE arm-none-eabi)
  set(CMAKE_SYSTEM_PROCESSOR arm)
endif()
# The C library's specs: newlib-nano's on the link only (as the M4/M3 builds always had it); picolibc's also on
# the compile, for its headers (CMake repeats the compile flags on the link line, so a specs file given to both
# would be read twice, which GCC refuses).
if(NOT DEFINED CHATRL_MCU_LIBC_LINK_FLAGS)
  set(CHATRL_MCU_LIBC_LINK_FLAGS "--specs=nano.specs")
endif()

set(CMAKE_C_COMPILER ${CHATRL_MCU_TRIPLE}-gcc)
set(CMAKE_CXX_COMPILER ${CHATRL_MCU_TRIPLE}-g++)
set(CMAKE_ASM_COMPILER ${CHATRL_MCU_TRIPLE}-gcc)
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)

set(_chatrl_common_flags "${CHATRL_MCU_CPU_FLAGS} ${CHATRL_MCU_LIBC_COMPILE_FLAGS} -ffunction-sections -fdata-sections")
set(CMAKE_C_FLAGS_INIT "${_chatrl_common_flags}")
set(CMAKE_CXX_FLAGS_INIT "${_chatrl_common_flags} ${CHATRL_MCU_CXX_FLAGS} -fno-exceptions -fno-rtti -fno-threadsafe-statics")
set(CMAKE_ASM_FLAGS_INIT "${CHATRL_MCU_CPU_FLAGS}")
set(CMAKE_EXE_LINKER_FLAGS_INIT "${CHATRL_MCU_CPU_FLAGS} ${CHATRL_MCU_LIBC_LINK_FLAGS} -nostartfiles -Wl,--gc-sections")

# Never pick up host headers or libraries (a host -I/usr/include breaks the target libc's headers).
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)

include(${CMAKE_CURRENT_LIST_DIR}/qemu.cmake)
chatrl_qemu_program(_chatrl_qemu_name "${CHATRL_MCU_BOARD}")
find_program(CHATRL_QEMU ${_chatrl_qemu_name})
if(CHATRL_QEMU AND NOT CHATRL_MCU_NO_EMULATOR)
  chatrl_qemu_command(CMAKE_CROSSCOMPILING_EMULATOR "${CHATRL_MCU_BOARD}" "${CHATRL_QEMU}")
endif()
