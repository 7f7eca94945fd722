# datri_node_runtime: what every datri process shares on top of the bus: the scenario file, the
# wall/simulated clocks, wire <-> core conversions, input checks (records, policy weights) and
# the main() wrapper.
add_library(datri_node_runtime scenario.cc node_support.cc policy_weights.cc episode_gate.cc)
datri_target_defaults(datri_node_runtime)
target_link_libraries(datri_node_runtime PUBLIC datri_world datri_agents_policy datri_bus CLI11::CLI11 spdlog::spdlog
                                                yaml-cpp)
