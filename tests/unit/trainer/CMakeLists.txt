# Trainer unit tests. The policy-file and Eigen-inference tests of agents/core live in
# tests/unit/agents/policy_*_test.cc and are built here, next to the trainer that writes the files.

# Test support: a toy VecEnv the trainer's tests train on.
add_library(datri_trainer_test_support STATIC toy_env.cc)
datri_target_defaults(datri_trainer_test_support)
target_link_libraries(datri_trainer_test_support PUBLIC datri_trainer_common datri_base)

add_executable(trainer_common_test
  action_distribution_test.cc
  gae_test.cc
  running_stats_test.cc
  sequence_batching_test.cc
  config_test.cc
  toy_env_test.cc
  ../agents/policy_file_test.cc)
datri_target_defaults(trainer_common_test)
target_link_libraries(trainer_common_test PRIVATE datri_trainer_test_support datri_trainer_common
                      datri_agents_policy GTest::gtest_main)
gtest_discover_tests(trainer_common_test PROPERTIES LABELS unit)

if(DATRI_WITH_TORCH)
  add_executable(trainer_torch_test
    ppo_test.cc
    rollout_wiring_test.cc
    training_test.cc
    checkpoint_test.cc
    imitation_test.cc
    ../agents/policy_torch_equivalence_test.cc)
  datri_target_defaults(trainer_torch_test)
  # Torch too: ppo_test checks the loss functions on tensors (trainer/core/ppo_loss.h).
  target_link_libraries(trainer_torch_test PRIVATE datri_trainer_core datri_trainer_test_support
                        datri_agents_policy GTest::gtest_main ${TORCH_LIBRARIES})
  gtest_discover_tests(trainer_torch_test PROPERTIES LABELS unit ENVIRONMENT OPENBLAS_NUM_THREADS=1
                       DISCOVERY_TIMEOUT 60)
endif()

# datri-train's run file (torch-free) and, with torch, MAPPO on the real vectorized environment.
add_executable(trainer_run_test train_file_test.cc)
datri_target_defaults(trainer_run_test)
target_compile_definitions(trainer_run_test PRIVATE DATRI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(trainer_run_test PRIVATE datri_train_run GTest::gtest_main)
gtest_discover_tests(trainer_run_test PROPERTIES LABELS unit)

if(DATRI_WITH_TORCH)
  add_executable(trainer_vec_training_test vec_env_training_test.cc)
  datri_target_defaults(trainer_vec_training_test)
  target_link_libraries(trainer_vec_training_test PRIVATE datri_train_run datri_trainer_core
                        GTest::gtest_main)
  gtest_discover_tests(trainer_vec_training_test PROPERTIES LABELS unit
                       ENVIRONMENT OPENBLAS_NUM_THREADS=1 DISCOVERY_TIMEOUT 60)
endif()

if(DATRI_WITH_TORCH)
  add_test(NAME trainer_datri_train_tool
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/datri_train_tool_test.sh $<TARGET_FILE:datri-train>)
  set_tests_properties(trainer_datri_train_tool PROPERTIES LABELS unit TIMEOUT 120)
  # A run without a budget is refused (exit 2); --forever ends at Ctrl-C with its files saved.
  add_test(NAME trainer_datri_train_budget
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/datri_train_budget_test.sh $<TARGET_FILE:datri-train>)
  set_tests_properties(trainer_datri_train_budget PROPERTIES LABELS unit TIMEOUT 120)
  # --print-config: --set keys with or without their section (env., trainer., run.) give the same
  # run file, and the printed file reads back unchanged.
  add_test(NAME trainer_datri_train_set_keys_without_section
           COMMAND sh -c "d=$(mktemp -d) && $0 --config $1 --print-config --set spawn.max_pointing_error_deg=40 --set rollout_length=64 --set envs=8 > $d/a.yaml && $0 --config $1 --print-config --set env.spawn.max_pointing_error_deg=40 --set trainer.rollout_length=64 --set run.envs=8 > $d/b.yaml && cmp $d/a.yaml $d/b.yaml && grep -q '^    max_pointing_error_deg: 40$' $d/a.yaml && grep -q '^  rollout_length: 64$' $d/a.yaml && grep -q '^  envs: 8$' $d/a.yaml && $0 --config $d/a.yaml --print-config > $d/c.yaml && cmp $d/a.yaml $d/c.yaml"
                   $<TARGET_FILE:datri-train> ${PROJECT_SOURCE_DIR}/trainer/configs/noisy.yaml)
  set_tests_properties(trainer_datri_train_set_keys_without_section PROPERTIES LABELS unit
                       TIMEOUT 60)
  add_test(NAME trainer_train_all_tool
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/train_all_tool_test.sh
                   ${PROJECT_SOURCE_DIR}/trainer/tools/train_all.sh $<TARGET_FILE_DIR:datri-train>)
  set_tests_properties(trainer_train_all_tool PROPERTIES LABELS unit TIMEOUT 120)
endif()

# Online training: PPO updates from externally collected sequences (datri-trainer's core).
if(DATRI_WITH_TORCH)
  add_executable(trainer_online_test online_update_test.cc)
  datri_target_defaults(trainer_online_test)
  target_link_libraries(trainer_online_test PRIVATE datri_trainer_core datri_agents_policy
                        GTest::gtest_main)
  gtest_discover_tests(trainer_online_test PROPERTIES LABELS unit ENVIRONMENT OPENBLAS_NUM_THREADS=1
                       DISCOVERY_TIMEOUT 60)
endif()
