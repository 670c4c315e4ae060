# SPDX-License-Identifier: MIT
# Runs the chat-train binary on a bad file: exit status 2, one `file:line:col: error:` line, no output written,
# and an existing output untouched.
file(WRITE ${SCRATCH} "precious\n")
execute_process(COMMAND ${CHAT_TRAIN} convert --in ${IN} --out ${SCRATCH} RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 2)
  message(FATAL_ERROR "expected exit status 2, got ${rc}")
endif()
if(NOT err MATCHES "^[^\n]+:[0-9]+:[0-9]+: error: [^\n]+\n$")
  message(FATAL_ERROR "expected one 'file:line:col: error:' line, got: ${err}")
endif()
file(READ ${SCRATCH} kept)
if(NOT kept STREQUAL "precious\n")
  message(FATAL_ERROR "the existing output was modified")
endif()
if(EXISTS ${SCRATCH}.tmp)
  message(FATAL_ERROR "a temporary file was left behind")
endif()
file(REMOVE ${SCRATCH})
