# Trainer unit tests. The policy-file and Eigen-inference tests of agents/core live in
# tests/unit/agents/policy_*_test.cc and are built here, next to the trainer that writes the files.
add_executable(trainer_common_test
  gae_test.cc
  running_stats_test.cc
  config_test.cc
  toy_env_test.cc
  ../agents/policy_file_test.cc)
datri_target_defaults(trainer_common_test)
target_link_libraries(trainer_common_test PRIVATE datri_trainer_common datri_agents_policy
                      GTest::gtest_main)
gtest_discover_tests(trainer_common_test PROPERTIES LABELS unit)

if(DATRI_WITH_TORCH)
  add_executable(trainer_torch_test
    ppo_test.cc
    training_test.cc
    checkpoint_test.cc
    ../agents/policy_torch_equivalence_test.cc)
  datri_target_defaults(trainer_torch_test)
  target_link_libraries(trainer_torch_test PRIVATE datri_trainer_core datri_agents_policy
                        GTest::gtest_main)
  gtest_discover_tests(trainer_torch_test PROPERTIES LABELS unit ENVIRONMENT OPENBLAS_NUM_THREADS=1
                       DISCOVERY_TIMEOUT 60)
endif()
