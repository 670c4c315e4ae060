/* SPDX-License-Identifier: MIT */
/* stm32u575.ld: ST STM32U575ZI (Cortex-M33 with FPU and TrustZone; NUCLEO-U575ZI-Q), TrustZone disabled (option
 * byte TZEN = 0, as shipped), so the non-secure aliases apply. Flash: 2 MiB at 0x08000000, where the core boots
 * (BOOT0 low). SRAM1 (192 KiB at 0x20000000), SRAM2 (64 KiB at 0x20030000) and SRAM3 (512 KiB at 0x20040000) are
 * contiguous: 768 KiB. Reference manual RM0456, section 2.3 (memory map). */
MEMORY
{
  FLASH (rx)  : ORIGIN = 0x08000000, LENGTH = 2048K
  RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 768K
}
ENTRY(Reset_Handler)
INCLUDE sections.ld
