# SPDX-License-Identifier: MIT
# chat-bench: the paper's experiments and the speed/memory benchmarks (host program: may allocate, use
# double and threads). Every bench/*.cpp is part of it.
file(GLOB CHATRL_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(chat-bench ${CHATRL_BENCH_SOURCES})
target_link_libraries(chat-bench PRIVATE chatrl::core chatrl::domains chatrl_warnings)
target_include_directories(chat-bench PRIVATE ${PROJECT_SOURCE_DIR}/tools)  # chat-train's trainers, in process
find_package(Threads REQUIRED)
target_link_libraries(chat-bench PRIVATE Threads::Threads)
install(TARGETS chat-bench)
