add_library(datri_eval_report eval_report.cc)
datri_target_defaults(datri_eval_report)
target_link_libraries(datri_eval_report PUBLIC datri_env nlohmann_json::nlohmann_json)

add_executable(datri-eval datri_eval.cc)
datri_target_defaults(datri-eval)
target_link_libraries(datri-eval PRIVATE datri_eval_report datri_progress CLI11::CLI11 spdlog::spdlog)

# The run file of datri-train and the torch-free parts of a run (config, timed env, curves).
add_library(datri_train_run train_run.cc)
datri_target_defaults(datri_train_run)
target_link_libraries(datri_train_run PUBLIC datri_env datri_trainer_common yaml-cpp)

if(DATRI_WITH_TORCH)
  add_executable(datri-train datri_train.cc)
  datri_target_defaults(datri-train)
  target_link_libraries(datri-train PRIVATE datri_train_run datri_trainer_core CLI11::CLI11
                        spdlog::spdlog)
endif()
