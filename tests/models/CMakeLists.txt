# SPDX-License-Identifier: MIT
# Golden tests of the exported model headers (issue #7): at build time chat-train fits each fixture and writes
# its header; chatrl-model-tests compiles the headers and runs every check vector (the trainer's inputs and
# answers) through the core evaluators. Included from tools/CMakeLists.txt because it needs the chat-train
# target; the same lines work from tests/CMakeLists.txt as `add_subdirectory(models)`.
find_package(Catch2 2 REQUIRED)
include(Catch)

set(CHATRL_MODELS_GEN ${CMAKE_CURRENT_BINARY_DIR}/generated)
set(CHATRL_MODEL_HEADERS "")
set(TOOLS_DATA ${PROJECT_SOURCE_DIR}/tests/tools/data)
set(MODELS_DATA ${CMAKE_CURRENT_SOURCE_DIR}/data)

# chatrl_fit_model(<name> <model> <input> [chat-train fit options...]) -> generated/chatrl/models/<name>.hpp
function(chatrl_fit_model name model input)
  set(out ${CHATRL_MODELS_GEN}/chatrl/models/${name}.hpp)
  add_custom_command(OUTPUT ${out}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${CHATRL_MODELS_GEN}/chatrl/models
    COMMAND $<TARGET_FILE:chat-train> fit --model ${model} --in ${input} --out ${out} --name ${name} ${ARGN}
    DEPENDS chat-train ${input}
    COMMENT "chat-train fit --model ${model} ${name}"
    VERBATIM)
  set(CHATRL_MODEL_HEADERS ${CHATRL_MODEL_HEADERS} ${out} PARENT_SCOPE)
  # Same input, same bytes: regenerate into a scratch file and compare.
  string(REPLACE ";" " " options "${ARGN}")
  add_test(NAME chat-train.deterministic.${name}
    COMMAND ${CMAKE_COMMAND} -DCHAT_TRAIN=$<TARGET_FILE:chat-train> -DMODEL=${model} -DIN=${input} -DNAME=${name}
            -DEXPECTED=${out} -DSCRATCH=${CMAKE_CURRENT_BINARY_DIR}/regen_${name}.hpp "-DOPTIONS=${options}"
            -P ${CMAKE_CURRENT_SOURCE_DIR}/regenerate_and_compare.cmake)
endfunction()

chatrl_fit_model(iris_tree tree ${TOOLS_DATA}/good/iris.arff)
chatrl_fit_model(glass_tree_ova2 tree ${TOOLS_DATA}/good/glass.arff --one-vs-all 1)
chatrl_fit_model(diabetes_tree tree ${TOOLS_DATA}/good/diabetes.arff --checks 200)
chatrl_fit_model(keepaway_like_gphat gaussian ${MODELS_DATA}/keepaway_like.csv --actions 1,2)
chatrl_fit_model(iris_gauss gaussian ${TOOLS_DATA}/good/iris.arff)
chatrl_fit_model(glass_gauss_diag gaussian ${TOOLS_DATA}/good/glass.arff --covariance diagonal)
chatrl_fit_model(keepaway_like_mlp mlp ${MODELS_DATA}/keepaway_like.csv --epochs 100)
chatrl_fit_model(iris_mlp mlp ${TOOLS_DATA}/good/iris.arff)

add_custom_target(chatrl-model-headers DEPENDS ${CHATRL_MODEL_HEADERS})
add_executable(chatrl-model-tests golden_tree.cpp golden_gaussian.cpp golden_mlp.cpp
                                  golden_cartpole.cpp ${CHATRL_MODEL_HEADERS})
add_dependencies(chatrl-model-tests chatrl-model-headers)
# port/demos: golden_cartpole.cpp runs the committed Cartpole headers (models/cartpole_*.hpp) in closed loop.
target_include_directories(chatrl-model-tests PRIVATE ${CHATRL_MODELS_GEN} ${PROJECT_SOURCE_DIR}/tests
                                                      ${PROJECT_SOURCE_DIR}/port/demos)
target_link_libraries(chatrl-model-tests PRIVATE chatrl::core chatrl::domains Catch2::Catch2WithMain chatrl_warnings)
catch_discover_tests(chatrl-model-tests TEST_PREFIX "models:" PROPERTIES TIMEOUT 300)

# The binary itself follows the bad-input rules (the in-process tests cover the messages).
add_test(NAME chat-train.binary.bad-input
  COMMAND ${CMAKE_COMMAND} -DCHAT_TRAIN=$<TARGET_FILE:chat-train> -DIN=${TOOLS_DATA}/bad/nan.csv
          -DSCRATCH=${CMAKE_CURRENT_BINARY_DIR}/bad_input_out.csv -P ${CMAKE_CURRENT_SOURCE_DIR}/bad_input.cmake)

