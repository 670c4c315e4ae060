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
if(NOT TARGET chatrl_train)  # tests/ comes before tools/ and bench/, which share it
  add_subdirectory(${PROJECT_SOURCE_DIR}/tools/train ${PROJECT_BINARY_DIR}/tools/train)
endif()
target_link_libraries(chatrl-tests PRIVATE chatrl::train chatrl::core chatrl::domains Catch2::Catch2WithMain
                                           chatrl_warnings)
catch_discover_tests(chatrl-tests WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
                     PROPERTIES TIMEOUT 300)

# find_package(chatrl CONFIG) after cmake --install, and add_subdirectory, both from a user's project.
add_test(NAME install:find_package_and_add_subdirectory
         COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DBUILD_DIR=${PROJECT_BINARY_DIR}
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install-check -P ${CMAKE_CURRENT_SOURCE_DIR}/install/check.cmake)
set_tests_properties(install:find_package_and_add_subdirectory PROPERTIES TIMEOUT 300)

# The README's "Your own task", compiled and run exactly as the README shows it (tests/readme/CMakeLists.txt).
if(CHATRL_BUILD_TOOLS)
  add_subdirectory(readme)
endif()

# Fault tests for chat-train's outputs: unwritable directory, file-size limit, full disk (a private tmpfs when
# unshare -m works), killed inside the write, SIGTERM during the write and during a recording.
if(CHATRL_BUILD_TOOLS)  # chat-train is defined later (tools/), the generator expression resolves it
  add_test(NAME tools:faults COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/faults.sh $<TARGET_FILE:chat-train>
                                     ${CMAKE_CURRENT_BINARY_DIR}/faults)
  set_tests_properties(tools:faults PROPERTIES TIMEOUT 120 FAIL_REGULAR_EXPRESSION "FAIL:")
endif()

# `chat-bench experiment --demo` checks its file before any run: a malformed one (no features= on the chatrl-demo
# line) and a well-formed one of the wrong shape each give exit 2, chat-train's located line, and no output.
if(CHATRL_BUILD_BENCH)  # chat-bench is defined later (bench/), the generator expression resolves it
  set(_chatrl_bad_demo_cases
      "missing_features|bad/missing_features.csv|1:43: error: missing features=<n> on the chatrl-demo line"
      "wrong_shape|good/iris.arff|1:1: error: a Keepaway demonstration has 13 features and 3 actions, got 4 and 3")
  foreach(c IN LISTS _chatrl_bad_demo_cases)
    string(REPLACE "|" ";" c "${c}")
    list(GET c 0 name)
    list(GET c 1 file)
    list(GET c 2 message)
    set(in ${CMAKE_CURRENT_SOURCE_DIR}/tools/data/${file})
    add_test(NAME bench:bad-demo:${name}
             COMMAND ${CMAKE_COMMAND} -DCHAT_BENCH=$<TARGET_FILE:chat-bench> -DIN=${in} "-DEXPECTED=${in}:${message}"
                     -DSCRATCH=${CMAKE_CURRENT_BINARY_DIR}/bad_demo_${name} -P ${CMAKE_CURRENT_SOURCE_DIR}/bench/bad_demo.cmake)
    set_tests_properties(bench:bad-demo:${name} PROPERTIES TIMEOUT 60 LABELS bench)
  endforeach()
endif()
