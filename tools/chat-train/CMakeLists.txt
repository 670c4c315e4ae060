# SPDX-License-Identifier: MIT
# chat-train: host tool (record / play demonstrations, CSV/ARFF, J48 / EM-Gaussian / MLP fitting, constexpr header
# export). The fitting is chatrl::train (tools/train); this directory holds the program's own headers.
add_executable(chat-train main.cpp)
target_link_libraries(chat-train PRIVATE chatrl::train chatrl::core chatrl::domains chatrl_warnings)
target_include_directories(chat-train PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
