# SPDX-License-Identifier: MIT
# mcu_tests.cmake (host build only): builds every chatrl_add_program() program for each core in CHATRL_MCU_CPUS as
# ExternalProject sub-builds of this source tree (<build>/mcu/arm-<cpu>, or mcu/rv32; the same toolchain files as
# the arm-m4/arm-m3/arm-m0plus/arm-m33/arm-m7/rv32 presets), then adds ctest entries, all labelled `mcu`:
#   mcu:<cpu>:<program>            host output == QEMU output, byte for byte, both exit 0
#   mcu:<cpu>:elf-check:<program>  no allocator symbols, no float code, only the core's ISA (check_elf.cmake)
#   mcu:<cpu>:heap-link-fails      a program that allocates must fail the heap-free link
#   mcu:size-report                flash/RAM/stack per program and per component (bench/mcu/size-report.sh)
#   mcu:insn-count                 instruction counts per agent call (bench/mcu/insn-count.sh); never fails on numbers
#   mcu:insn-count:model-bench     the same for the confidence models (port/demos/model_bench.cpp)
#   mcu:insn-count:cartpole-bench  the same for one Cartpole agent step (port/demos/cartpole_bench.cpp)
# Cores: m4 (mps2-an386), m3 (mps2-an385), m0plus (Armv6-M, run on the M3 board), m33 (mps2-an505), m7
# (mps2-an500), rv32 (RV32IMAC on QEMU virt). Option CHATRL_MCU_TESTS (default ON when arm-none-eabi-g++ and
# qemu-system-arm are found); CHATRL_MCU_CPUS picks the cores (all six by default: tools/install-deps installs
# what each needs). CHATRL_MCU_BOARDS: the worked real-board examples (port/boards/<board>; port/README.md
# "Porting to a real board"), built, never run, with
#   mcu:board:<board>:elf-check:<program>  the same ELF checks on each program the board's RAM holds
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
option(CHATRL_MCU_TESTS "Build the programs for every MCU core and diff their QEMU output with the host's" ${_chatrl_mcu_found})
set(CHATRL_MCU_CPUS "m4;m3;m0plus;m33;m7;rv32" CACHE STRING
    "MCU cores the host build cross-builds and tests (m4 m3 m0plus m33 m7 rv32)")
set(CHATRL_MCU_BOARDS "rp2040;stm32u575;gd32vf103" CACHE STRING
    "Real-board examples (port/boards) the host build cross-builds, not runs (rp2040 stm32u575 gd32vf103)")

if(NOT CHATRL_MCU_TESTS OR NOT CHATRL_BUILD_TESTS)
  return()
endif()
if(NOT _chatrl_mcu_found)
  message(FATAL_ERROR "CHATRL_MCU_TESTS=ON needs arm-none-eabi-{g++,nm,objdump,size}, qemu-system-arm and bash "
                      "(tools/install-deps installs them); configure with -DCHATRL_MCU_TESTS=OFF to skip")
endif()
if("rv32" IN_LIST CHATRL_MCU_CPUS OR "gd32vf103" IN_LIST CHATRL_MCU_BOARDS)
  find_program(CHATRL_RISCV_GXX riscv64-unknown-elf-g++)
  find_program(CHATRL_RISCV_NM riscv64-unknown-elf-nm)
  find_program(CHATRL_RISCV_OBJDUMP riscv64-unknown-elf-objdump)
  find_program(CHATRL_QEMU_RISCV32 qemu-system-riscv32)
  if(NOT CHATRL_RISCV_GXX OR NOT CHATRL_RISCV_NM OR NOT CHATRL_RISCV_OBJDUMP OR NOT CHATRL_QEMU_RISCV32)
    message(FATAL_ERROR "CHATRL_MCU_CPUS has rv32 (or CHATRL_MCU_BOARDS gd32vf103), which needs "
                        "riscv64-unknown-elf-{g++,nm,objdump} and qemu-system-riscv32 (tools/install-deps installs "
                        "them); drop rv32 and gd32vf103 from those lists to skip")
  endif()
