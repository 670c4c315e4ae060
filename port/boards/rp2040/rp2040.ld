/* SPDX-License-Identifier: MIT */
/* rp2040.ld: Raspberry Pi RP2040 (dual Cortex-M0+; chatrl uses core 0), e.g. the Raspberry Pi Pico. Code runs in
 * place from the external QSPI flash through the XIP window at 0x10000000 (the Pico's W25Q16JV: 2 MiB). Its
 * first 256 bytes are boot2, the second-stage loader that the boot ROM copies to SRAM and CRC-checks: it sets up
 * the flash for XIP, then sets VTOR to 0x10000100, loads SP and jumps through the vector table there. chatrl does
 * not ship a boot2: link the pico-sdk's (BSD-3-Clause, `boot_stage2/`, padded and checksummed) into the first
 * 256 bytes, or load the ELF with a debug probe. SRAM: 264 KiB at 0x20000000 (banks 0-3 striped, then 4 and 5). */
MEMORY
{
  FLASH (rx)  : ORIGIN = 0x10000100, LENGTH = 2048K - 256
  RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 264K
}
ENTRY(Reset_Handler)
INCLUDE sections.ld
