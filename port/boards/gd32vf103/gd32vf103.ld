/* SPDX-License-Identifier: MIT */
/* gd32vf103.ld: GigaDevice GD32VF103CB (Nuclei Bumblebee core, RV32IMAC; e.g. the Sipeed Longan Nano): 128 KiB of
 * flash at 0x08000000 (aliased at 0x0, where the core starts when BOOT0 is low: _start jumps to its link address
 * first) and 32 KiB of SRAM at 0x20000000. The smallest RAM of the three examples: the default 16 KiB stack would
 * leave 16 KiB, so this board reserves 8 KiB (chatrl-hello uses about 500 B, the agents about 1-5 KiB). The
 * 78 KiB Mountain Car agent does not fit; port/README.md lists what does. User manual, section 2 (memory map). */
MEMORY
{
  FLASH (rx)  : ORIGIN = 0x08000000, LENGTH = 128K
  RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 32K
}
__stack_size = 8K;
ENTRY(_start)
INCLUDE sections.ld
