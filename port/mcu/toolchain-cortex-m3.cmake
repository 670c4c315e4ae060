# SPDX-License-Identifier: MIT
# toolchain-cortex-m3.cmake: Cortex-M3, no FPU, soft-float ABI (multilib thumb/v7-m/nofp), on QEMU's mps2-an385
# board. Used by the `arm-m3` preset and the host build's MCU sub-build. Any float or double operation would show
# up here as an __aeabi_f*/__aeabi_d* call, which is what the elf-check test looks for.
set(CHATRL_MCU_CPU_FLAGS "-mcpu=cortex-m3 -mthumb")
set(CHATRL_MCU_BOARD mps2-an385)
include(${CMAKE_CURRENT_LIST_DIR}/toolchain-common.cmake)
