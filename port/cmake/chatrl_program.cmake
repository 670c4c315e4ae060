# SPDX-License-Identifier: MIT
# chatrl_program.cmake: chatrl_add_program(), one program source built for the host or for a Cortex-M board.
#   chatrl_add_program(<name> SOURCES <src>... [TIMEOUT <s>] [NO_RUN])
# Host: a normal executable. Cross: <name>.elf linked with the board's linker script, start-up code and the
# heap-free link (all carried by chatrl::port), plus a map file; ctest runs it under QEMU through
# CMAKE_CROSSCOMPILING_EMULATOR with a TIMEOUT (plain add_test: catch_discover_tests finds 0 tests through QEMU),
# and checks the ELF for float and heap symbols. Both builds put programs in <build>/programs/ and record the
# name in the global property CHATRL_PROGRAMS, which the host build's host-vs-MCU diffs iterate over.
include_guard(GLOBAL)

set(CHATRL_PORT_CMAKE_DIR ${CMAKE_CURRENT_LIST_DIR})

# chatrl_add_elf_check(<test-name> <elf> <nm> <objdump> <fpu: ON|OFF> [<isa>]): a ctest entry that fails if the
# ELF holds allocator symbols or any floating-point code (fpu ON: hard-float build, also scan for VFP
# instructions), or, with <isa> (armv6-m, rv32; check_elf.cmake), any instruction outside that instruction set.
function(chatrl_add_elf_check test_name elf nm objdump fpu)
  set(isa "${ARGV5}")
  add_test(NAME ${test_name}
    COMMAND ${CMAKE_COMMAND} -DELF=${elf} -DNM=${nm} -DOBJDUMP=${objdump} -DFPU=${fpu} -DISA=${isa}
            -P ${CHATRL_PORT_CMAKE_DIR}/check_elf.cmake)
  set_tests_properties(${test_name} PROPERTIES TIMEOUT 60 LABELS mcu)
endfunction()

function(chatrl_add_program name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "NO_RUN" "TIMEOUT" "SOURCES")
  if(NOT arg_SOURCES)
    message(FATAL_ERROR "chatrl_add_program(${name}): SOURCES is required")
  endif()
  if(NOT arg_TIMEOUT)
    set(arg_TIMEOUT 60)
  endif()
  # CHATRL_MCU_ONLY_PROGRAMS (space-separated; the host build passes it to a real-board sub-build): the programs
  # that fit that board. The others stay out of `all` and get no tests, as they would not link.
  set(only "${CHATRL_MCU_ONLY_PROGRAMS}")
  separate_arguments(only)
  if(CMAKE_CROSSCOMPILING AND only AND NOT name IN_LIST only)
    add_executable(${name} EXCLUDE_FROM_ALL ${arg_SOURCES})
    target_link_libraries(${name} PRIVATE chatrl::core chatrl::domains chatrl::port chatrl_warnings)
    return()
  endif()
  add_executable(${name} ${arg_SOURCES})
  target_link_libraries(${name} PRIVATE chatrl::core chatrl::domains chatrl::port chatrl_warnings)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/programs)
  set_property(GLOBAL APPEND PROPERTY CHATRL_PROGRAMS ${name})
  set_property(GLOBAL PROPERTY CHATRL_PROGRAM_TIMEOUT_${name} ${arg_TIMEOUT})
  set_property(GLOBAL PROPERTY CHATRL_PROGRAM_NO_RUN_${name} ${arg_NO_RUN})

  if(CMAKE_CROSSCOMPILING)
    set_target_properties(${name} PROPERTIES SUFFIX .elf)
    target_link_options(${name} PRIVATE -Wl,-Map=${PROJECT_BINARY_DIR}/programs/${name}.map)
    if(CMAKE_CROSSCOMPILING_EMULATOR AND NOT arg_NO_RUN)
      add_test(NAME run:${name} COMMAND ${name})
      set_tests_properties(run:${name} PROPERTIES TIMEOUT ${arg_TIMEOUT} LABELS mcu)
    endif()
    if(CMAKE_CXX_FLAGS MATCHES "-mfloat-abi=(hard|softfp)")
      set(fpu ON)
    else()
      set(fpu OFF)
    endif()
    chatrl_add_elf_check(elf-check:${name} $<TARGET_FILE:${name}> ${CMAKE_NM} ${CMAKE_OBJDUMP} ${fpu} "${CHATRL_MCU_ISA}")
  elseif(NOT arg_NO_RUN)
    add_test(NAME program:${name} COMMAND ${name})
    set_tests_properties(program:${name} PROPERTIES TIMEOUT ${arg_TIMEOUT})
  endif()
endfunction()
