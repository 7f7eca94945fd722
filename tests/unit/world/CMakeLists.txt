# The world's definition (agents/world): spawn distribution, the critic's global state, the
# sensor processes, the world files and the estimator's track in the world step.
add_executable(world_test spawn_test.cc global_state_test.cc sensor_processes_test.cc
                          tracking_test.cc world_files_test.cc)
datri_target_defaults(world_test)
target_link_libraries(world_test PRIVATE datri_world GTest::gtest_main)
gtest_discover_tests(world_test PROPERTIES LABELS unit)
