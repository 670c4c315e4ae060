# SPDX-License-Identifier: MIT
# readme_learn.cmake: runs the README's learn.cpp (-DPROGRAM=...) and checks what it prints: exit 0, three lines
# "mean_steps N weights C" (one per 100 episodes), and a learner that balances: the last 100 episodes' mean is at
# least MIN_LAST steps (the README's CHAT agent with the tree prior measures 376, 437, 463 on this seed).
set(MIN_LAST 400)
execute_process(COMMAND ${PROGRAM} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "learn.cpp exited ${rc}: ${err}")
endif()
string(REGEX MATCHALL "mean_steps ([0-9]+) weights ([0-9]+)\n" lines "${out}")
list(LENGTH lines n)
if(NOT n EQUAL 3)
  message(FATAL_ERROR "learn.cpp printed ${n} block lines, expected 3:\n${out}")
endif()
list(GET lines 2 last)
string(REGEX REPLACE "mean_steps ([0-9]+) .*" "\\1" last_mean "${last}")
if(last_mean LESS MIN_LAST)
  message(FATAL_ERROR "learn.cpp's episodes 201-300 average ${last_mean} steps, expected >= ${MIN_LAST}:\n${out}")
endif()
message(STATUS "learn.cpp:\n${out}")
