# SPDX-License-Identifier: MIT
# toolchain-rv32.cmake: RISC-V RV32IMAC (integer, multiply/divide, atomics, compressed; no FPU), ILP32 soft-float
# ABI, with Debian's riscv64-unknown-elf-gcc (its rv32imac/ilp32 multilib) and picolibc, on QEMU's `virt` board
# (qemu-system-riscv32 -M virt -bios none). Any float or double operation would show up as a libgcc soft-float call
# (__addsf3, __muldf3, ...) and any F/D instruction in the disassembly, which the elf-check (ISA rv32) rejects.
# Debian ships no libstdc++ for riscv64-unknown-elf. chatrl's MCU path needs only header-only parts of the C++17
# library (<array>, <type_traits>, <utility>, <limits>, <cstdint>, <cstddef>, <cstring>) and links none of it, so
# this build reads the target-neutral libstdc++ 12 headers of libstdc++-arm-none-eabi-dev (the same GCC 12.2)
# with the Armv7-M c++config.h (its settings: newlib-style C library, atomic builtins; none reaches code chatrl
# uses). No libstdc++ or libsupc++ library is linked: a program needing one fails to link, loudly.
set(CHATRL_MCU_TRIPLE riscv64-unknown-elf)
set(CMAKE_SYSTEM_PROCESSOR riscv32)
set(CHATRL_MCU_CPU_FLAGS "-march=rv32imac -mabi=ilp32")
set(CHATRL_MCU_LIBC_COMPILE_FLAGS "--specs=picolibc.specs")
# g++ would add -lstdc++, which does not exist here (and GCC 12 has no -nostdlib++): link picolibc and libgcc
# by hand, at the end of the line, as picolibc.specs' own *lib would.
# --no-warn-rwx-segments: .init_array is writable by ELF convention and sits in the FLASH segment with the code;
# this ld warns about that (arm-none-eabi's is built not to), and on a part with flash nothing can write it.
set(CHATRL_MCU_LIBC_LINK_FLAGS "-nodefaultlibs -Wl,--no-warn-rwx-segments")
set(CMAKE_CXX_STANDARD_LIBRARIES_INIT "-Wl,--start-group -lc -lgcc -Wl,--end-group")
set(CMAKE_C_STANDARD_LIBRARIES_INIT "-Wl,--start-group -lc -lgcc -Wl,--end-group")
if(NOT DEFINED CHATRL_MCU_BOARD)  # a real RV32 board (port/boards/gd32vf103) sets its own first
  set(CHATRL_MCU_BOARD qemu-virt-rv32)
endif()
set(CHATRL_MCU_ISA rv32)
file(GLOB _chatrl_libstdcxx_dirs LIST_DIRECTORIES true /usr/include/newlib/c++/12*)
list(SORT _chatrl_libstdcxx_dirs)
list(POP_BACK _chatrl_libstdcxx_dirs _chatrl_libstdcxx)
if(NOT _chatrl_libstdcxx OR NOT EXISTS ${_chatrl_libstdcxx}/arm-none-eabi/thumb/v7-m/nofp/bits/c++config.h)
  message(FATAL_ERROR "toolchain-rv32.cmake: needs the libstdc++ 12 headers in /usr/include/newlib/c++/12* "
                      "(Debian package libstdc++-arm-none-eabi-dev; tools/install-deps installs it)")
endif()
set(CHATRL_MCU_CXX_FLAGS "-isystem ${_chatrl_libstdcxx} -isystem ${_chatrl_libstdcxx}/arm-none-eabi/thumb/v7-m/nofp")
include(${CMAKE_CURRENT_LIST_DIR}/toolchain-common.cmake)
