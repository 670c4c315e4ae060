# SPDX-License-Identifier: MIT
# ctest -P script: install chatrl into a scratch prefix, then build and run the consumer both ways.
# Inputs: SOURCE_DIR (chatrl's source), BUILD_DIR (the host build), WORK_DIR (scratch).
file(REMOVE_RECURSE ${WORK_DIR})
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${WORK_DIR}/prefix
                RESULT_VARIABLE rc OUTPUT_QUIET)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "cmake --install failed (${rc})")
endif()
foreach(mode package subdirectory)
  execute_process(COMMAND ${CMAKE_COMMAND} -S ${SOURCE_DIR}/tests/install -B ${WORK_DIR}/${mode}
                          -DCMAKE_PREFIX_PATH=${WORK_DIR}/prefix -DCHATRL_CONSUMER_MODE=${mode}
                          -DCHATRL_SOURCE_DIR=${SOURCE_DIR} -DCMAKE_BUILD_TYPE=Release
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "configuring the ${mode} consumer failed:\n${out}\n${err}")
  endif()
  execute_process(COMMAND ${CMAKE_COMMAND} --build ${WORK_DIR}/${mode} RESULT_VARIABLE rc OUTPUT_VARIABLE out
                  ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "building the ${mode} consumer failed:\n${out}\n${err}")
  endif()
  execute_process(COMMAND ${WORK_DIR}/${mode}/consumer RESULT_VARIABLE rc OUTPUT_VARIABLE out)
  if(NOT rc EQUAL 0 OR NOT out MATCHES "^steps [0-9]+")
    message(FATAL_ERROR "the ${mode} consumer failed (${rc}): ${out}")
  endif()
  message(STATUS "${mode} consumer: ${out}")
endforeach()