endif()

include(ExternalProject)
get_filename_component(_chatrl_root ${CMAKE_CURRENT_LIST_DIR}/../.. ABSOLUTE)  # chatrl's top-level source dir
get_property(_chatrl_programs GLOBAL PROPERTY CHATRL_PROGRAMS)

# _chatrl_mcu_sub_build(<target> <binary-dir> <toolchain-file> [ExternalProject arguments...]): this source tree
# configured and built with <toolchain-file> (MinSizeRel, the host's CHATRL_WERROR). BUILD_ALWAYS: the sub-build's
# own dependency scan decides what to rebuild; a no-op costs about 0.3 s. Extra -D options go to its CMAKE_ARGS,
# anything else (BUILD_COMMAND ...) to ExternalProject_Add.
function(_chatrl_mcu_sub_build target dir toolchain)
  set(cache_args "")
  set(ep_args "")
  foreach(arg IN LISTS ARGN)
    if(arg MATCHES "^-D" AND ep_args STREQUAL "")
      list(APPEND cache_args "${arg}")
    else()
      list(APPEND ep_args "${arg}")
    endif()
  endforeach()
  ExternalProject_Add(${target}
    SOURCE_DIR ${_chatrl_root}
    BINARY_DIR ${dir}
    PREFIX ${PROJECT_BINARY_DIR}/mcu/ep-${target}
    CMAKE_ARGS -DCMAKE_TOOLCHAIN_FILE=${toolchain} -DCMAKE_BUILD_TYPE=MinSizeRel -DCHATRL_WERROR=${CHATRL_WERROR}
               ${cache_args}
    BUILD_ALWAYS TRUE
    CONFIGURE_HANDLED_BY_BUILD TRUE
    INSTALL_COMMAND ""
    TEST_COMMAND ""
    ${ep_args})
endfunction()

# cpu|build dir|toolchain file|QEMU board|hard-float ABI (ON: check_elf also scans for VFP instructions)|ISA check
set(_chatrl_mcu_variants
    "m4|arm-m4|toolchain-cortex-m4|mps2-an386|ON|"
    "m3|arm-m3|toolchain-cortex-m3|mps2-an385|OFF|"
    "m0plus|arm-m0plus|toolchain-cortex-m0plus|mps2-an385|OFF|armv6-m"
    "m33|arm-m33|toolchain-cortex-m33|mps2-an505|ON|"
    "m7|arm-m7|toolchain-cortex-m7|mps2-an500|ON|"
    "rv32|rv32|toolchain-rv32|qemu-virt-rv32|OFF|rv32")
