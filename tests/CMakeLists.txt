# SPDX-License-Identifier: MIT
# chatrl-tests: every tests/**/test_*.cpp in one Catch2 v2 binary (prebuilt main), one CTest test per TEST_CASE.
find_package(Catch2 2 REQUIRED)
include(Catch)

option(CHATRL_FUZZ "Build the libFuzzer targets in tests/fuzz (Clang)" OFF)
if(CHATRL_FUZZ)
  add_subdirectory(fuzz)
endif()

file(GLOB_RECURSE CHATRL_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/test_*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/*/*/test_*.cpp)
list(REMOVE_DUPLICATES CHATRL_TEST_SOURCES)
add_executable(chatrl-tests ${CHATRL_TEST_SOURCES})
target_include_directories(chatrl-tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/bench
                                               ${PROJECT_SOURCE_DIR}/tools)
target_link_libraries(chatrl-tests PRIVATE chatrl::core chatrl::domains Catch2::Catch2WithMain chatrl_warnings)
catch_discover_tests(chatrl-tests WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
                     PROPERTIES TIMEOUT 300)

# find_package(chatrl CONFIG) after cmake --install, and add_subdirectory, both from a user's project.
add_test(NAME install:find_package_and_add_subdirectory
         COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DBUILD_DIR=${PROJECT_BINARY_DIR}
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install-check -P ${CMAKE_CURRENT_SOURCE_DIR}/install/check.cmake)
set_tests_properties(install:find_package_and_add_subdirectory PROPERTIES TIMEOUT 300)

# Fault tests for chat-train's outputs: unwritable directory, file-size limit, full disk (a private tmpfs when
# unshare -m works), killed inside the write, SIGTERM during the write and during a recording.
if(CHATRL_BUILD_TOOLS)  # chat-train is defined later (tools/), the generator expression resolves it
  add_test(NAME tools:faults COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/faults.sh $<TARGET_FILE:chat-train>
                                     ${CMAKE_CURRENT_BINARY_DIR}/faults)
  set_tests_properties(tools:faults PROPERTIES TIMEOUT 120 FAIL_REGULAR_EXPRESSION "FAIL:")
endif()
