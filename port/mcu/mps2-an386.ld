/* SPDX-License-Identifier: MIT */
/* mps2-an386.ld: Arm MPS2 AN386 (Cortex-M4F) as QEMU 7.2 models it (`info mtree`): ZBT SSRAM1 at 0x0, 4 MiB,
 * holds code and the vector table; SSRAM2/3 at 0x20000000, 4 MiB, holds data and the stack. A real board
 * changes only the ORIGIN/LENGTH of these two regions (for example flash at 0x08000000 on an STM32). */
MEMORY
{
  FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 4M
  RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}
ENTRY(Reset_Handler)
INCLUDE sections.ld
