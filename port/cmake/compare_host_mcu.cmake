# SPDX-License-Identifier: MIT
# compare_host_mcu.cmake: cmake -P script behind the mcu:<cpu>:<program> tests. Runs one program on the host and
# its MCU build under QEMU (Cortex-M or RISC-V, qemu.cmake), requires exit status 0 from both, and requires the two outputs to be
# byte-identical (the promise that fixed-point chatrl computes the same bits everywhere).
#   cmake -DHOST_EXE=<exe> -DELF=<elf> -DQEMU=<qemu-system-arm|riscv32> -DBOARD=<board> -DOUT_DIR=<dir>
#         [-DTIMEOUT=<s>] -P compare_host_mcu.cmake
# Both outputs stay in OUT_DIR (host.out, mcu.out, and QEMU's stderr in mcu.err, where the start-up writes the
# stack high-water mark that bench/mcu/size-report.sh --stack-dir reads); a mismatch prints the first differing line.
cmake_policy(VERSION 3.21)  # -P scripts start with no policies set (CMP0007: keep empty list items)
foreach(var HOST_EXE ELF QEMU BOARD OUT_DIR)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "compare_host_mcu.cmake: -D${var}=... is required")
  endif()
endforeach()
if(NOT DEFINED TIMEOUT)
  set(TIMEOUT 60)
endif()
foreach(file HOST_EXE ELF)
  if(NOT EXISTS "${${file}}")
    message(FATAL_ERROR "${${file}}: error: no such file (build the host and MCU programs first)")
  endif()
endforeach()
include(${CMAKE_CURRENT_LIST_DIR}/../mcu/qemu.cmake)
chatrl_qemu_command(qemu_command "${BOARD}" "${QEMU}")
file(MAKE_DIRECTORY "${OUT_DIR}")
set(host_out "${OUT_DIR}/host.out")
set(mcu_out "${OUT_DIR}/mcu.out")

string(TIMESTAMP t0 "%s%f" UTC)
execute_process(COMMAND "${HOST_EXE}" OUTPUT_FILE "${host_out}" ERROR_VARIABLE host_err
                RESULT_VARIABLE host_rc TIMEOUT ${TIMEOUT})
string(TIMESTAMP t1 "%s%f" UTC)
execute_process(COMMAND ${qemu_command} "${ELF}" INPUT_FILE /dev/null OUTPUT_FILE "${mcu_out}"
                ERROR_VARIABLE mcu_err RESULT_VARIABLE mcu_rc TIMEOUT ${TIMEOUT})
string(TIMESTAMP t2 "%s%f" UTC)
file(WRITE "${OUT_DIR}/mcu.err" "${mcu_err}")
math(EXPR host_ms "(${t1} - ${t0}) / 1000")
math(EXPR mcu_ms "(${t2} - ${t1}) / 1000")

if(NOT host_rc STREQUAL "0")
  message(FATAL_ERROR "${HOST_EXE}: error: host run exited with '${host_rc}'\n${host_err}")
endif()
if(NOT mcu_rc STREQUAL "0")
  # 99: the fault handler ran (port/mcu/startup.c); 134: QEMU lockup (no vector table, FPU off, ...).
  file(READ "${mcu_out}" mcu_text)
  message(FATAL_ERROR "${ELF}: error: ${BOARD} run exited with '${mcu_rc}'\n--- stdout:\n${mcu_text}\n--- stderr:\n${mcu_err}")
endif()

file(READ "${host_out}" host_text)
file(READ "${mcu_out}" mcu_text)
string(LENGTH "${host_text}" host_bytes)
execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files "${host_out}" "${mcu_out}" RESULT_VARIABLE same)
if(NOT same EQUAL 0)
  string(REPLACE "\n" ";" host_lines "${host_text}")
  string(REPLACE "\n" ";" mcu_lines "${mcu_text}")
  list(LENGTH host_lines nh)
  list(LENGTH mcu_lines nm)
  set(line 0)
  while(line LESS nh AND line LESS nm)
    list(GET host_lines ${line} h)
    list(GET mcu_lines ${line} m)
    if(NOT h STREQUAL m)
      break()
    endif()
    math(EXPR line "${line} + 1")
  endwhile()
  math(EXPR shown "${line} + 1")
  set(h "<end of output>")
  set(m "<end of output>")
  if(line LESS nh)
    list(GET host_lines ${line} h)
  endif()
  if(line LESS nm)
    list(GET mcu_lines ${line} m)
  endif()
  message(FATAL_ERROR "${ELF}: error: output differs from the host's at line ${shown}\n"
                      "  host: ${h}\n  ${BOARD}: ${m}\n(full outputs: ${host_out}, ${mcu_out})")
endif()

string(REGEX MATCHALL "\n" newlines "${host_text}")
list(LENGTH newlines line_count)
string(REGEX REPLACE "\n$" "" trimmed "${host_text}")
string(REGEX REPLACE ".*\n" "" last_line "${trimmed}")
set(stack "")
if(mcu_err MATCHES "chatrl: (stack high-water [0-9]+ of [0-9]+ bytes)")
  set(stack "; ${CMAKE_MATCH_1}")
endif()
message("identical on host and ${BOARD}: ${host_bytes} bytes, ${line_count} lines "
        "(host ${host_ms} ms, qemu ${mcu_ms} ms${stack}); last line: ${last_line}")
