# SPDX-License-Identifier: MIT
# toolchain-cortex-m33.cmake: Cortex-M33 (Armv8-M Mainline with the DSP extension and the single-precision FPv5
# FPU), hard-float ABI (multilib thumb/v8-m.main+fp/hard), on QEMU's mps2-an505 board, Secure state only. The DSP
# fast paths are on (GCC's cortex-m33 has +dsp: __ARM_FEATURE_DSP); the elf-check rejects VFP arithmetic.
set(CHATRL_MCU_CPU_FLAGS "-mcpu=cortex-m33 -mthumb -mfloat-abi=hard -mfpu=fpv5-sp-d16")
set(CHATRL_MCU_BOARD mps2-an505)
include(${CMAKE_CURRENT_LIST_DIR}/toolchain-common.cmake)
