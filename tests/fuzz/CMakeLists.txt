# SPDX-License-Identifier: MIT
# libFuzzer targets (Clang only, CHATRL_FUZZ=ON; the `clang` preset turns it on). Each target is also a
# ctest test that fuzzes for CHATRL_FUZZ_SECONDS from its seed corpus in tests/fuzz/corpus/<name>; run one
# longer by hand: build/clang/tests/fuzz/fuzz_<name> -max_total_time=600 tests/fuzz/corpus/<name>
set(CHATRL_FUZZ_SECONDS 20 CACHE STRING "seconds each fuzz target runs under ctest")
function(chatrl_fuzz_target name)
  add_executable(fuzz_${name} fuzz_${name}.cpp ${ARGN})
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all -g)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_include_directories(fuzz_${name} PRIVATE ${PROJECT_SOURCE_DIR}/bench ${PROJECT_SOURCE_DIR}/tools)
  target_link_libraries(fuzz_${name} PRIVATE chatrl::train chatrl::core chatrl::domains chatrl_warnings)
  set(corpus ${CMAKE_CURRENT_BINARY_DIR}/corpus-${name})
  add_test(NAME fuzz:${name}
           COMMAND ${CMAKE_COMMAND} -E env ASAN_OPTIONS=detect_leaks=1
                   $<TARGET_FILE:fuzz_${name}> -max_total_time=${CHATRL_FUZZ_SECONDS} -print_final_stats=1
                   ${corpus} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  set_tests_properties(fuzz:${name} PROPERTIES TIMEOUT 600 FIXTURES_REQUIRED fuzz_corpus_${name})
  add_test(NAME fuzz:${name}:corpus-dir COMMAND ${CMAKE_COMMAND} -E make_directory ${corpus})
  set_tests_properties(fuzz:${name}:corpus-dir PROPERTIES FIXTURES_SETUP fuzz_corpus_${name})
endfunction()

chatrl_fuzz_target(fixed)
chatrl_fuzz_target(agent)
chatrl_fuzz_target(cli)
chatrl_fuzz_target(demo)  # chat-train's CSV and ARFF readers (first byte: 0 CSV, 1 ARFF)
chatrl_fuzz_target(model)  # exported-model parameters (tree, Gaussian, MLP) and states through them