set(_chatrl_mcu_dirs "")
set(_chatrl_mcu_identity_tests "")
foreach(variant IN LISTS _chatrl_mcu_variants)
  string(REPLACE "|" ";" fields "${variant}")
  list(GET fields 0 cpu)
  if(NOT cpu IN_LIST CHATRL_MCU_CPUS)
    continue()
  endif()
  list(GET fields 1 dir_name)
  list(GET fields 2 toolchain)
  list(GET fields 3 board)
  list(GET fields 4 fpu)
  list(LENGTH fields n_fields)
  set(isa "")
  if(n_fields GREATER 5)
    list(GET fields 5 isa)
  endif()
  if(cpu STREQUAL "rv32")
    set(qemu ${CHATRL_QEMU_RISCV32})
    set(nm ${CHATRL_RISCV_NM})
    set(objdump ${CHATRL_RISCV_OBJDUMP})
  else()
    set(qemu ${CHATRL_QEMU_ARM})
    set(nm ${CHATRL_ARM_NM})
    set(objdump ${CHATRL_ARM_OBJDUMP})
  endif()
  set(dir ${PROJECT_BINARY_DIR}/mcu/${dir_name})
  list(APPEND _chatrl_mcu_dirs "${cpu}=${dir}")

  _chatrl_mcu_sub_build(chatrl-mcu-${cpu} ${dir} ${_chatrl_root}/port/mcu/${toolchain}.cmake
                        -DCHATRL_README_GEN_DIR=${CHATRL_README_GEN_DIR})

  if(TARGET readme-learn)  # the README's program needs its generated sources before the device build
    add_dependencies(chatrl-mcu-${cpu} readme-generated)
  endif()
  foreach(program IN LISTS _chatrl_programs)
    set(elf ${dir}/programs/${program}.elf)
    get_property(no_run GLOBAL PROPERTY CHATRL_PROGRAM_NO_RUN_${program})
    get_property(timeout GLOBAL PROPERTY CHATRL_PROGRAM_TIMEOUT_${program})
    if(NOT no_run)
      add_test(NAME mcu:${cpu}:${program}
        COMMAND ${CMAKE_COMMAND} -DHOST_EXE=$<TARGET_FILE:${program}> -DELF=${elf} -DQEMU=${qemu}
                -DBOARD=${board} -DOUT_DIR=${PROJECT_BINARY_DIR}/mcu/out/${cpu}/${program} -DTIMEOUT=${timeout}
                -P ${CMAKE_CURRENT_LIST_DIR}/compare_host_mcu.cmake)
      math(EXPR test_timeout "2 * ${timeout} + 10")
      set_tests_properties(mcu:${cpu}:${program} PROPERTIES TIMEOUT ${test_timeout} LABELS mcu)
      list(APPEND _chatrl_mcu_identity_tests mcu:${cpu}:${program})
    endif()
    chatrl_add_elf_check(mcu:${cpu}:elf-check:${program} ${elf} ${nm} ${objdump} ${fpu} "${isa}")
  endforeach()

  add_test(NAME mcu:${cpu}:heap-link-fails COMMAND ${CMAKE_COMMAND} --build ${dir} --target chatrl-heap-canary)
  set_tests_properties(mcu:${cpu}:heap-link-fails PROPERTIES
    PASS_REGULAR_EXPRESSION "undefined reference to `__wrap_(malloc|_malloc_r)'" TIMEOUT 120 LABELS mcu)
endforeach()

# Real-board examples: board|ISA check|hard float|programs its memory holds (the rest would not link: RAM).
set(_chatrl_mcu_board_variants
    "rp2040|armv6-m|OFF|chatrl-hello mountain-car-demo cartpole-chat-demo model-bench"
    "stm32u575||ON|chatrl-hello mountain-car-demo keepaway-gphat-demo model-bench"
    "gd32vf103|rv32|OFF|chatrl-hello mountain-car-sim model-bench mountain-car-small-demo cartpole-small-demo")
foreach(variant IN LISTS _chatrl_mcu_board_variants)
  string(REPLACE "|" ";" fields "${variant}")
  list(GET fields 0 board)
  if(NOT board IN_LIST CHATRL_MCU_BOARDS)
    continue()
  endif()
  list(GET fields 1 isa)
  list(GET fields 2 fpu)
  list(GET fields 3 board_programs)
  separate_arguments(board_programs)
  set(nm ${CHATRL_ARM_NM})
  set(objdump ${CHATRL_ARM_OBJDUMP})
  if(isa STREQUAL "rv32")
    set(nm ${CHATRL_RISCV_NM})
    set(objdump ${CHATRL_RISCV_OBJDUMP})
  endif()
  set(dir ${PROJECT_BINARY_DIR}/mcu/board-${board})
  string(REPLACE ";" " " only "${board_programs}")  # only the programs that fit (chatrl_add_program)
  _chatrl_mcu_sub_build(chatrl-board-${board} ${dir} ${_chatrl_root}/port/boards/${board}/toolchain.cmake
                        "-DCHATRL_MCU_ONLY_PROGRAMS=${only}")
  foreach(program IN LISTS board_programs)
    chatrl_add_elf_check(mcu:board:${board}:elf-check:${program} ${dir}/programs/${program}.elf ${nm} ${objdump}
                         ${fpu} "${isa}")
  endforeach()
endforeach()

