# Tests of the vectorized environment (trainer/core/env) and the agent task layer it composes
# (agents/core: records, observations, rewards, scripted baseline).
add_executable(env_test env_test.cc observation_test.cc curriculum_test.cc alloc_test.cc
                        paper_world_calibration_test.cc)
datri_target_defaults(env_test)
target_compile_definitions(env_test PRIVATE DATRI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(env_test PRIVATE datri_env GTest::gtest_main)
gtest_discover_tests(env_test PROPERTIES LABELS unit)

add_executable(env_eval_tool_test eval_tool_test.cc)
datri_target_defaults(env_eval_tool_test)
target_compile_definitions(env_eval_tool_test PRIVATE DATRI_EVAL_BIN="$<TARGET_FILE:datri-eval>"
                           DATRI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(env_eval_tool_test datri-eval)
target_link_libraries(env_eval_tool_test PRIVATE datri_estimator_core GTest::gtest_main
                                                 nlohmann_json::nlohmann_json)
gtest_discover_tests(env_eval_tool_test PROPERTIES LABELS unit)

# The world's configuration and the scenario file (agents/world, idl/runtime).
add_executable(world_config_test world_config_test.cc)
datri_target_defaults(world_config_test)
target_compile_definitions(world_config_test PRIVATE DATRI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(world_config_test PRIVATE datri_node_runtime GTest::gtest_main)
gtest_discover_tests(world_config_test PROPERTIES LABELS unit)

# The node runtime's clock rules (idl/runtime/node_support.h), by hand.
add_executable(node_clock_test node_clock_test.cc)
datri_target_defaults(node_clock_test)
target_link_libraries(node_clock_test PRIVATE datri_node_runtime GTest::gtest_main)
gtest_discover_tests(node_clock_test PROPERTIES LABELS unit)

# The state/detection pairing every pairing node uses (idl/runtime/pairing.h), by hand.
add_executable(pairing_test pairing_test.cc)
datri_target_defaults(pairing_test)
target_link_libraries(pairing_test PRIVATE datri_node_runtime GTest::gtest_main)
gtest_discover_tests(pairing_test PROPERTIES LABELS unit)

# The agent's check of received policy weights (idl/runtime/policy_weights.h), by hand.
add_executable(policy_weights_test policy_weights_test.cc)
datri_target_defaults(policy_weights_test)
target_link_libraries(policy_weights_test PRIVATE datri_node_runtime GTest::gtest_main)
gtest_discover_tests(policy_weights_test PROPERTIES LABELS unit)

# The node runtime's checks of received samples and Episode messages (idl/runtime), by hand.
add_executable(input_checks_test input_checks_test.cc)
datri_target_defaults(input_checks_test)
target_link_libraries(input_checks_test PRIVATE datri_node_runtime GTest::gtest_main)
gtest_discover_tests(input_checks_test PROPERTIES LABELS unit)
