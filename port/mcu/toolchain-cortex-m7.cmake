# SPDX-License-Identifier: MIT
# toolchain-cortex-m7.cmake: Cortex-M7 with the double-precision FPv5 FPU, hard-float ABI (multilib
# thumb/v7e-m+dp/hard), on QEMU's mps2-an500 board. The agent path is integer-only: as on the M4 the FPU is
# enabled at reset only so that FP code cannot fault, and the elf-check rejects any VFP arithmetic instruction.
# Armv7E-M: the DSP fast paths (SMLAD, SMMULR, QSUB, SSAT; core/include/chatrl/detail/arm_dsp.hpp) are on.
set(CHATRL_MCU_CPU_FLAGS "-mcpu=cortex-m7 -mthumb -mfloat-abi=hard -mfpu=fpv5-d16")
set(CHATRL_MCU_BOARD mps2-an500)
include(${CMAKE_CURRENT_LIST_DIR}/toolchain-common.cmake)
