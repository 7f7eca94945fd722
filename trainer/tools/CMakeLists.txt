add_library(datri_eval_report eval_report.cc)
datri_target_defaults(datri_eval_report)
target_link_libraries(datri_eval_report PUBLIC datri_env nlohmann_json::nlohmann_json)

add_executable(datri-eval datri_eval.cc)
datri_target_defaults(datri-eval)
target_link_libraries(datri-eval PRIVATE datri_eval_report CLI11::CLI11 spdlog::spdlog)