# From demonstration to device (tools/chat-train/README.md). The MCU demo port/demos/keepaway_gphat_demo.cpp
# includes a committed header, since a cross build cannot run chat-train: it must be what chat-train makes of the
# committed demonstration now (run from the source tree, as the header's "Regenerate:" line says).
function(chatrl_committed_header name model input options)
  add_test(NAME chat-train.committed.${name}
    COMMAND ${CMAKE_COMMAND} -DCHAT_TRAIN=$<TARGET_FILE:chat-train> -DMODEL=${model} -DIN=${input} -DNAME=${name}
            -DEXPECTED=${PROJECT_SOURCE_DIR}/port/demos/models/${name}.hpp
            -DSCRATCH=${CMAKE_CURRENT_BINARY_DIR}/committed_${name}.hpp
            "-DOPTIONS=${options}"
            -P ${CMAKE_CURRENT_SOURCE_DIR}/committed_header.cmake
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(chat-train.committed.${name} PROPERTIES TIMEOUT 300)
endfunction()
chatrl_committed_header(keepaway_gphat gaussian tests/models/data/keepaway_simple_response.csv "--actions 1,2 --checks 32")
# The other committed headers of port/demos/models (port/demos/model_bench.cpp): a J48 tree of the same Keepaway
# demonstration, and the int8 MLP of a recorded Mario player demonstration (tests/models/data/mario_player.csv:
# `chat-train record --domain mario --source player --episodes 2 --seed 1`, 982 rows, 57 KiB).
chatrl_committed_header(keepaway_tree tree tests/models/data/keepaway_simple_response.csv "--checks 128")
chatrl_committed_header(mario_mlp mlp tests/models/data/mario_player.csv "--checks 64")
# The committed Mario demonstration is what `record` makes today (same options, same bytes).
add_test(NAME chat-train.committed.mario_player_csv
  COMMAND ${CMAKE_COMMAND} -DCHAT_TRAIN=$<TARGET_FILE:chat-train> -DEXPECTED=${MODELS_DATA}/mario_player.csv
          -DSCRATCH=${CMAKE_CURRENT_BINARY_DIR}/committed_mario_player.csv
          "-DRECORD=--domain;mario;--source;player;--episodes;2;--seed;1"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/committed_recording.cmake)
set_tests_properties(chat-train.committed.mario_player_csv PROPERTIES TIMEOUT 120)
# Cartpole (domains/cartpole/README.md "Recording and fitting"): the PD demonstration
# (tests/models/data/cartpole_pd.csv: `chat-train record --domain cartpole --source pd --episodes 2 --seed 1`, 1,000
# rows, 86 KiB) and the two headers of port/demos/cartpole_chat_demo.cpp and cartpole_bench.cpp fitted on it: the
# int8 MLP, and GPHAT with a 2^-10 ridge floor (near balance the velocities vary by mm/s; the default 2^-8 floor
# regularises 23 of its 68 standard deviations and fits 90.9 % of the rows; 2^-10: 10, 94.3 %).
chatrl_committed_header(cartpole_gphat gaussian tests/models/data/cartpole_pd.csv "--min-std 0.0009765625 --checks 32")
chatrl_committed_header(cartpole_mlp mlp tests/models/data/cartpole_pd.csv "--checks 32")
add_test(NAME chat-train.committed.cartpole_pd_csv
  COMMAND ${CMAKE_COMMAND} -DCHAT_TRAIN=$<TARGET_FILE:chat-train> -DEXPECTED=${MODELS_DATA}/cartpole_pd.csv
          -DSCRATCH=${CMAKE_CURRENT_BINARY_DIR}/committed_cartpole_pd.csv
          "-DRECORD=--domain;cartpole;--source;pd;--episodes;2;--seed;1"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/committed_recording.cmake)
set_tests_properties(chat-train.committed.cartpole_pd_csv PROPERTIES TIMEOUT 120)

# The whole path as a test: record -> fit -> the small firmware (tests/models/device) for Cortex-M4 and the host
# -> QEMU and host runs, byte-identical. Needs arm-none-eabi-g++ and qemu-system-arm; default follows
# CHATRL_MCU_TESTS (ON when they are found).
find_program(CHATRL_D2D_ARM_GXX arm-none-eabi-g++)
find_program(CHATRL_D2D_QEMU qemu-system-arm)
set(_chatrl_d2d_default OFF)
if(CHATRL_D2D_ARM_GXX AND CHATRL_D2D_QEMU AND (CHATRL_MCU_TESTS OR NOT DEFINED CHATRL_MCU_TESTS))
  set(_chatrl_d2d_default ON)
endif()
option(CHATRL_DEVICE_TEST "ctest chat-train.demo-to-device (record, fit, build for M4, run under QEMU)"
       ${_chatrl_d2d_default})
if(CHATRL_DEVICE_TEST)
  if(NOT CHATRL_D2D_ARM_GXX OR NOT CHATRL_D2D_QEMU)
    message(FATAL_ERROR "CHATRL_DEVICE_TEST=ON needs arm-none-eabi-g++ and qemu-system-arm")
  endif()
  add_test(NAME chat-train.demo-to-device
    COMMAND ${CMAKE_COMMAND} -DCHAT_TRAIN=$<TARGET_FILE:chat-train> -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
            -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/demo-to-device -DQEMU=${CHATRL_D2D_QEMU}
            "-DGENERATOR=${CMAKE_GENERATOR}" -DWERROR=${CHATRL_WERROR}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/demo_to_device.cmake)
  set_tests_properties(chat-train.demo-to-device PROPERTIES TIMEOUT 900 LABELS "mcu;demo-to-device")
endif()
