# SPDX-License-Identifier: MIT
# Host tools: chatrl::train, the fitting library (tools/train), and chat-train (issues #6, #7), which links it;
# install-deps is a script.
if(NOT TARGET chatrl_train)  # tests/ may have added it first
  add_subdirectory(train)
endif()
add_subdirectory(chat-train)
# Golden tests of the exported model headers: fixture CSV -> chat-train fit -> header -> compiled test.
if(CHATRL_BUILD_TESTS)
  add_subdirectory(${PROJECT_SOURCE_DIR}/tests/models ${PROJECT_BINARY_DIR}/tests/models)
endif()
