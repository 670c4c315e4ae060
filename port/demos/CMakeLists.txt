# SPDX-License-Identifier: MIT
# port/demos: the programs that run unchanged on the host and on Cortex-M under QEMU. Each prints integers
# only, so the host-vs-MCU tests can require byte-identical output. chatrl-empty is the size baseline,
# chatrl-hello the port smoke test; mountain-car-sim the simulator alone; mountain-car-demo learns and prints one
# line per episode; mountain-car-bench is the instruction-count harness (bench/mcu/insn-count.sh); mario-demo
# learns a generated Mario level with Q-learning; model-bench is the instruction-count harness of the confidence
# models (GPHAT, PPR with GPHAT, J48 tree, int8 MLP; bench/mcu/insn-count.sh --program model-bench);
# cartpole-demo, cartpole-chat-demo and cartpole-bench are the same three for Cartpole; cartpole-drop-demo learns
# Cartpole with DRoP (online confidence, core's drop.hpp) over the committed GPHAT header; arith-bench the
# instruction-count harness of the integer building blocks (64-bit products, Q16.16 multiply, 32-bit division).
chatrl_add_program(chatrl-empty SOURCES empty.cpp)
chatrl_add_program(chatrl-hello SOURCES hello.cpp)
chatrl_add_program(mountain-car-sim SOURCES mountain_car_sim.cpp)
chatrl_add_program(mountain-car-demo SOURCES mountain_car_demo.cpp)
chatrl_add_program(mountain-car-bench SOURCES mountain_car_bench.cpp)
chatrl_add_program(mario-demo SOURCES mario_demo.cpp)
chatrl_add_program(keepaway-gphat-demo SOURCES keepaway_gphat_demo.cpp)
chatrl_add_program(keepaway-demo SOURCES keepaway_demo.cpp)
# keepaway-4v3-demo: the same learning keepers at another team size (4v3, compile-time sizes; issue 20 item 4).
chatrl_add_program(keepaway-4v3-demo SOURCES keepaway_4v3_demo.cpp)
chatrl_add_program(model-bench SOURCES model_bench.cpp)
# Cartpole (domains/cartpole/README.md "On a Cortex-M"): no-prior learning, CHAT (PPR over the committed GPHAT
# header models/cartpole_gphat.hpp) and the instruction-count harness of one agent step.
chatrl_add_program(cartpole-demo SOURCES cartpole_demo.cpp)
chatrl_add_program(cartpole-chat-demo SOURCES cartpole_chat_demo.cpp)
chatrl_add_program(cartpole-drop-demo SOURCES cartpole_drop_demo.cpp)
chatrl_add_program(cartpole-bench SOURCES cartpole_bench.cpp)
# Small-memory configurations (issue 22 item 4): the Mountain Car and Cartpole demos on 1,024 weights per action,
# under 24 KiB of static RAM (small_memory.hpp).
chatrl_add_program(mountain-car-small-demo SOURCES mountain_car_small_demo.cpp)
chatrl_add_program(cartpole-small-demo SOURCES cartpole_small_demo.cpp)
# keepaway-small-demo: Keepaway's smallest learning size measured, 256 shared weights per action.
chatrl_add_program(keepaway-small-demo SOURCES keepaway_small_demo.cpp)
# arith-bench: the cost of a 64-bit product, a Q16.16 multiply, a 32-bit division per core (issue 22 item 3).
chatrl_add_program(arith-bench SOURCES arith_bench.cpp)

# readme-learn: the README's "Your own task" learn.cpp, exactly as the README shows it (tests/readme extracts it,
# records the demonstration and runs chat-train fit in the host build's tests/readme/gen). The host build passes
# that directory to the Cortex-M sub-builds (CHATRL_README_GEN_DIR), so mcu:<cpu>:readme-learn diffs the README's
# program on the device against the host, byte for byte.
if(NOT CMAKE_CROSSCOMPILING AND CHATRL_BUILD_TESTS AND CHATRL_BUILD_TOOLS)
  set(CHATRL_README_GEN_DIR ${PROJECT_BINARY_DIR}/tests/readme/gen)
  set(CHATRL_README_GEN_DIR ${CHATRL_README_GEN_DIR} PARENT_SCOPE)  # port/cmake/mcu_tests.cmake passes it on
endif()
if(CHATRL_README_GEN_DIR)
  set(_readme_sources ${CHATRL_README_GEN_DIR}/learn.cpp ${CHATRL_README_GEN_DIR}/balance.hpp
                      ${CHATRL_README_GEN_DIR}/balance_tree.hpp)
  set_source_files_properties(${_readme_sources} PROPERTIES GENERATED TRUE)
  chatrl_add_program(readme-learn SOURCES ${_readme_sources})
  target_include_directories(readme-learn PRIVATE ${CHATRL_README_GEN_DIR})
  if(NOT CMAKE_CROSSCOMPILING)
    add_dependencies(readme-learn readme-generated)  # tests/readme: extract, record, fit
  endif()
endif()

if(CMAKE_CROSSCOMPILING)
  # Must fail to link (see heap_canary.cpp); only the heap-link-fails test builds it.
  add_executable(chatrl-heap-canary EXCLUDE_FROM_ALL heap_canary.cpp)
  target_link_libraries(chatrl-heap-canary PRIVATE chatrl::port)
  set_target_properties(chatrl-heap-canary PROPERTIES SUFFIX .elf RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/programs)
  add_test(NAME heap-link-fails
           COMMAND ${CMAKE_COMMAND} --build ${PROJECT_BINARY_DIR} --target chatrl-heap-canary)
  set_tests_properties(heap-link-fails PROPERTIES
    PASS_REGULAR_EXPRESSION "undefined reference to `__wrap_(malloc|_malloc_r)'" TIMEOUT 120 LABELS mcu)
endif()
