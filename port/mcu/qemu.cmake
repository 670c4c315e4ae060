# SPDX-License-Identifier: MIT
# qemu.cmake: the one place that says how a chatrl board runs under QEMU 7.2 (machine name, semihosting on, no
# display or monitor, semihosting console on QEMU's stdout). Included by the toolchain files (for
# CMAKE_CROSSCOMPILING_EMULATOR) and by the host build (port/cmake/mcu_tests.cmake, for the host-vs-MCU diffs).
# The CPU is fixed by the machine: mps2-an386 is a Cortex-M4F, mps2-an385 a Cortex-M3 (research notes, sec. 2).

# chatrl_qemu_command(<out-var> <board> <qemu-executable>): the command line, up to and including -kernel.
function(chatrl_qemu_command out board qemu)
  set(${out} "${qemu}" -M "${board}" -nographic -monitor none -semihosting-config enable=on,target=native
      -kernel PARENT_SCOPE)
endfunction()
