/* SPDX-License-Identifier: MIT */
/* mps2-an500.ld: Arm MPS2 AN500 (Cortex-M7, FPv5 double precision) as QEMU 7.2 models it (`info mtree -f`):
 * mps.ssram1 at 0x0 (4 MiB, aliased at 0x400000) holds code and the vector table, mps.ssram23 at 0x20000000
 * (4 MiB) data and the stack; the same map as AN385/AN386. No caches are modelled, so none is enabled. */
MEMORY
{
  FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 4M
  RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}
ENTRY(Reset_Handler)
INCLUDE sections.ld
