# SPDX-License-Identifier: MIT
# `chat-bench experiment --demo FILE` on a bad demonstration (issue #18 item 7): the file is read and checked
# before any run, so the run stops with exit status 2 and exactly one line, chat-train's located error EXPECTED
# (`file:line:col: error: message`); nothing on stdout (no run started), no output written, an existing output
# untouched and no temporary file left.
file(REMOVE ${SCRATCH}.json ${SCRATCH}.csv ${SCRATCH}.json.tmp ${SCRATCH}.csv.tmp)
file(WRITE ${SCRATCH}.csv "precious\n")
execute_process(COMMAND ${CHAT_BENCH} experiment --domain keepaway --demo ${IN} --methods no-prior,gphat --trials 1
                        --hours 0.01 --threads 1 --json ${SCRATCH}.json --csv ${SCRATCH}.csv
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 2)
  message(FATAL_ERROR "expected exit status 2, got ${rc} (stderr: ${err})")
endif()
if(NOT err STREQUAL "${EXPECTED}\n")
  message(FATAL_ERROR "expected exactly the line '${EXPECTED}', got: '${err}'")
endif()
if(NOT out STREQUAL "")
  message(FATAL_ERROR "expected nothing on stdout, got: ${out}")
endif()
if(EXISTS ${SCRATCH}.json OR EXISTS ${SCRATCH}.json.tmp OR EXISTS ${SCRATCH}.csv.tmp)
  message(FATAL_ERROR "an output or a temporary file was written")
endif()
file(READ ${SCRATCH}.csv kept)
if(NOT kept STREQUAL "precious\n")
  message(FATAL_ERROR "the existing output was modified")
endif()
file(REMOVE ${SCRATCH}.csv)
