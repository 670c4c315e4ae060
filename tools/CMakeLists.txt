# SPDX-License-Identifier: MIT
# Host tools: chat-train (issues #6, #7); install-deps is a script.
add_subdirectory(chat-train)
# Golden tests of the exported model headers: fixture CSV -> chat-train fit -> header -> compiled test.
if(CHATRL_BUILD_TESTS)
  add_subdirectory(${PROJECT_SOURCE_DIR}/tests/models ${PROJECT_BINARY_DIR}/tests/models)
endif()
