# SPDX-License-Identifier: MIT
# demo_to_device.cmake: cmake -P script behind the ctest `chat-train.demo-to-device`. Runs the steps of
# tools/chat-train/README.md "From demonstration to device" in WORK_DIR: record a Keepaway demonstration, fit
# GPHAT and export the header, build the small firmware (tests/models/device) that includes it for Cortex-M4
# and for the host, run it under QEMU and on the host, and require exit status 0, every check vector agreeing,
# and byte-identical outputs.
#   cmake -DCHAT_TRAIN=<exe> -DSOURCE_DIR=<chatrl> -DWORK_DIR=<scratch> -DQEMU=<qemu-system-arm>
#         [-DGENERATOR=<cmake generator>] [-DWERROR=ON] -P demo_to_device.cmake
cmake_policy(VERSION 3.21)
foreach(var CHAT_TRAIN SOURCE_DIR WORK_DIR QEMU)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "demo_to_device.cmake: -D${var}=... is required")
  endif()
endforeach()
if(NOT DEFINED WERROR)
  set(WERROR OFF)
endif()
set(gen "")
if(GENERATOR)
  set(gen -G "${GENERATOR}")
endif()

function(step what)
  string(TIMESTAMP t0 "%s%f" UTC)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  string(TIMESTAMP t1 "%s%f" UTC)
  math(EXPR ms "(${t1} - ${t0}) / 1000")
  if(NOT rc STREQUAL "0")
    message(FATAL_ERROR "${what} failed (${rc}):\n${out}\n${err}")
  endif()
  message("${what}: ok (${ms} ms)")
  set(step_out "${out}" PARENT_SCOPE)
endfunction()

file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR})
set(csv ${WORK_DIR}/keepaway_demo.csv)
set(header ${WORK_DIR}/keepaway_gphat.hpp)

# 1. record
step("1 record" ${CHAT_TRAIN} record --domain keepaway --source simple-response --episodes 20 --seed 1 --out ${csv})
message("${step_out}")
# The committed demonstration of the MCU demo is this command's output; say so when it is due for re-recording.
set(committed ${SOURCE_DIR}/tests/models/data/keepaway_simple_response.csv)
execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${csv} ${committed} RESULT_VARIABLE differs)
if(differs)
  message("note: ${committed} differs from a fresh recording (the simulator or the demonstrators changed); "
          "re-record it and refit port/demos/models/keepaway_gphat.hpp (tools/chat-train/README.md)")
else()
  message("the committed demonstration ${committed} is this recording")
endif()
# 2. fit
step("2 fit" ${CHAT_TRAIN} fit --model gaussian --in ${csv} --out ${header} --name keepaway_gphat --actions 1,2
     --checks 32)
message("${step_out}")
# 3-4. the small firmware with that header, for Cortex-M4 and for the host
set(firmware ${SOURCE_DIR}/tests/models/device)
step("3 configure for Cortex-M4" ${CMAKE_COMMAND} ${gen} -S ${firmware} -B ${WORK_DIR}/m4
     -DCMAKE_TOOLCHAIN_FILE=${SOURCE_DIR}/port/mcu/toolchain-cortex-m4.cmake -DCMAKE_BUILD_TYPE=MinSizeRel
     -DCHATRL_WERROR=${WERROR} -DCHATRL_MODEL_HEADER=${header})
step("4 build for Cortex-M4" ${CMAKE_COMMAND} --build ${WORK_DIR}/m4 --target keepaway-firmware)
step("4 configure for the host" ${CMAKE_COMMAND} ${gen} -S ${firmware} -B ${WORK_DIR}/host
     -DCMAKE_BUILD_TYPE=Release -DCHATRL_WERROR=${WERROR} -DCHATRL_MODEL_HEADER=${header})
step("4 build for the host" ${CMAKE_COMMAND} --build ${WORK_DIR}/host --target keepaway-firmware)
# 5. run under QEMU and on the host
include(${SOURCE_DIR}/port/mcu/qemu.cmake)
chatrl_qemu_command(qemu_command mps2-an386 "${QEMU}")
step("5 run under QEMU (mps2-an386)" ${qemu_command} ${WORK_DIR}/m4/programs/keepaway-firmware.elf)
set(mcu_out "${step_out}")
step("5 run on the host" ${WORK_DIR}/host/programs/keepaway-firmware)
set(host_out "${step_out}")
file(WRITE ${WORK_DIR}/mcu.out "${mcu_out}")
file(WRITE ${WORK_DIR}/host.out "${host_out}")
if(NOT mcu_out MATCHES "checks 32 agree 32 ")
  message(FATAL_ERROR "the firmware's check vectors disagree with the trainer:\n${mcu_out}")
endif()
if(NOT mcu_out STREQUAL host_out)
  message(FATAL_ERROR "QEMU and host outputs differ (${WORK_DIR}/mcu.out, ${WORK_DIR}/host.out)")
endif()
string(LENGTH "${mcu_out}" bytes)
message("identical on the host and mps2-an386: ${bytes} bytes\n${mcu_out}")
