# SPDX-License-Identifier: MIT
# check_elf.cmake: cmake -P script, the post-link half of chatrl's "integer-only, no heap" promise for one ELF.
#   cmake -DELF=<elf> -DNM=<nm> -DOBJDUMP=<objdump> -DFPU=<ON|OFF> [-DISA=<armv6-m|rv32>] -P check_elf.cmake
# Fails if the ELF defines or references an allocator (malloc, _sbrk, sbrk, operator new, ...; the --wrap link
# should already have stopped those) or any floating-point code: a soft-float build shows float and double
# arithmetic as __aeabi_f*/__aeabi_d* (and __aeabi_*2f/2d conversions) or libgcc's __addsf3-style names, and a
# hard-float build (FPU=ON) as VFP arithmetic, comparison and conversion instructions in the disassembly.
# ISA=armv6-m (Cortex-M0+) also requires every instruction to be Armv6-M: 16-bit Thumb except CBZ/CBNZ/IT, and
# of the 32-bit encodings only BL, MRS, MSR, DMB, DSB, ISB (so no UMULL/SMULL/SMLAL, no DSP, no VFP, no Thumb-2
# data processing), as the M0+ build runs on a Cortex-M3 board that would execute them. ISA=rv32 rejects any F/D
# extension instruction. Prints each offending symbol or instruction line (the first 20).
cmake_policy(VERSION 3.21)  # -P scripts start with no policies set (CMP0007: keep empty list items)
foreach(var ELF NM OBJDUMP FPU)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "check_elf.cmake: -D${var}=... is required")
  endif()
endforeach()
if(NOT EXISTS "${ELF}")
  message(FATAL_ERROR "${ELF}: error: no such file (build the program first)")
endif()

execute_process(COMMAND ${NM} "${ELF}" OUTPUT_VARIABLE symbols RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${ELF}: error: ${NM} failed (${rc})")
endif()
string(REPLACE "\n" ";" symbol_lines "${symbols}")

set(failures "")
foreach(line IN LISTS symbol_lines)
  # nm line: [address] type name
  if(line MATCHES " ([A-Za-z]) ([^ ]+)$")
    set(sym "${CMAKE_MATCH_2}")
    if(sym MATCHES "^(__wrap_)?(_?malloc|_malloc_r|_?calloc|_calloc_r|_?realloc|_realloc_r|_?free|_free_r|_?sbrk|_sbrk_r|_?memalign|_memalign_r|aligned_alloc|posix_memalign)$"
       OR sym MATCHES "^_Zn[wa]")  # operator new / new[]
      list(APPEND failures "heap symbol: ${line}")
    elseif(sym MATCHES "^__aeabi_([a-z]*2[fd]|[fd][a-z0-9]*)$"              # soft-float EABI helpers
           OR sym MATCHES "^__(add|sub|mul|div|neg)[sdt]f[23]$"             # libgcc soft-fp names
           OR sym MATCHES "^__(eq|ne|lt|le|gt|ge|unord|cmp)[sdt]f2$"
           OR sym MATCHES "^__(float|fix|extend|trunc)[a-z]*[sdt]f"
           OR sym MATCHES "^(sqrt|exp|log|log2|log10|pow|sin|cos|tan|atan2?|floor|ceil|fabs|round|lround|fmod)f?$")
      list(APPEND failures "float symbol: ${line}")
    endif()
  endif()
endforeach()

set(vfp_count 0)
set(isa_count 0)
if(FPU OR ISA)
  # --show-raw-insn for ISA=armv6-m: a 32-bit Thumb encoding prints as two 4-digit halfwords.
  execute_process(COMMAND ${OBJDUMP} -d "${ELF}" OUTPUT_VARIABLE disassembly RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${ELF}: error: ${OBJDUMP} failed (${rc})")
  endif()
  string(REPLACE "\n" ";" insn_lines "${disassembly}")
  set(insn_count 0)
  foreach(line IN LISTS insn_lines)
    # "  addr:\t<raw>\t<mnemonic>\t<operands>"; data in code prints as .word/.short (skipped).
    if(NOT line MATCHES "^ *[0-9a-f]+:\t([0-9a-f ]+)\t([a-z][a-z0-9.]*)")
      continue()
    endif()
    set(raw "${CMAKE_MATCH_1}")
    set(mnemonic "${CMAKE_MATCH_2}")
    math(EXPR insn_count "${insn_count} + 1")
    # VFP arithmetic, comparisons and conversions. Moves, loads/stores and push/pop (vmov, vldr, vstr, vpush,
    # vpop, vldm, vstm) are allowed: GCC spills 64-bit integers into d-registers on hard-float targets, which
    # is data movement, not floating point.
    if(FPU AND mnemonic MATCHES "^v(add|sub|mul|nmul|div|sqrt|abs|neg|fma|fms|fnma|fnms|mla|mls|nmla|nmls|cvt|cvtr|cmp|cmpe|mrs|sel|maxnm|minnm|rint)")
      math(EXPR vfp_count "${vfp_count} + 1")
      if(vfp_count LESS_EQUAL 20)
        list(APPEND failures "FPU instruction: ${line}")
      endif()
    endif()
    set(bad OFF)
    if(ISA STREQUAL "armv6-m")
      if(raw MATCHES "^[0-9a-f][0-9a-f][0-9a-f][0-9a-f] [0-9a-f][0-9a-f][0-9a-f][0-9a-f]")  # 32-bit encoding
        if(NOT mnemonic MATCHES "^(bl|mrs|msr|dmb|dsb|isb)$")
          set(bad ON)
        endif()
      elseif(mnemonic MATCHES "^(cbn?z|it[te]*)$")  # 16-bit, but Armv7-M only
        set(bad ON)
      endif()
    elseif(ISA STREQUAL "rv32")
      # F and D (and their compressed forms): loads/stores, arithmetic, moves, conversions, comparisons, fcsr.
      if(mnemonic MATCHES "^(c\\.)?f(l[wd]|s[wd]|l[wd]sp|s[wd]sp|add|sub|mul|div|sqrt|min|max|madd|msub|nmadd|nmsub|sgnj|cvt|mv|eq|lt|le|class|neg|abs)"
         OR mnemonic MATCHES "^(fr|fs)(csr|rm|flags)")
        set(bad ON)
      endif()
    elseif(ISA)
      message(FATAL_ERROR "check_elf.cmake: unknown ISA '${ISA}' (armv6-m or rv32)")
    endif()
    if(bad)
      math(EXPR isa_count "${isa_count} + 1")
      if(isa_count LESS_EQUAL 20)
        list(APPEND failures "not ${ISA}: ${line}")
      endif()
    endif()
  endforeach()
  if(insn_count EQUAL 0)
    message(FATAL_ERROR "${ELF}: error: no instructions found in the disassembly (objdump output format changed?)")
  endif()
endif()

list(LENGTH failures n)
if(n GREATER 0)
  string(REPLACE ";" "\n  " text "${failures}")
  message(FATAL_ERROR "${ELF}: error: ${n} heap/float/ISA item(s) (${vfp_count} FPU instructions, ${isa_count} "
                      "outside ${ISA}):\n  ${text}")
endif()
if(ISA)
  message(STATUS "${ELF}: no heap symbols, no floating-point code, ${insn_count} instructions all ${ISA}")
else()
  message(STATUS "${ELF}: no heap symbols, no floating-point code")
endif()
