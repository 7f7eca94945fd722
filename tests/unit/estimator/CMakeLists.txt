add_executable(estimator_core_test
  config_test.cc
  covariance_mc_test.cc
  jacobian_test.cc
  metrics_test.cc
  tracker_test.cc
  triangulation_test.cc)
datri_target_defaults(estimator_core_test)
target_link_libraries(estimator_core_test PRIVATE datri_estimator_core OpenCV::calib3d
                                                  GTest::gtest_main)
gtest_discover_tests(estimator_core_test PROPERTIES LABELS unit)

add_executable(estimator_tool_test triangulate_tool_test.cc)
datri_target_defaults(estimator_tool_test)
target_link_libraries(estimator_tool_test PRIVATE datri_triangulate_io GTest::gtest_main)
target_compile_definitions(estimator_tool_test
                           PRIVATE DATRI_TRIANGULATE_EXE="$<TARGET_FILE:datri-triangulate>")
add_dependencies(estimator_tool_test datri-triangulate)
gtest_discover_tests(estimator_tool_test PROPERTIES LABELS unit)
