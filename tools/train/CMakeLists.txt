# SPDX-License-Identifier: MIT
# chatrl::train: the host-side fitting library that chat-train and chat-bench share (issue #18 item 8):
# demonstration files (CSV/ARFF), atomic output files, SHA-256, Weka 3.6 EM and J48 ports, and the Gaussian,
# MLP and tree fits with their constexpr header export. Header-only, namespace chat_train; host-only (it
# allocates, throws and uses double), so neither core nor any MCU target links it.
add_library(chatrl_train INTERFACE)
add_library(chatrl::train ALIAS chatrl_train)
set_target_properties(chatrl_train PROPERTIES EXPORT_NAME train)
target_include_directories(chatrl_train INTERFACE $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(chatrl_train INTERFACE chatrl_core)
