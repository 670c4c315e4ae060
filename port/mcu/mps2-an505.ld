/* SPDX-License-Identifier: MIT */
/* mps2-an505.ld: Arm MPS2+ AN505 (Cortex-M33 in the IoT Kit / SSE-200 subsystem, TrustZone) as QEMU 7.2 models it
 * (`info mtree -f`). The core resets in the Secure state with its vector table at INITSVTOR = 0x10000000, the
 * Secure alias of ssram-0 (4 MiB; Non-secure at 0x0), which holds code and the table; ssram-1 and ssram-2 (2 MiB
 * each) sit back to back at 0x28000000, the Secure alias, for data and the stack. The IDAU marks addresses with
 * bit 28 set Secure; the SAU is left off and the MPCs at reset, so everything here runs Secure, no NS world. */
MEMORY
{
  FLASH (rx)  : ORIGIN = 0x10000000, LENGTH = 4M
  RAM   (rwx) : ORIGIN = 0x28000000, LENGTH = 4M
}
ENTRY(Reset_Handler)
INCLUDE sections.ld
