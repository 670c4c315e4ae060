# SPDX-License-Identifier: MIT
# mcu_tests.cmake (host build only): builds every chatrl_add_program() program for Cortex-M4F and Cortex-M3 as
# two ExternalProject sub-builds of this source tree (<build>/mcu/arm-m4, <build>/mcu/arm-m3, same toolchain
# files as the arm-m4/arm-m3 presets), then adds ctest entries, all labelled `mcu`:
#   mcu:<cpu>:<program>            host output == QEMU output, byte for byte, both exit 0
#   mcu:<cpu>:elf-check:<program>  no allocator symbols, no float code (check_elf.cmake)
#   mcu:<cpu>:heap-link-fails      a program that allocates must fail the heap-free link
#   mcu:size-report                flash/RAM per program and per component (bench/mcu/size-report.sh)
#   mcu:insn-count                 instruction counts per agent call (bench/mcu/insn-count.sh); never fails on numbers
#   mcu:insn-count:model-bench     the same for the confidence models (port/demos/model_bench.cpp)
#   mcu:insn-count:cartpole-bench  the same for one Cartpole agent step (port/demos/cartpole_bench.cpp)
# Option CHATRL_MCU_TESTS (default ON when arm-none-eabi-g++ and qemu-system-arm are found).
include_guard(GLOBAL)

find_program(CHATRL_ARM_GXX arm-none-eabi-g++)
find_program(CHATRL_ARM_NM arm-none-eabi-nm)
find_program(CHATRL_ARM_OBJDUMP arm-none-eabi-objdump)
find_program(CHATRL_ARM_SIZE arm-none-eabi-size)
find_program(CHATRL_QEMU_ARM qemu-system-arm)
find_program(CHATRL_BASH bash)
set(_chatrl_mcu_found OFF)
if(CHATRL_ARM_GXX AND CHATRL_ARM_NM AND CHATRL_ARM_OBJDUMP AND CHATRL_ARM_SIZE AND CHATRL_QEMU_ARM AND CHATRL_BASH)
  set(_chatrl_mcu_found ON)
endif()
option(CHATRL_MCU_TESTS "Build the programs for Cortex-M4/M3 and diff their QEMU output with the host's" ${_chatrl_mcu_found})

if(NOT CHATRL_MCU_TESTS OR NOT CHATRL_BUILD_TESTS)
  return()
endif()
if(NOT _chatrl_mcu_found)
  message(FATAL_ERROR "CHATRL_MCU_TESTS=ON needs arm-none-eabi-{g++,nm,objdump,size}, qemu-system-arm and bash "
                      "(tools/install-deps installs them); configure with -DCHATRL_MCU_TESTS=OFF to skip")
endif()

include(ExternalProject)
get_filename_component(_chatrl_root ${CMAKE_CURRENT_LIST_DIR}/../.. ABSOLUTE)  # chatrl's top-level source dir
get_property(_chatrl_programs GLOBAL PROPERTY CHATRL_PROGRAMS)

# cpu|QEMU board|hard-float ABI (ON: check_elf also scans the disassembly for VFP instructions)
set(_chatrl_mcu_variants "m4|mps2-an386|ON" "m3|mps2-an385|OFF")
set(_chatrl_mcu_dirs "")
foreach(variant IN LISTS _chatrl_mcu_variants)
  string(REPLACE "|" ";" fields "${variant}")
  list(GET fields 0 cpu)
  list(GET fields 1 board)
  list(GET fields 2 fpu)
  set(dir ${PROJECT_BINARY_DIR}/mcu/arm-${cpu})
  list(APPEND _chatrl_mcu_dirs "${cpu}=${dir}")

  # BUILD_ALWAYS: the sub-build's own dependency scan decides what to rebuild; a no-op costs about 0.3 s.
  ExternalProject_Add(chatrl-mcu-${cpu}
    SOURCE_DIR ${_chatrl_root}
    BINARY_DIR ${dir}
    PREFIX ${PROJECT_BINARY_DIR}/mcu/ep-${cpu}
    CMAKE_ARGS -DCMAKE_TOOLCHAIN_FILE=${_chatrl_root}/port/mcu/toolchain-cortex-${cpu}.cmake
               -DCMAKE_BUILD_TYPE=MinSizeRel -DCHATRL_WERROR=${CHATRL_WERROR}
               -DCHATRL_README_GEN_DIR=${CHATRL_README_GEN_DIR}
    BUILD_ALWAYS TRUE
    CONFIGURE_HANDLED_BY_BUILD TRUE
    INSTALL_COMMAND ""
    TEST_COMMAND "")

  if(TARGET readme-learn)  # the README's program needs its generated sources before the device build
    add_dependencies(chatrl-mcu-${cpu} readme-generated)
  endif()
  foreach(program IN LISTS _chatrl_programs)
    set(elf ${dir}/programs/${program}.elf)
    get_property(no_run GLOBAL PROPERTY CHATRL_PROGRAM_NO_RUN_${program})
    get_property(timeout GLOBAL PROPERTY CHATRL_PROGRAM_TIMEOUT_${program})
    if(NOT no_run)
      add_test(NAME mcu:${cpu}:${program}
        COMMAND ${CMAKE_COMMAND} -DHOST_EXE=$<TARGET_FILE:${program}> -DELF=${elf} -DQEMU=${CHATRL_QEMU_ARM}
                -DBOARD=${board} -DOUT_DIR=${PROJECT_BINARY_DIR}/mcu/out/${cpu}/${program} -DTIMEOUT=${timeout}
                -P ${CMAKE_CURRENT_LIST_DIR}/compare_host_mcu.cmake)
      math(EXPR test_timeout "2 * ${timeout} + 10")
      set_tests_properties(mcu:${cpu}:${program} PROPERTIES TIMEOUT ${test_timeout} LABELS mcu)
    endif()
    chatrl_add_elf_check(mcu:${cpu}:elf-check:${program} ${elf} ${CHATRL_ARM_NM} ${CHATRL_ARM_OBJDUMP} ${fpu})
  endforeach()

  add_test(NAME mcu:${cpu}:heap-link-fails COMMAND ${CMAKE_COMMAND} --build ${dir} --target chatrl-heap-canary)
  set_tests_properties(mcu:${cpu}:heap-link-fails PROPERTIES
    PASS_REGULAR_EXPRESSION "undefined reference to `__wrap_(malloc|_malloc_r)'" TIMEOUT 120 LABELS mcu)
