# SPDX-License-Identifier: MIT
# qemu.cmake: the one place that says how a chatrl board runs under QEMU 7.2 (emulator, machine, semihosting on, no
# display or monitor, semihosting console on QEMU's stdout). Included by the toolchain files (for
# CMAKE_CROSSCOMPILING_EMULATOR), by the host build (port/cmake/mcu_tests.cmake, for the host-vs-MCU diffs) and by
# bench/mcu through `cmake -P`. The CPU is fixed by the machine: mps2-an386 is a Cortex-M4F, mps2-an385 a
# Cortex-M3 (which also runs the Armv6-M M0+ builds), mps2-an500 a Cortex-M7, mps2-an505 a Cortex-M33; the RISC-V
# `virt` board gets an RV32GC core (rv32imac code runs on it). -bios none: no OpenSBI, QEMU jumps to 0x80000000.

# chatrl_qemu_program(<out-var> <board>): the emulator's executable name for <board>.
function(chatrl_qemu_program out board)
  if(board STREQUAL "qemu-virt-rv32")
    set(${out} qemu-system-riscv32 PARENT_SCOPE)
  else()
    set(${out} qemu-system-arm PARENT_SCOPE)
  endif()
endfunction()

# chatrl_qemu_command(<out-var> <board> <qemu-executable>): the command line, up to and including -kernel.
function(chatrl_qemu_command out board qemu)
  if(board STREQUAL "qemu-virt-rv32")
    set(machine -M virt -bios none)
  else()
    set(machine -M "${board}")
  endif()
  set(${out} "${qemu}" ${machine} -nographic -monitor none -semihosting-config enable=on,target=native
      -kernel PARENT_SCOPE)
endfunction()
