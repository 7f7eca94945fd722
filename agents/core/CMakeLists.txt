# datri_base: the small shared base (asserts, config errors, YAML helpers, random numbers) that
# every core module builds on. It lives here because the agent's frame is where every model starts.
add_library(datri_base INTERFACE)
target_include_directories(datri_base INTERFACE $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(datri_base INTERFACE Eigen3::Eigen yaml-cpp nlohmann_json::nlohmann_json)

# datri_progress: the progress line of long jobs (datri-eval, datri-launch).
add_library(datri_progress base/progress.cc)
datri_target_defaults(datri_progress)

# datri_agents_core: frames, agent state, configuration, body/gimbal/zoom dynamics, camera
# model and the simulated detector.
add_library(datri_agents_core
  config.cc
  dynamics.cc
  camera.cc
  detection.cc)
datri_target_defaults(datri_agents_core)
target_link_libraries(datri_agents_core PUBLIC datri_base Eigen3::Eigen yaml-cpp)

# datri_agents_policy: the policy file reader and the Eigen-only actor inference (GRU / MLP)
# that deployed agents run; the trainer writes the same file format.
add_library(datri_agents_policy policy_file.cc policy.cc)
datri_target_defaults(datri_agents_policy)
target_link_libraries(datri_agents_policy PUBLIC datri_base Eigen3::Eigen
                      PRIVATE nlohmann_json::nlohmann_json)

# datri_agents_task: what an agent knows and optimises, shared by the vectorized simulator and
# the datri-agent process: the shared record, observations (eq. 6), rewards (eqs. 15-18) and the
# scripted baseline controller.
add_library(datri_agents_task record.cc observation.cc reward.cc scripted_policy.cc)
datri_target_defaults(datri_agents_task)
target_link_libraries(datri_agents_task PUBLIC datri_agents_core datri_estimator_core)
