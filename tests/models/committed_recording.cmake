# SPDX-License-Identifier: MIT
# committed_recording.cmake: a committed demonstration recorded by chat-train (tests/models/data) must be what
# `chat-train record` makes with the same options today, byte for byte (record is deterministic).
#   cmake -DCHAT_TRAIN=<exe> -DEXPECTED=<csv> -DSCRATCH=<csv> "-DRECORD=<record options, ;-separated>"
#         -P committed_recording.cmake
execute_process(COMMAND ${CHAT_TRAIN} record ${RECORD} --out ${SCRATCH}
                RESULT_VARIABLE rc OUTPUT_QUIET ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "chat-train record failed (${rc}): ${err}")
endif()
file(SHA256 ${EXPECTED} a)
file(SHA256 ${SCRATCH} b)
if(NOT a STREQUAL b)
  string(REPLACE ";" " " how "${RECORD}")
  message(FATAL_ERROR "${EXPECTED} is stale: chat-train record ${how} now makes ${SCRATCH}.\n"
                      "Re-record it (and regenerate the headers fitted on it) if the change is intended.")
endif()
file(REMOVE ${SCRATCH})
message("${EXPECTED} is up to date")
