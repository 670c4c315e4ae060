# SPDX-License-Identifier: MIT
# chat-train: host tool (record / play demonstrations, CSV/ARFF, J48 / EM-Gaussian / MLP fitting, constexpr header export).
add_executable(chat-train main.cpp)
target_link_libraries(chat-train PRIVATE chatrl::core chatrl::domains chatrl_warnings)
target_include_directories(chat-train PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
