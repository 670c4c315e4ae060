/* SPDX-License-Identifier: MIT */
/* sections.ld: the output sections every chatrl board shares, Cortex-M and RISC-V; a board script defines MEMORY
 * with regions FLASH (code, read-only data, .data load image) and RAM (.data, .bss, stack) and then INCLUDEs this.
 * .isr_vector comes first in FLASH: a Cortex-M reads SP and PC from its first two words at reset, and on RISC-V
 * it holds _start, where the reset jumps. RISC-V's small-data sections (.sdata, .sbss, .srodata) join their big
 * ones: no gp-relative addressing is set up (no __global_pointer$), so the linker never relaxes to gp.
 * .data is linked at RAM and loaded at FLASH (runtime.c copies it), so the image also works from real flash.
 * There is no heap section and no `end` symbol on purpose: nothing may allocate (see the --wrap link check).
 * The board script names the ENTRY (Reset_Handler on Cortex-M, _start on RISC-V): only debuggers and QEMU's
 * ELF loader read it. */

__stack_top = ORIGIN(RAM) + LENGTH(RAM);
/* checked below: .bss must leave this much below __stack_top; a board script may set less before INCLUDE */
__stack_size = DEFINED(__stack_size) ? __stack_size : 16K;

SECTIONS
{
  .isr_vector : { KEEP(*(.isr_vector)) } > FLASH

  .text :
  {
    *(.text .text.*)
    KEEP(*(.init))
    KEEP(*(.fini))
    *(.rodata .rodata.* .srodata .srodata.*)
    . = ALIGN(4);
  } > FLASH

  .ARM.extab : { *(.ARM.extab* .gnu.linkonce.armextab.*) } > FLASH
  .ARM.exidx : { __exidx_start = .; *(.ARM.exidx* .gnu.linkonce.armexidx.*) __exidx_end = .; } > FLASH

  .preinit_array : { PROVIDE_HIDDEN(__preinit_array_start = .); KEEP(*(.preinit_array*)) PROVIDE_HIDDEN(__preinit_array_end = .); } > FLASH
  .init_array : { PROVIDE_HIDDEN(__init_array_start = .); KEEP(*(SORT(.init_array.*))) KEEP(*(.init_array*)) PROVIDE_HIDDEN(__init_array_end = .); } > FLASH
  .fini_array : { PROVIDE_HIDDEN(__fini_array_start = .); KEEP(*(SORT(.fini_array.*))) KEEP(*(.fini_array*)) PROVIDE_HIDDEN(__fini_array_end = .); } > FLASH

  .data : ALIGN(4)
  {
    __data_start = .;
    *(.data .data.* .sdata .sdata.*)
    . = ALIGN(4);
    __data_end = .;
  } > RAM AT > FLASH
  __data_load = LOADADDR(.data);

  .bss (NOLOAD) : ALIGN(4)
  {
    __bss_start__ = .;
    *(.bss .bss.* .sbss .sbss.* COMMON)
    . = ALIGN(4);
    __bss_end__ = .;
  } > RAM

  ASSERT(__bss_end__ + __stack_size <= __stack_top, "chatrl: .data + .bss leave less than __stack_size for the stack")

  /DISCARD/ : { *(.note.GNU-stack) }
}
