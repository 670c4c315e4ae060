# SPDX-License-Identifier: MIT
# qemu-machine.sh, sourced by the bench/mcu scripts: the QEMU board each chatrl MCU core runs on.
# qemu_machine CPU ARM_QEMU RISCV_QEMU sets `machine` (an array of QEMU options) and `emulator` for CPU (m4:
# mps2-an386; m3 and m0plus: mps2-an385, as Armv6-M runs unchanged on the M3, port/README.md; m33: mps2-an505; m7:
# mps2-an500; rv32: virt without firmware); returns 1 for an unknown CPU.
qemu_machine() {
  emulator="$2"
  case "$1" in
    m4) machine=(-M mps2-an386) ;;
    m3|m0plus) machine=(-M mps2-an385) ;;
    m33) machine=(-M mps2-an505) ;;
    m7) machine=(-M mps2-an500) ;;
    rv32) machine=(-M virt -bios none); emulator="$3" ;;
    *) return 1 ;;
  esac
}
