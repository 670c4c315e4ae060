# SPDX-License-Identifier: MIT
# A small firmware around an exported model (README "From demonstration to device", step 3): chatrl as a
# subdirectory, and port/demos/keepaway_gphat_demo.cpp built with the model header CHATRL_MODEL_HEADER (an
# absolute path to a header `chat-train fit ... --name keepaway_gphat` wrote) instead of the committed one.
# Configure with port/mcu/toolchain-cortex-m4.cmake (or -m3) for <build>/programs/keepaway-firmware.elf, or with
# no toolchain for the host build of the same program (for the byte-identity check).
cmake_minimum_required(VERSION 3.21)
project(chatrl_firmware LANGUAGES C CXX)

set(CHATRL_SOURCE_DIR ${CMAKE_CURRENT_LIST_DIR}/../../.. CACHE PATH "chatrl's source tree")
set(CHATRL_MODEL_HEADER "" CACHE FILEPATH "the generated model header (namespace chatrl::models::keepaway_gphat)")
if(NOT IS_ABSOLUTE "${CHATRL_MODEL_HEADER}" OR NOT EXISTS "${CHATRL_MODEL_HEADER}")
  message(FATAL_ERROR "-DCHATRL_MODEL_HEADER=<absolute path of the header chat-train fit wrote> is required")
endif()

add_subdirectory(${CHATRL_SOURCE_DIR} chatrl)
chatrl_add_program(keepaway-firmware SOURCES ${CHATRL_SOURCE_DIR}/port/demos/keepaway_gphat_demo.cpp)
target_compile_definitions(keepaway-firmware PRIVATE "CHATRL_KEEPAWAY_MODEL_HEADER=\"${CHATRL_MODEL_HEADER}\"")
set_property(TARGET keepaway-firmware APPEND PROPERTY OBJECT_DEPENDS ${CHATRL_MODEL_HEADER})
