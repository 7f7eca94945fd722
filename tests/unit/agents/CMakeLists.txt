add_executable(agents_core_test
  dynamics_test.cc
  camera_test.cc
  detection_test.cc
  config_test.cc
  yaml_override_test.cc
  yaml_config_test.cc)
datri_target_defaults(agents_core_test)
target_link_libraries(agents_core_test PRIVATE datri_agents_core OpenCV::calib3d GTest::gtest_main)
gtest_discover_tests(agents_core_test PROPERTIES LABELS unit)

# The agent task layer (records and their noise, rewards) against independent references.
add_executable(agents_task_test record_noise_calibration_test.cc reward_test.cc)
datri_target_defaults(agents_task_test)
target_link_libraries(agents_task_test PRIVATE datri_agents_task GTest::gtest_main)
gtest_discover_tests(agents_task_test PROPERTIES LABELS unit)

# The progress line's arithmetic and output, on an injected clock.
add_executable(agents_base_progress_test progress_test.cc)
datri_target_defaults(agents_base_progress_test)
target_link_libraries(agents_base_progress_test PRIVATE datri_progress GTest::gtest_main)
gtest_discover_tests(agents_base_progress_test PROPERTIES LABELS unit)

# Fixed-memory percentiles against sorting the whole sample.
add_executable(agents_base_histogram_test log_histogram_test.cc)
datri_target_defaults(agents_base_histogram_test)
target_link_libraries(agents_base_histogram_test PRIVATE datri_base datri_estimator_core GTest::gtest_main)
gtest_discover_tests(agents_base_histogram_test PROPERTIES LABELS unit)

# The generator's normal variates against the normal's closed forms (CDF, tails, moments).
add_executable(agents_base_rng_test rng_test.cc)
datri_target_defaults(agents_base_rng_test)
target_link_libraries(agents_base_rng_test PRIVATE datri_base GTest::gtest_main)
gtest_discover_tests(agents_base_rng_test PROPERTIES LABELS unit)

# InlineVector constructs and destroys exactly what it holds.
add_executable(agents_base_inline_vector_test inline_vector_test.cc)
datri_target_defaults(agents_base_inline_vector_test)
target_link_libraries(agents_base_inline_vector_test PRIVATE datri_base GTest::gtest_main)
gtest_discover_tests(agents_base_inline_vector_test PROPERTIES LABELS unit)
