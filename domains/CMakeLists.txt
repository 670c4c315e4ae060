# SPDX-License-Identifier: MIT
# chatrl::domains: the simulators (Mountain Car, Keepaway, Mario), header-only, one source for host and MCU.
add_library(chatrl_domains INTERFACE)
add_library(chatrl::domains ALIAS chatrl_domains)
set_target_properties(chatrl_domains PROPERTIES EXPORT_NAME domains)
target_include_directories(chatrl_domains INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(chatrl_domains INTERFACE chatrl_core)
