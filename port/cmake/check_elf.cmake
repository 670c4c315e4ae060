# SPDX-License-Identifier: MIT
# check_elf.cmake: cmake -P script, the post-link half of chatrl's "integer-only, no heap" promise for one ELF.
#   cmake -DELF=<elf> -DNM=<arm-none-eabi-nm> -DOBJDUMP=<arm-none-eabi-objdump> -DFPU=<ON|OFF> -P check_elf.cmake
# Fails if the ELF defines or references an allocator (malloc, _sbrk, operator new, ...; the --wrap link
# should already have stopped those) or any floating-point code: a soft-float build shows float and double
# arithmetic as __aeabi_f*/__aeabi_d* (and __aeabi_*2f/2d conversions), and a hard-float build (FPU=ON) as
# VFP arithmetic, comparison and conversion instructions in the disassembly. Prints each offending symbol
# or instruction line.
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
    if(sym MATCHES "^(__wrap_)?(_?malloc|_malloc_r|_?calloc|_calloc_r|_?realloc|_realloc_r|_?free|_free_r|_sbrk|_sbrk_r|_?memalign|_memalign_r|aligned_alloc|posix_memalign)$"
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
if(FPU)
  execute_process(COMMAND ${OBJDUMP} -d --no-show-raw-insn "${ELF}" OUTPUT_VARIABLE disassembly RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${ELF}: error: ${OBJDUMP} failed (${rc})")
  endif()
  string(REPLACE "\n" ";" insn_lines "${disassembly}")
  foreach(line IN LISTS insn_lines)
    # VFP arithmetic, comparisons and conversions. Moves, loads/stores and push/pop (vmov, vldr, vstr, vpush,
    # vpop, vldm, vstm) are allowed: GCC spills 64-bit integers into d-registers on hard-float targets, which
    # is data movement, not floating point.
    if(line MATCHES "^ +[0-9a-f]+:\t(v(add|sub|mul|nmul|div|sqrt|abs|neg|fma|fms|fnma|fnms|mla|mls|nmla|nmls|cvt|cvtr|cmp|cmpe|mrs|sel|maxnm|minnm|rint)[a-z0-9.]*)")
      math(EXPR vfp_count "${vfp_count} + 1")
      if(vfp_count LESS_EQUAL 20)
        list(APPEND failures "FPU instruction: ${line}")
      endif()
    endif()
  endforeach()
endif()

list(LENGTH failures n)
if(n GREATER 0)
  string(REPLACE ";" "\n  " text "${failures}")
  message(FATAL_ERROR "${ELF}: error: ${n} heap/float item(s) (${vfp_count} FPU instructions):\n  ${text}")
endif()
message(STATUS "${ELF}: no heap symbols, no floating-point code")
