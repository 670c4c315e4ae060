# SPDX-License-Identifier: MIT
# A user's project: consumes chatrl through find_package(chatrl CONFIG) after `cmake --install`, or through
# add_subdirectory (CHATRL_CONSUMER_MODE=subdirectory). Built by tests/install/check.cmake from ctest.
cmake_minimum_required(VERSION 3.21)
project(chatrl_consumer LANGUAGES CXX)
if(CHATRL_CONSUMER_MODE STREQUAL "subdirectory")
  add_subdirectory(${CHATRL_SOURCE_DIR} chatrl)
  foreach(t chatrl-tests chat-bench chat-train)
    if(TARGET ${t})
      message(FATAL_ERROR "chatrl as a subproject must not build ${t}")
    endif()
  endforeach()
else()
  find_package(chatrl 0.1 CONFIG REQUIRED)
endif()
add_executable(consumer consumer.cpp)
target_link_libraries(consumer PRIVATE chatrl::core chatrl::domains)