# The stack column reads the high-water marks the identity tests left in mcu/out/<cpu>/<program>/mcu.err, so it
# runs after them (a missing mark prints "-"). arm-none-eabi-size reads RISC-V ELF files too (plain ELF32).
add_test(NAME mcu:size-report
  COMMAND ${CHATRL_BASH} ${_chatrl_root}/bench/mcu/size-report.sh --size ${CHATRL_ARM_SIZE}
          --baseline chatrl-empty --stack-dir ${PROJECT_BINARY_DIR}/mcu/out
          --json ${PROJECT_BINARY_DIR}/mcu/size-report.json ${_chatrl_mcu_dirs})
set_tests_properties(mcu:size-report PROPERTIES TIMEOUT 60 LABELS mcu DEPENDS "${_chatrl_mcu_identity_tests}")

# Instruction counts: the TCG plugin is a host C module (GPL-2.0-or-later, never linked into chatrl).
add_library(chatrl-insncount MODULE ${_chatrl_root}/port/tools/insncount.c)
set_target_properties(chatrl-insncount PROPERTIES PREFIX lib OUTPUT_NAME insncount C_VISIBILITY_PRESET hidden
                      LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/mcu)
target_link_libraries(chatrl-insncount PRIVATE chatrl_warnings)
set(_chatrl_insn_riscv_tools "")
if("rv32" IN_LIST CHATRL_MCU_CPUS)
  set(_chatrl_insn_riscv_tools --qemu-riscv32 ${CHATRL_QEMU_RISCV32} --nm-riscv ${CHATRL_RISCV_NM})
endif()
if(mountain-car-bench IN_LIST _chatrl_programs)
  add_test(NAME mcu:insn-count
    COMMAND ${CHATRL_BASH} ${_chatrl_root}/bench/mcu/insn-count.sh --program mountain-car-bench
            --plugin $<TARGET_FILE:chatrl-insncount> --qemu ${CHATRL_QEMU_ARM} --nm ${CHATRL_ARM_NM}
            ${_chatrl_insn_riscv_tools}
            --work-dir ${PROJECT_BINARY_DIR}/mcu/insn-count --json ${PROJECT_BINARY_DIR}/mcu/insn-count.json
            ${_chatrl_mcu_dirs})
  set_tests_properties(mcu:insn-count PROPERTIES TIMEOUT 300 LABELS "mcu;bench")
endif()
if(model-bench IN_LIST _chatrl_programs)  # the confidence models (port/demos/model_bench.cpp)
  add_test(NAME mcu:insn-count:model-bench
    COMMAND ${CHATRL_BASH} ${_chatrl_root}/bench/mcu/insn-count.sh --program model-bench
            --plugin $<TARGET_FILE:chatrl-insncount> --qemu ${CHATRL_QEMU_ARM} --nm ${CHATRL_ARM_NM}
            ${_chatrl_insn_riscv_tools}
            --work-dir ${PROJECT_BINARY_DIR}/mcu/insn-count-model-bench
            --json ${PROJECT_BINARY_DIR}/mcu/insn-count-model-bench.json ${_chatrl_mcu_dirs})
  set_tests_properties(mcu:insn-count:model-bench PROPERTIES TIMEOUT 300 LABELS "mcu;bench")
endif()
if(cartpole-bench IN_LIST _chatrl_programs)  # one Cartpole agent step and its parts (port/demos/cartpole_bench.cpp)
  add_test(NAME mcu:insn-count:cartpole-bench
    COMMAND ${CHATRL_BASH} ${_chatrl_root}/bench/mcu/insn-count.sh --program cartpole-bench
            --plugin $<TARGET_FILE:chatrl-insncount> --qemu ${CHATRL_QEMU_ARM} --nm ${CHATRL_ARM_NM}
            ${_chatrl_insn_riscv_tools}
            --work-dir ${PROJECT_BINARY_DIR}/mcu/insn-count-cartpole-bench
            --json ${PROJECT_BINARY_DIR}/mcu/insn-count-cartpole-bench.json ${_chatrl_mcu_dirs})
  set_tests_properties(mcu:insn-count:cartpole-bench PROPERTIES TIMEOUT 300 LABELS "mcu;bench")
endif()
