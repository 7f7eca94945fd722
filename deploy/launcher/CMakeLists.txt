add_executable(datri-launch launch_main.cc launcher.cc children.cc run_progress.cc trace_collector.cc
                            report_writer.cc)
datri_target_defaults(datri-launch)
# The nodes' libraries: --dds inproc runs them as threads of datri-launch.
target_link_libraries(datri-launch PRIVATE datri_node_runtime datri_agent_node datri_target_node
                                           datri_estimator_node datri_channel_node
                                           datri_progress datri_plot nlohmann_json::nlohmann_json)
