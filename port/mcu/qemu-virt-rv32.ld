/* SPDX-License-Identifier: MIT */
/* qemu-virt-rv32.ld: QEMU 7.2's RISC-V `virt` board (qemu-system-riscv32 -M virt -bios none; `info mtree -f`):
 * 128 MiB of RAM at 0x80000000 and nothing else writable that needs no set-up. With -bios none the reset ROM at
 * 0x1000 jumps to 0x80000000, so "FLASH" is the first 4 MiB of RAM (the image, _start first) and RAM the next
 * 4 MiB; .data is still copied from its load image, so the same script shape fits a part with real flash. */
MEMORY
{
  FLASH (rx)  : ORIGIN = 0x80000000, LENGTH = 4M
  RAM   (rwx) : ORIGIN = 0x80400000, LENGTH = 4M
}
ENTRY(_start)
INCLUDE sections.ld
