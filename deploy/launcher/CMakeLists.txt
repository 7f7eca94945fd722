# datri_scenario: scenario files (env + system). datri_node_support: what every process shares.
add_library(datri_scenario scenario.cc)
datri_target_defaults(datri_scenario)
target_link_libraries(datri_scenario PUBLIC datri_env yaml-cpp)

add_library(datri_node_support node_support.cc)
datri_target_defaults(datri_node_support)
target_link_libraries(datri_node_support PUBLIC datri_scenario datri_bus datri_env CLI11::CLI11
                                                spdlog::spdlog)

add_executable(datri-launch launch_main.cc launcher.cc)
datri_target_defaults(datri-launch)
target_link_libraries(datri-launch PRIVATE datri_node_support nlohmann_json::nlohmann_json)
