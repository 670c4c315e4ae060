# SPDX-License-Identifier: MIT
# chat-train: host tool (CSV/ARFF demonstrations, J48 / EM-Gaussian / MLP fitting, constexpr header export).
add_executable(chat-train main.cpp)
target_link_libraries(chat-train PRIVATE chatrl::core chatrl_warnings)
target_include_directories(chat-train PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
