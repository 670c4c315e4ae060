/* SPDX-License-Identifier: MIT */
/* mps2-an385.ld: Arm MPS2 AN385 (Cortex-M3, no FPU) as QEMU 7.2 models it (`info mtree`): the same map as
 * AN386, ZBT SSRAM1 at 0x0 (4 MiB) for code and vectors, SSRAM2/3 at 0x20000000 (4 MiB) for data and stack.
 * Kept as its own file so a board with a different map is a one-file change. */
MEMORY
{
  FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 4M
  RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}
ENTRY(Reset_Handler)
INCLUDE sections.ld
