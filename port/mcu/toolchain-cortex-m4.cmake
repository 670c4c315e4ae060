# SPDX-License-Identifier: MIT
# toolchain-cortex-m4.cmake: Cortex-M4F with the single-precision FPU, hard-float ABI (multilib
# thumb/v7e-m+fp/hard), on QEMU's mps2-an386 board. Used by the `arm-m4` preset and the host build's MCU
# sub-build. chatrl's agent path is integer-only; the FPU is enabled at reset only so that FP code cannot fault.
set(CHATRL_MCU_CPU_FLAGS "-mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16")
set(CHATRL_MCU_BOARD mps2-an386)
include(${CMAKE_CURRENT_LIST_DIR}/toolchain-common.cmake)
