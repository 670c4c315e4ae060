# SPDX-License-Identifier: MIT
# toolchain-cortex-m0plus.cmake: Cortex-M0+ (Armv6-M: no DSP, no saturation, no 32x32->64 multiply, no divide,
# 16-bit Thumb plus BL/MRS/MSR/DMB/DSB/ISB), soft-float ABI (multilib thumb/v6-m/nofp). QEMU 7.2 has no M0+
# board with enough RAM, so the `arm-m0plus` preset runs it on mps2-an385's Cortex-M3: Armv6-M is a subset of
# Armv7-M, so an Armv6-M binary runs unchanged there, and the elf-check (ISA armv6-m) disassembles the whole ELF
# and rejects every instruction that is not Armv6-M, so the M3 can never have run a Thumb-2 instruction for it.
set(CHATRL_MCU_CPU_FLAGS "-mcpu=cortex-m0plus -mthumb")
set(CHATRL_MCU_BOARD mps2-an385)
set(CHATRL_MCU_ISA armv6-m)
include(${CMAKE_CURRENT_LIST_DIR}/toolchain-common.cmake)
