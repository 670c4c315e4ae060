# SPDX-License-Identifier: MIT
# chatrl: confidence-based demonstration reuse (CHAT) as an allocation-free fixed-point agent library.
# Targets: chatrl::core (header-only), chatrl::domains (header-only simulators), chatrl::port (host or
# Cortex-M I/O, chosen by the toolchain), and, at top level on the host, tests, tools and bench.
cmake_minimum_required(VERSION 3.21)
project(chatrl VERSION 0.1.0 LANGUAGES C CXX)

include(CMakeDependentOption)
include(GNUInstallDirs)  # before the targets: their INSTALL_INTERFACE include dirs use CMAKE_INSTALL_INCLUDEDIR
option(CHATRL_BUILD_TESTS "Build the Catch2 unit tests" ${PROJECT_IS_TOP_LEVEL})
option(CHATRL_BUILD_TOOLS "Build chat-train" ${PROJECT_IS_TOP_LEVEL})
option(CHATRL_BUILD_BENCH "Build chat-bench" ${PROJECT_IS_TOP_LEVEL})
option(CHATRL_WERROR "Treat warnings as errors in chatrl's own binaries" OFF)
option(CHATRL_SANITIZE "Build chatrl's own binaries with ASan + UBSan" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Warnings and sanitizers for our own binaries only: users linking chatrl::core never inherit them.
add_library(chatrl_warnings INTERFACE)
target_compile_options(chatrl_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wconversion -Wsign-conversion -Wshadow -Wno-psabi
  $<$<BOOL:${CHATRL_WERROR}>:-Werror>)
if(CHATRL_SANITIZE)
  target_compile_options(chatrl_warnings INTERFACE
    -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  target_link_options(chatrl_warnings INTERFACE -fsanitize=address,undefined -fno-sanitize-recover=all)
endif()

add_subdirectory(core)
add_subdirectory(domains)
add_subdirectory(port)

if(NOT CMAKE_CROSSCOMPILING)
  if(CHATRL_BUILD_TESTS)
    enable_testing()
    add_subdirectory(tests)
  endif()
  if(CHATRL_BUILD_TOOLS)
    add_subdirectory(tools)
  endif()
  if(CHATRL_BUILD_BENCH)
    add_subdirectory(bench)
  endif()
endif()

if(PROJECT_IS_TOP_LEVEL AND NOT CMAKE_CROSSCOMPILING)
  include(CMakePackageConfigHelpers)
  install(TARGETS chatrl_core chatrl_domains EXPORT chatrlTargets)
  install(DIRECTORY core/include/ domains/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(EXPORT chatrlTargets NAMESPACE chatrl:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/chatrl)
  configure_package_config_file(core/cmake/chatrlConfig.cmake.in
    ${CMAKE_CURRENT_BINARY_DIR}/chatrlConfig.cmake INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/chatrl)
  write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/chatrlConfigVersion.cmake
    COMPATIBILITY SameMajorVersion ARCH_INDEPENDENT)
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/chatrlConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/chatrlConfigVersion.cmake
    DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/chatrl)
endif()
