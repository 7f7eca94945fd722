# datri_world: the simulated world that every runtime shares (the vectorized simulator and the
# DDS processes): its configuration, curriculum, seed table, spawn, perception, step rules,
# estimator scoring, the single-world step, traces and the critic's global state. It sits on the
# module cores and below the simulator, the trainer and the nodes.
# The named world files, built in (world_files.h).
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/worlds/paper.yaml DATRI_WORLD_PAPER)
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/worlds/easy.yaml DATRI_WORLD_EASY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS worlds/paper.yaml worlds/easy.yaml)
configure_file(world_files.cc.in ${CMAKE_CURRENT_BINARY_DIR}/world_files.cc @ONLY)
add_library(datri_world ${CMAKE_CURRENT_BINARY_DIR}/world_files.cc curriculum.cc env_config.cc spawn.cc global_state.cc
                        perception.cc sensor_processes.cc step_rules.cc scoring.cc tracking.cc trace.cc world.cc)
datri_target_defaults(datri_world)
target_link_libraries(datri_world PUBLIC datri_agents_task datri_target_core datri_channel_core
                                         datri_estimator_core)
