# End-to-end tests over network namespaces (label e2e; need root and `ip netns`; skipped with
# return code 77 otherwise). Run by `deploy/test.sh --e2e`, not by CI.

# ---- LAN (deploy/lan/lan.sh): profiles, multi-namespace runs, direct vs emulated ----
if(TARGET datri_conformance_samples AND TARGET datri_bus_fastdds AND TARGET datri_bus_cyclonedds)
  add_executable(datri_lan_peer lan_peer.cc)
  datri_target_defaults(datri_lan_peer)
  target_link_libraries(datri_lan_peer PRIVATE datri_conformance_samples)
  add_executable(datri_lan_probe lan_probe.cc)
  datri_target_defaults(datri_lan_probe)
  target_link_libraries(datri_lan_probe PRIVATE datri_bus CLI11::CLI11 nlohmann_json::nlohmann_json)
endif()

# ---- Containers (deploy/docker/e2e.sh): image build, docker compose run, metrics report ----
# Its mirror detection alone, on apt configurations the test writes (no root, no docker: unit).
add_test(NAME docker_e2e_mirror
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/docker_mirror_test.sh ${PROJECT_SOURCE_DIR}/deploy/docker/e2e.sh)
set_tests_properties(docker_e2e_mirror PROPERTIES LABELS unit TIMEOUT 60)
# Needs root, docker.io, docker-compose and debootstrap (exit 77 = skipped); builds the image from
# scratch on a private daemon, so it is slow: one hour at most.
add_test(NAME docker_e2e COMMAND ${PROJECT_SOURCE_DIR}/deploy/docker/e2e.sh)
set_tests_properties(docker_e2e PROPERTIES LABELS e2e TIMEOUT 3600 SKIP_RETURN_CODE 77 RUN_SERIAL TRUE)
# The torch image and the compose `training` profile: datri-trainer in a container updates the
# policy after every episode and the agents' containers apply the pushed weights (~15 min image
# build on 2 cores).
add_test(NAME docker_e2e_training COMMAND ${PROJECT_SOURCE_DIR}/deploy/docker/e2e.sh --training)
set_tests_properties(docker_e2e_training PROPERTIES LABELS e2e TIMEOUT 3600 SKIP_RETURN_CODE 77
                     RUN_SERIAL TRUE)

if(TARGET datri_lan_peer AND TARGET datri-target AND TARGET datri-agent AND TARGET datri-channel
   AND TARGET datri-estimator)
  set(_lan_test ${CMAKE_CURRENT_SOURCE_DIR}/lan_test.sh)
  set(_lan_scenario ${PROJECT_SOURCE_DIR}/deploy/scenarios/smoke.yaml)
  # Slowed to real time: the wall-clock system is then insensitive to a loaded 2-core machine.
  set(_lan_sets --set system.time_scale=1)
  add_test(NAME e2e_lan_peers COMMAND ${_lan_test} ${CMAKE_BINARY_DIR} peers)
  add_test(NAME e2e_lan_fastdds
           COMMAND ${_lan_test} ${CMAKE_BINARY_DIR} check ${_lan_scenario} -d fastdds ${_lan_sets})
  add_test(NAME e2e_lan_cyclonedds
           COMMAND ${_lan_test} ${CMAKE_BINARY_DIR} check ${_lan_scenario} -d cyclonedds ${_lan_sets})
  add_test(NAME e2e_lan_mixed
           COMMAND ${_lan_test} ${CMAKE_BINARY_DIR} check ${_lan_scenario} -d mixed -D unicast
                   ${_lan_sets})  # multicast mixed: Fast DDS 2.9 assertion, see README
  add_test(NAME e2e_lan_unicast
           COMMAND ${_lan_test} ${CMAKE_BINARY_DIR} check ${_lan_scenario} -d cyclonedds -D unicast
                   ${_lan_sets})
  add_test(NAME e2e_lan_direct_vs_emulated
           COMMAND ${_lan_test} ${CMAKE_BINARY_DIR} compare ${_lan_scenario} -d fastdds -l 0.1
                   ${_lan_sets})
  set_tests_properties(e2e_lan_peers e2e_lan_fastdds e2e_lan_cyclonedds e2e_lan_mixed
                       e2e_lan_unicast e2e_lan_direct_vs_emulated
    PROPERTIES LABELS e2e SKIP_RETURN_CODE 77 TIMEOUT 900 RESOURCE_LOCK datri_lan_netns)
endif()
# ---- end of LAN block ----
