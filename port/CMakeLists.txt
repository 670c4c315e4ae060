# SPDX-License-Identifier: MIT
# port/: chatrl::port, the platform layer (console write, exit, bench markers; include <chatrl/port/io.hpp>).
# The implementation follows the toolchain: port/host on the host, port/mcu (start-up, semihosting, linker script
# per board, heap-free link) when cross-compiling with a port/mcu/toolchain-*.cmake (Cortex-M0+/M3/M4/M7/M33,
# RV32). Programs are built with chatrl_add_program() (port/cmake/chatrl_program.cmake) so one source runs on all.
# On the host, port/cmake/mcu_tests.cmake builds the same programs for every core and diffs their QEMU output with
# the host's.
include(${CMAKE_CURRENT_SOURCE_DIR}/cmake/chatrl_program.cmake)

if(CMAKE_CROSSCOMPILING)
  if(NOT CHATRL_MCU_BOARD)
    message(FATAL_ERROR "chatrl: cross-compiling without CHATRL_MCU_BOARD; use a port/mcu/toolchain-*.cmake")
  endif()
  # A board outside port/mcu (port/boards/<board>/toolchain.cmake) names its own folder and console sources.
  if(NOT CHATRL_MCU_BOARD_DIR)
    set(CHATRL_MCU_BOARD_DIR ${CMAKE_CURRENT_SOURCE_DIR}/mcu)
  endif()
  if(NOT CHATRL_MCU_CONSOLE)
    set(CHATRL_MCU_CONSOLE mcu/io.cpp)  # semihosting
  endif()
  set(_board_script ${CHATRL_MCU_BOARD_DIR}/${CHATRL_MCU_BOARD}.ld)
  if(NOT EXISTS ${_board_script})
    message(FATAL_ERROR "chatrl: no linker script ${_board_script} for board ${CHATRL_MCU_BOARD}")
  endif()
  # OBJECT library: the vector table is referenced by nothing, so it must not sit in an archive member
  # that the linker would skip; --gc-sections still drops whatever is unused.
  if(CMAKE_SYSTEM_PROCESSOR MATCHES "^riscv")
    # and a word-wise memcpy in place of picolibc's byte loop (mcu/memcpy_riscv.c)
    set(_core_startup mcu/startup_riscv.c mcu/memcpy_riscv.c)
    set_source_files_properties(mcu/memcpy_riscv.c PROPERTIES COMPILE_OPTIONS -fno-tree-loop-distribute-patterns)
  else()
    set(_core_startup mcu/startup.c)  # every Cortex-M
  endif()
  add_library(chatrl_port OBJECT ${CHATRL_MCU_CONSOLE} mcu/runtime.c ${_core_startup})
  # Heap-free link: every allocator entry point is wrapped and no __wrap_* exists, so any path that can
  # reach the heap (operator new, printf, abort, std::__throw_*) fails the link with "undefined reference
  # to `__wrap_...'" (research notes, sec. 4). The map file shows which object pulled it in. newlib's names and
  # picolibc's (sbrk without the underscore, no _r variants).
  set(_heap_functions malloc _malloc_r calloc _calloc_r realloc _realloc_r free _free_r _sbrk _sbrk_r sbrk
      memalign _memalign_r aligned_alloc posix_memalign)
  list(TRANSFORM _heap_functions PREPEND "-Wl,--wrap=")
  target_link_options(chatrl_port INTERFACE -T${_board_script} -L${CMAKE_CURRENT_SOURCE_DIR}/mcu ${_heap_functions})
  set_property(TARGET chatrl_port APPEND PROPERTY INTERFACE_LINK_DEPENDS
               ${_board_script} ${CMAKE_CURRENT_SOURCE_DIR}/mcu/sections.ld)
  # Tests in a cross build: the top level enables testing on the host only, and ctest reads the tests
  # from the top build directory, so enable it there too (deferred to the end of the top CMakeLists).
  enable_testing()
  if(PROJECT_IS_TOP_LEVEL)
    cmake_language(DEFER DIRECTORY ${PROJECT_SOURCE_DIR} CALL enable_testing)
  endif()
else()
  add_library(chatrl_port OBJECT host/io.cpp)
endif()
add_library(chatrl::port ALIAS chatrl_port)
set_target_properties(chatrl_port PROPERTIES EXPORT_NAME port)
target_include_directories(chatrl_port PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_compile_features(chatrl_port PUBLIC cxx_std_17)
target_link_libraries(chatrl_port PRIVATE chatrl_warnings)

if(NOT CMAKE_CROSSCOMPILING AND CHATRL_BUILD_TESTS)
  enable_testing()  # the top level enables it after add_subdirectory(port); tests added here need it now
endif()

# The demos are chatrl's own programs: a project that add_subdirectory()s chatrl gets chatrl::port and
# chatrl_add_program() but does not build them.
option(CHATRL_BUILD_DEMOS "Build the port/demos programs (and, on the host, their MCU comparisons)" ${PROJECT_IS_TOP_LEVEL})
if(CHATRL_BUILD_DEMOS)
  add_subdirectory(demos)
  if(NOT CMAKE_CROSSCOMPILING)
    include(${CMAKE_CURRENT_SOURCE_DIR}/cmake/mcu_tests.cmake)
  endif()
endif()
