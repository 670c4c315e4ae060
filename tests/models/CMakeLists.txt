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
                                  ${CHATRL_MODEL_HEADERS})
add_dependencies(chatrl-model-tests chatrl-model-headers)
target_include_directories(chatrl-model-tests PRIVATE ${CHATRL_MODELS_GEN} ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(chatrl-model-tests PRIVATE chatrl::core Catch2::Catch2WithMain chatrl_warnings)
catch_discover_tests(chatrl-model-tests TEST_PREFIX "models:" PROPERTIES TIMEOUT 300)

# The binary itself follows the bad-input rules (the in-process tests cover the messages).
add_test(NAME chat-train.binary.bad-input
  COMMAND ${CMAKE_COMMAND} -DCHAT_TRAIN=$<TARGET_FILE:chat-train> -DIN=${TOOLS_DATA}/bad/nan.csv
          -DSCRATCH=${CMAKE_CURRENT_BINARY_DIR}/bad_input_out.csv -P ${CMAKE_CURRENT_SOURCE_DIR}/bad_input.cmake)
