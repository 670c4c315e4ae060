# SPDX-License-Identifier: MIT
# chatrl-tests: every tests/**/test_*.cpp in one Catch2 v2 binary (prebuilt main), one CTest test per TEST_CASE.
find_package(Catch2 2 REQUIRED)
include(Catch)

file(GLOB_RECURSE CHATRL_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/test_*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/*/*/test_*.cpp)
list(REMOVE_DUPLICATES CHATRL_TEST_SOURCES)
add_executable(chatrl-tests ${CHATRL_TEST_SOURCES})
target_include_directories(chatrl-tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/bench
                                               ${PROJECT_SOURCE_DIR}/tools)
target_link_libraries(chatrl-tests PRIVATE chatrl::core chatrl::domains Catch2::Catch2WithMain chatrl_warnings)
catch_discover_tests(chatrl-tests WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
                     PROPERTIES TIMEOUT 300)