endforeach()

add_test(NAME mcu:size-report
  COMMAND ${CHATRL_BASH} ${_chatrl_root}/bench/mcu/size-report.sh --size ${CHATRL_ARM_SIZE}
          --baseline chatrl-empty ${_chatrl_mcu_dirs})
set_tests_properties(mcu:size-report PROPERTIES TIMEOUT 60 LABELS mcu)

# Instruction counts: the TCG plugin is a host C module (GPL-2.0-or-later, never linked into chatrl).
add_library(chatrl-insncount MODULE ${_chatrl_root}/port/tools/insncount.c)
set_target_properties(chatrl-insncount PROPERTIES PREFIX lib OUTPUT_NAME insncount C_VISIBILITY_PRESET hidden
                      LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/mcu)
target_link_libraries(chatrl-insncount PRIVATE chatrl_warnings)
if(mountain-car-bench IN_LIST _chatrl_programs)
  add_test(NAME mcu:insn-count
    COMMAND ${CHATRL_BASH} ${_chatrl_root}/bench/mcu/insn-count.sh --program mountain-car-bench
            --plugin $<TARGET_FILE:chatrl-insncount> --qemu ${CHATRL_QEMU_ARM} --nm ${CHATRL_ARM_NM}
            --work-dir ${PROJECT_BINARY_DIR}/mcu/insn-count --json ${PROJECT_BINARY_DIR}/mcu/insn-count.json
            ${_chatrl_mcu_dirs})
  set_tests_properties(mcu:insn-count PROPERTIES TIMEOUT 300 LABELS "mcu;bench")
endif()
if(model-bench IN_LIST _chatrl_programs)  # the confidence models (port/demos/model_bench.cpp)
  add_test(NAME mcu:insn-count:model-bench
    COMMAND ${CHATRL_BASH} ${_chatrl_root}/bench/mcu/insn-count.sh --program model-bench
            --plugin $<TARGET_FILE:chatrl-insncount> --qemu ${CHATRL_QEMU_ARM} --nm ${CHATRL_ARM_NM}
            --work-dir ${PROJECT_BINARY_DIR}/mcu/insn-count-model-bench
            --json ${PROJECT_BINARY_DIR}/mcu/insn-count-model-bench.json ${_chatrl_mcu_dirs})
  set_tests_properties(mcu:insn-count:model-bench PROPERTIES TIMEOUT 300 LABELS "mcu;bench")
endif()
if(cartpole-bench IN_LIST _chatrl_programs)  # one Cartpole agent step and its parts (port/demos/cartpole_bench.cpp)
  add_test(NAME mcu:insn-count:cartpole-bench
    COMMAND ${CHATRL_BASH} ${_chatrl_root}/bench/mcu/insn-count.sh --program cartpole-bench
            --plugin $<TARGET_FILE:chatrl-insncount> --qemu ${CHATRL_QEMU_ARM} --nm ${CHATRL_ARM_NM}
            --work-dir ${PROJECT_BINARY_DIR}/mcu/insn-count-cartpole-bench
            --json ${PROJECT_BINARY_DIR}/mcu/insn-count-cartpole-bench.json ${_chatrl_mcu_dirs})
  set_tests_properties(mcu:insn-count:cartpole-bench PROPERTIES TIMEOUT 300 LABELS "mcu;bench")
endif()
