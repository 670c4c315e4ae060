# SPDX-License-Identifier: MIT
# tests/readme: the README's "Your own task", built and run exactly as shown. readme-extract copies the marked
# blocks of README.md (balance.hpp, record.cpp, learn.cpp) into the build tree; the build then runs record.cpp
# (demo.csv) and `chat-train fit` (balance_tree.hpp) as the README says; port/demos compiles learn.cpp against the
# header as the program readme-learn, for the host and for Cortex-M4/M3 (mcu:<cpu>:readme-learn: byte-identical).
#   readme:balance-is-cartpole  the README's environment steps bit for bit like domains/cartpole (Q8.24, double)
#   readme:learn                learn.cpp runs; its three lines are checked (readme_learn.cmake)
set(_gen ${CMAKE_CURRENT_BINARY_DIR}/gen)
file(MAKE_DIRECTORY ${_gen})
add_executable(readme-extract extract.cpp)
target_link_libraries(readme-extract PRIVATE chatrl_warnings)
add_custom_command(OUTPUT ${_gen}/balance.hpp ${_gen}/record.cpp ${_gen}/learn.cpp
  COMMAND readme-extract ${PROJECT_SOURCE_DIR}/README.md ${_gen} balance.hpp record.cpp learn.cpp
  DEPENDS readme-extract ${PROJECT_SOURCE_DIR}/README.md
  COMMENT "README.md: extracting the 'Your own task' blocks")

add_executable(readme-record ${_gen}/record.cpp ${_gen}/balance.hpp)
target_include_directories(readme-record PRIVATE ${_gen})
target_link_libraries(readme-record PRIVATE chatrl::core chatrl_warnings)
add_custom_command(OUTPUT ${_gen}/demo.csv COMMAND readme-record DEPENDS readme-record WORKING_DIRECTORY ${_gen}
  COMMENT "README step 2: recording the PD controller")
add_custom_command(OUTPUT ${_gen}/balance_tree.hpp
  COMMAND chat-train fit --model tree --in demo.csv --out balance_tree.hpp
  DEPENDS chat-train ${_gen}/demo.csv WORKING_DIRECTORY ${_gen}
  COMMENT "README step 3: chat-train fit")

# The generated sources, as one target: port/demos builds learn.cpp as the program readme-learn (chatrl_add_program:
# host, and the Cortex-M sub-builds through CHATRL_README_GEN_DIR, with mcu:<cpu>:readme-learn comparing them).
add_custom_target(readme-generated DEPENDS ${_gen}/balance.hpp ${_gen}/learn.cpp ${_gen}/balance_tree.hpp)

add_executable(readme-balance-check check_balance.cpp ${_gen}/balance.hpp)
target_include_directories(readme-balance-check PRIVATE ${_gen})
target_link_libraries(readme-balance-check PRIVATE chatrl::core chatrl::domains chatrl_warnings)

add_test(NAME readme:balance-is-cartpole COMMAND readme-balance-check)
add_test(NAME readme:learn COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:readme-learn>
                                   -P ${CMAKE_CURRENT_SOURCE_DIR}/readme_learn.cmake)
set_tests_properties(readme:balance-is-cartpole readme:learn PROPERTIES TIMEOUT 120)
