# SPDX-License-Identifier: MIT
# chat-bench: the paper's experiments and the speed/memory benchmarks (host program: may allocate, use
# double and threads). Every bench/*.cpp is part of it.
file(GLOB CHATRL_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(chat-bench ${CHATRL_BENCH_SOURCES})
if(NOT TARGET chatrl_train)  # the demo preset builds the bench without tools/ (CHATRL_BUILD_TOOLS=OFF)
  add_subdirectory(${PROJECT_SOURCE_DIR}/tools/train ${PROJECT_BINARY_DIR}/tools/train)
endif()
target_link_libraries(chat-bench PRIVATE chatrl::train chatrl::core chatrl::domains chatrl_warnings)
find_package(Threads REQUIRED)
target_link_libraries(chat-bench PRIVATE Threads::Threads)
install(TARGETS chat-bench)

# `chat-bench paper --quick`: every experiment at reduced trials, end to end (tables, JSON, CSV, SVG). A smoke
# run of the whole pipeline, not a check of the paper's numbers; skipped under the sanitizers (10x slower).
if(CHATRL_BUILD_TESTS AND NOT CHATRL_SANITIZE)
  add_test(NAME bench:paper-quick
           COMMAND ${CMAKE_COMMAND} -E env sh -c "rm -rf paper-quick && mkdir paper-quick && '$<TARGET_FILE:chat-bench>' paper --out paper-quick --quick && test -s paper-quick/mario.svg && test -s paper-quick/keepaway_simple-response.json && test -s paper-quick/mario_figure2.svg && test -s paper-quick/mario_figure3.json && test -s paper-quick/mario_figure4.csv && test -s paper-quick/cartpole.json"
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(bench:paper-quick PROPERTIES TIMEOUT 900 LABELS bench)
endif()

# `chat-bench merge`: slices 0:1 + 1:2 of a tiny Keepaway and Mario experiment merge to the unsliced 0:2 run's
# JSON (wall time aside), CSV and SVG; overlapping, missing, mismatched and malformed slices are refused.
if(CHATRL_BUILD_TESTS)
  add_test(NAME bench:merge
           COMMAND ${CMAKE_COMMAND} -E env sh -c "rm -rf merge-check && mkdir merge-check && cd merge-check && sh '${CMAKE_CURRENT_SOURCE_DIR}/merge_check.sh' '$<TARGET_FILE:chat-bench>'"
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(bench:merge PROPERTIES TIMEOUT 120 LABELS bench)
  # `chat-bench compare` on the miniature of the real server's data: its outputs, and bad input refused (exit 2,
  # one line, no output).
  add_test(NAME bench:compare
           COMMAND ${CMAKE_COMMAND} -E env sh -c "rm -rf compare-check && mkdir compare-check && cd compare-check && sh '${CMAKE_CURRENT_SOURCE_DIR}/compare_check.sh' '$<TARGET_FILE:chat-bench>' '${PROJECT_SOURCE_DIR}/tests/bench/data/keepaway-real-mini'"
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(bench:compare PROPERTIES TIMEOUT 120 LABELS bench FAIL_REGULAR_EXPRESSION "FAIL:")
  # Outputs that cannot be written, and demonstrations no model fits, refused before anything runs.
  add_test(NAME bench:outputs
           COMMAND ${CMAKE_COMMAND} -E env sh -c "rm -rf outputs-check && mkdir outputs-check && cd outputs-check && sh '${CMAKE_CURRENT_SOURCE_DIR}/outputs_check.sh' '$<TARGET_FILE:chat-bench>' '${PROJECT_SOURCE_DIR}/tests/models/data/keepaway_simple_response.csv'"
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(bench:outputs PROPERTIES TIMEOUT 120 LABELS bench FAIL_REGULAR_EXPRESSION "FAIL:")
  # keepaway_distribution_check.sh and `chat-bench ks`: one build against itself gives D = 0 (the same episodes);
  # two seed sets of one build do not differ at 5 %; a missing log is one located error, exit 2.
  add_test(NAME bench:distribution-check
           COMMAND ${CMAKE_COMMAND} -E env sh -c "rm -rf distribution-check && mkdir distribution-check && cd distribution-check && sh '${CMAKE_CURRENT_SOURCE_DIR}/distribution_check_test.sh' '$<TARGET_FILE:chat-bench>' '${CMAKE_CURRENT_SOURCE_DIR}/keepaway_distribution_check.sh'"
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(bench:distribution-check PROPERTIES TIMEOUT 120 LABELS bench FAIL_REGULAR_EXPRESSION "FAIL:")
  # `chat-bench soak` on 1e5 cycles (about 1 s): no weight saturates, the report is written.
  add_test(NAME bench:soak-small
           COMMAND ${CMAKE_COMMAND} -E env sh -c "'$<TARGET_FILE:chat-bench>' soak --domain keepaway --steps 100000 --json soak-small.json && grep -q '\"ok\": true' soak-small.json"
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(bench:soak-small PROPERTIES TIMEOUT 120 LABELS bench)
  # --keepers/--takers/--region (issue 20 item 4): 4v3 eval and 5v4 on 30 m learn name their sizes in the JSON and
  # the .kwy header; an uncompiled pair is refused with exit 2.
  add_test(NAME bench:keepaway-team
           COMMAND ${CMAKE_COMMAND} -E env sh -c "b='$<TARGET_FILE:chat-bench>' && $b eval --domain keepaway --keepers 4 --takers 3 --policy hand --episodes 20 --json --kwy t43.kwy > t43.json && grep -q '\"keepers\": 4, \"takers\": 3, \"region_m\": 20' t43.json && head -3 t43.kwy | tr '\\n' '|' | grep -q '^# Keepers: 4|# Takers:  3|# Region:  20 x 20|$' && $b learn --domain keepaway --keepers 5 --takers 4 --region 30 --hours 0.05 --trials 1 --json --kwy t54.kwy > t54.json && grep -q '\"keepers\": 5, \"takers\": 4, \"region_m\": 30' t54.json && grep -q '^# Region:  30 x 30$' t54.kwy && { $b eval --domain keepaway --keepers 4 --takers 2 2> t42.err; test $? -eq 2; } && grep -q 'the compiled games are 3v2, 4v3 and 5v4' t42.err"
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(bench:keepaway-team PROPERTIES TIMEOUT 120 LABELS bench)
  # Small-memory learning (issue 22 item 4): --memory 256 --tables shared and --table-log2 8 run and say their sizes
  # (Keepaway's learners below 64 KiB, Mario's agent below 32 KiB); 4v3 with a small table and an odd log2 are
  # refused with exit 2.
  add_test(NAME bench:small-memory
           COMMAND ${CMAKE_COMMAND} -E env sh -c "b='$<TARGET_FILE:chat-bench>' && $b learn --domain keepaway --memory 256 --tables shared --hours 0.05 --trials 1 --json > k.json && grep -q '\"tables\": \"shared\", \"memory\": 256, \"keepers_bytes\": [1-5][0-9][0-9][0-9][0-9],' k.json && $b learn --domain mario --table-log2 8 --episodes 5 --trials 1 --json > m.json && grep -q '\"table_entries\": 256, \"table_bytes\": 12288, \"agent_bytes\": [1-2][0-9][0-9][0-9][0-9],' m.json && { $b learn --domain keepaway --keepers 4 --takers 3 --memory 256 2> k43.err; test $? -eq 2; } && grep -q 'smaller tables are built for 3v2 only' k43.err && { $b learn --domain mario --table-log2 9 2> m9.err; test $? -eq 2; } && grep -q 'must be 8, 10, 12, 14, 16 or 18' m9.err"
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(bench:small-memory PROPERTIES TIMEOUT 120 LABELS bench)
endif()
