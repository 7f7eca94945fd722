# datri_plot (deploy/plot): the figures' data against hand computations, and datri-plot end to
# end (needs gnuplot, which deploy/install-deps.sh installs: without it these tests fail).
add_executable(plot_data_test plot_data_test.cc)
datri_target_defaults(plot_data_test)
target_link_libraries(plot_data_test PRIVATE datri_plot GTest::gtest_main)
gtest_discover_tests(plot_data_test PROPERTIES LABELS unit)

add_executable(plot_tool_test plot_tool_test.cc)
datri_target_defaults(plot_tool_test)
target_compile_definitions(plot_tool_test PRIVATE DATRI_PLOT_BIN="$<TARGET_FILE:datri-plot>")
add_dependencies(plot_tool_test datri-plot)
target_link_libraries(plot_tool_test PRIVATE GTest::gtest_main)
gtest_discover_tests(plot_tool_test PROPERTIES LABELS unit)
