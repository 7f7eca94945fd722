# datri_estimator_core: ray-intersection triangulation, multi-source and angular-only
# covariance, validity rules, the target tracker, evaluation metrics. Plain structs in and out; no DDS.
add_library(datri_estimator_core
  camera_observation.cc
  config.cc
  metrics.cc
  metrics_json.cc
  tracker.cc
  triangulation.cc)
datri_target_defaults(datri_estimator_core)
target_link_libraries(datri_estimator_core PUBLIC datri_base Eigen3::Eigen yaml-cpp
                                                  nlohmann_json::nlohmann_json)

if(DATRI_BUILD_BENCHMARKS)
  add_executable(estimator_bench estimator_bench.cc)
  datri_target_defaults(estimator_bench)
  target_link_libraries(estimator_bench PRIVATE datri_estimator_core benchmark::benchmark
                                                OpenCV::calib3d)
endif()
