# SPDX-License-Identifier: MIT
# committed_header.cmake: a committed generated header (STYLE.md section 7) must be what chat-train makes of its
# committed input today: fits MODEL on IN (a path relative to the working directory, the source tree, as in the
# header's own "Regenerate:" line) into SCRATCH and requires SCRATCH == EXPECTED byte for byte, except that line.
#   cmake -DCHAT_TRAIN=<exe> -DMODEL=<m> -DIN=<rel> -DNAME=<n> -DEXPECTED=<hpp> -DSCRATCH=<hpp> -DOPTIONS=<...>
#         -P committed_header.cmake
separate_arguments(opts UNIX_COMMAND "${OPTIONS}")
execute_process(COMMAND ${CHAT_TRAIN} fit --model ${MODEL} --in ${IN} --out ${SCRATCH} --name ${NAME} ${opts}
                RESULT_VARIABLE rc OUTPUT_QUIET ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "chat-train fit failed (${rc}): ${err}")
endif()
file(READ ${EXPECTED} a)
file(READ ${SCRATCH} b)
string(REGEX MATCH "// Regenerate:[^\n]*" how "${a}")
string(REGEX REPLACE "// Regenerate:[^\n]*\n" "" a "${a}")
string(REGEX REPLACE "// Regenerate:[^\n]*\n" "" b "${b}")
if(NOT a STREQUAL b)
  message(FATAL_ERROR "${EXPECTED} is stale: it differs from what chat-train makes of ${IN} now (${SCRATCH}).\n"
                      "Regenerate it from the source tree with the header's own line:\n  ${how}")
endif()
file(REMOVE ${SCRATCH})
message("${EXPECTED} is up to date")
