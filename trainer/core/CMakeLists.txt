# datri_trainer_common: the parts of the learner that need no torch (configuration, GAE,
# running statistics, sequence batching, the env interface, the policy file writer).
add_library(datri_trainer_common config.cc gae.cc running_stats.cc rollout_buffer.cc
                                 sequence_batching.cc policy_writer.cc)
datri_target_defaults(datri_trainer_common)
target_link_libraries(datri_trainer_common PUBLIC datri_base datri_agents_policy yaml-cpp)

# datri_trainer_core: recurrent MAPPO in libtorch (torch stays private: the public headers,
# trainer.h and torch_runtime.h, are torch-free; the others are internal).
if(DATRI_WITH_TORCH)
  add_library(datri_trainer_core trainer.cc torch_runtime.cc networks.cc learner.cc rollout.cc
                                 ppo_loss.cc ppo_update.cc online_update.cc checkpoint.cc
                                 policy_io.cc)
  datri_target_defaults(datri_trainer_core)
  target_link_libraries(datri_trainer_core PUBLIC datri_trainer_common PRIVATE ${TORCH_LIBRARIES})
endif()

# The vectorized environment (no torch).
add_subdirectory(env)

# ppo_bench: the PPO update's tensor parts (log-probability, the GRU actor over a chunk).
if(DATRI_WITH_TORCH AND DATRI_BUILD_BENCHMARKS)
  add_executable(ppo_bench ppo_bench.cc)
  datri_target_defaults(ppo_bench)
  target_link_libraries(ppo_bench PRIVATE datri_trainer_core benchmark::benchmark ${TORCH_LIBRARIES})
endif()
