# SPDX-License-Identifier: MIT
# chatrl::core: header-only, no heap, no exceptions, no RTTI; every size a template parameter.
add_library(chatrl_core INTERFACE)
add_library(chatrl::core ALIAS chatrl_core)
set_target_properties(chatrl_core PROPERTIES EXPORT_NAME core)
target_compile_features(chatrl_core INTERFACE cxx_std_17)
target_include_directories(chatrl_core INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
