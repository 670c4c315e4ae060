# SPDX-License-Identifier: MIT
# Fits MODEL on IN again into SCRATCH and requires SCRATCH == EXPECTED byte for byte, except the
# "Regenerate:" comment line, which names the output path.
separate_arguments(opts UNIX_COMMAND "${OPTIONS}")
execute_process(COMMAND ${CHAT_TRAIN} fit --model ${MODEL} --in ${IN} --out ${SCRATCH} --name ${NAME} ${opts}
                RESULT_VARIABLE rc OUTPUT_QUIET)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "chat-train fit failed: ${rc}")
endif()
file(READ ${EXPECTED} a)
file(READ ${SCRATCH} b)
string(REGEX REPLACE "// Regenerate:[^\n]*\n" "" a "${a}")
string(REGEX REPLACE "// Regenerate:[^\n]*\n" "" b "${b}")
if(NOT a STREQUAL b)
  message(FATAL_ERROR "${SCRATCH} differs from ${EXPECTED}: the export is not deterministic")
endif()
file(REMOVE ${SCRATCH})
