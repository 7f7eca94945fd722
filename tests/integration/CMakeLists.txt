# Multi-process tests: whole scenarios through datri-launch (label integration). Each test has
# its own DDS domain id so tests may run in parallel.

# Every shell script of the tree answers --help at once, without side effects (label unit).
add_test(NAME scripts_answer_help
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/scripts_help_test.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(scripts_answer_help PROPERTIES LABELS unit TIMEOUT 120)

if(NOT TARGET datri-launch)
  return()
endif()
set(_launch $<TARGET_FILE:datri-launch>)
set(_sh ${CMAKE_CURRENT_SOURCE_DIR}/scenario_test.sh)
set(_sc ${PROJECT_SOURCE_DIR}/deploy/scenarios)
set(_deps datri-agent datri-target datri-channel datri-estimator)
# datri-launch --print-config: the whole scenario as run, read back to the same scenario.
add_test(NAME launch_print_config_reads_back
         COMMAND sh -c "d=$(mktemp -d) && $0 --config $1 --print-config --set system.episodes=3 > $d/a.yaml && grep -q 'episodes: 3' $d/a.yaml && $0 --config $d/a.yaml --print-config > $d/b.yaml && cmp $d/a.yaml $d/b.yaml"
                 ${_launch} ${_sc}/default.yaml)
set_tests_properties(launch_print_config_reads_back PROPERTIES LABELS unit TIMEOUT 60)
# Online training of the scripted baseline (no log-probabilities) is refused at scenario load,
# naming the field, before any process starts.
set(_trainer_bin)
if(TARGET datri-trainer)
  set(_trainer_bin $<TARGET_FILE:datri-trainer>)
endif()
add_test(NAME launch_refuses_scripted_online_training
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/refuse_scripted_training_test.sh ${_launch}
                 ${_sc}/default.yaml ${_trainer_bin})
set_tests_properties(launch_refuses_scripted_online_training PROPERTIES LABELS unit TIMEOUT 60)
# --set keys with or without their section (system., env.) give the same scenario.
add_test(NAME launch_set_keys_without_section
         COMMAND sh -c "d=$(mktemp -d) && $0 --config $1 --print-config --set episodes=4 --set spawn.max_pointing_error_deg=40 > $d/a.yaml && $0 --config $1 --print-config --set system.episodes=4 --set env.spawn.max_pointing_error_deg=40 > $d/b.yaml && cmp $d/a.yaml $d/b.yaml && grep -q '^  episodes: 4$' $d/a.yaml && grep -q '^    max_pointing_error_deg: 40$' $d/a.yaml"
                 ${_launch} ${_sc}/default.yaml)
set_tests_properties(launch_set_keys_without_section PROPERTIES LABELS unit TIMEOUT 60)
if(DATRI_WITH_FASTDDS)
  add_test(NAME integration_smoke_fastdds COMMAND ${_sh} ${_launch} ${_sc}/smoke.yaml channel 141)
  add_test(NAME integration_kill_agent COMMAND ${_sh} ${_launch} ${_sc}/smoke.yaml kill 144)
  add_test(NAME integration_smoke_direct COMMAND ${_sh} ${_launch} ${_sc}/smoke.yaml smoke 145
           --set system.network=direct)
  add_test(NAME integration_stall_channel COMMAND ${_sh} ${_launch} ${_sc}/smoke.yaml stall 162)
  add_test(NAME integration_kill_estimator
           COMMAND ${_sh} ${_launch} ${_sc}/smoke.yaml kill_estimator 163)
  add_test(NAME integration_late_estimator
           COMMAND ${_sh} ${_launch} ${_sc}/smoke.yaml late_estimator 164)
  set_property(TEST integration_late_estimator APPEND PROPERTY ENVIRONMENT
               "DATRI_ESTIMATOR=$<TARGET_FILE:datri-estimator>")
  set_tests_properties(integration_smoke_fastdds integration_smoke_direct
                       PROPERTIES LABELS integration TIMEOUT 90)
  # Fault tests (label fault): crashes, stalls, late joins, and supervision with restarts
  # (restart_test.sh; DDS domains 165-169).
  set_tests_properties(integration_kill_agent integration_stall_channel integration_kill_estimator
                       integration_late_estimator PROPERTIES LABELS "integration;fault" TIMEOUT 90)
  set(_rs ${CMAKE_CURRENT_SOURCE_DIR}/restart_test.sh)
  set(_restart_domain 165)
  foreach(_p estimator channel agent_1 target)
    add_test(NAME integration_restart_${_p} COMMAND ${_rs} ${_launch} ${_sc}/smoke.yaml ${_p}
             ${_restart_domain})
    set_tests_properties(integration_restart_${_p} PROPERTIES LABELS "integration;fault" TIMEOUT 120)
    math(EXPR _restart_domain "${_restart_domain} + 1")
  endforeach()
  if(TARGET datri-trainer AND EXISTS ${PROJECT_SOURCE_DIR}/trainer/policies/noisy.policy)
    add_test(NAME integration_restart_trainer COMMAND ${_rs} ${_launch} ${_sc}/smoke_training.yaml
             trainer 169)
    set_tests_properties(integration_restart_trainer PROPERTIES LABELS "integration;fault"
                         TIMEOUT 150 ENVIRONMENT OPENBLAS_NUM_THREADS=1)
  endif()
endif()
if(DATRI_WITH_CYCLONEDDS)
  add_test(NAME integration_smoke_cyclonedds COMMAND ${_sh} ${_launch} ${_sc}/smoke_cyclonedds.yaml smoke 142)
  set_tests_properties(integration_smoke_cyclonedds PROPERTIES LABELS integration TIMEOUT 90)
endif()
if(DATRI_WITH_FASTDDS AND DATRI_WITH_CYCLONEDDS)
  add_test(NAME integration_smoke_mixed COMMAND ${_sh} ${_launch} ${_sc}/smoke_mixed.yaml smoke 143)
  set_tests_properties(integration_smoke_mixed PROPERTIES LABELS integration TIMEOUT 90)
endif()
# The report's figures (datri-plot; gnuplot from install-deps), and a report without them when
# gnuplot is missing. In-process nodes: no DDS domain.
add_test(NAME integration_report_figures
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/report_figures_test.sh ${_launch} ${_sc}/smoke.yaml)
set_tests_properties(integration_report_figures PROPERTIES LABELS integration TIMEOUT 90)
# The smoke runs' metrics against the vectorized simulator on the same scenario and seed.
if(TARGET datri-eval)
  foreach(_t integration_smoke_fastdds integration_smoke_direct integration_smoke_cyclonedds
             integration_smoke_mixed)
    if(TEST ${_t})
      set_property(TEST ${_t} APPEND PROPERTY ENVIRONMENT "DATRI_EVAL=$<TARGET_FILE:datri-eval>")
    endif()
  endforeach()
endif()

# A policy file of another observation layout is refused by name. DDS domain 151.
if(DATRI_WITH_FASTDDS AND EXISTS ${PROJECT_SOURCE_DIR}/trainer/policies/noisy.policy)
  add_test(NAME integration_agent_policy_layout
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/agent_policy_layout_test.sh $<TARGET_FILE:datri-agent>
                   ${_sc}/smoke.yaml ${PROJECT_SOURCE_DIR}/trainer/policies/noisy.policy 151)
  set_tests_properties(integration_agent_policy_layout PROPERTIES LABELS integration TIMEOUT 60)
endif()

add_library(datri_integration_support STATIC launch_support.cc)
datri_target_defaults(datri_integration_support)
target_link_libraries(datri_integration_support PUBLIC nlohmann_json::nlohmann_json)

# Forged messages (future stamps, zero quaternions, foreign and out-of-sequence Episode messages)
# against every node of a step-locked run on the in-process bus: counted per reason, the metrics
# those of a clean run. In-process domains 160 and 161.
add_executable(integration_rogue_input_test rogue_input_test.cc)
datri_target_defaults(integration_rogue_input_test)
target_link_libraries(integration_rogue_input_test PRIVATE datri_integration_support datri_agent_node
                                                           datri_target_node datri_estimator_node
                                                           datri_channel_node GTest::gtest_main)
target_compile_definitions(integration_rogue_input_test PRIVATE
                           DATRI_SMOKE_SCENARIO="${PROJECT_SOURCE_DIR}/deploy/scenarios/smoke.yaml")
add_test(NAME integration_rogue_input COMMAND integration_rogue_input_test)
set_tests_properties(integration_rogue_input PROPERTIES LABELS "integration;fault" TIMEOUT 120)

# datri-channel's statistics thread: whole batches, in order, the last one sent (in-process bus,
# domains 181-182).
add_executable(integration_stats_sender_test stats_sender_test.cc)
datri_target_defaults(integration_stats_sender_test)
target_link_libraries(integration_stats_sender_test PRIVATE datri_channel_node GTest::gtest_main)
add_test(NAME integration_stats_sender COMMAND integration_stats_sender_test)
set_tests_properties(integration_stats_sender PROPERTIES LABELS "integration" TIMEOUT 60)

# One lost TargetState does not stall the estimator's live output (wall clock, in-process bus,
# domain 173).
add_executable(integration_lost_truth_test lost_truth_test.cc)
datri_target_defaults(integration_lost_truth_test)
target_link_libraries(integration_lost_truth_test PRIVATE datri_integration_support
                                                          datri_estimator_node GTest::gtest_main)
target_compile_definitions(integration_lost_truth_test PRIVATE
                           DATRI_SMOKE_SCENARIO="${PROJECT_SOURCE_DIR}/deploy/scenarios/smoke.yaml")
add_test(NAME integration_lost_truth COMMAND integration_lost_truth_test)
set_tests_properties(integration_lost_truth PROPERTIES LABELS "integration;fault" TIMEOUT 60)

# C++ integration tests: the distributed run against the vectorized environment (estimator
# metrics) and against an independent Monte Carlo of the channel (AoI, latency). Wall-clock
# sensitive: run alone (RUN_SERIAL). DDS domains 146 and 147.
if(DATRI_WITH_FASTDDS AND TARGET datri_env)
  set(_default_scenario ${PROJECT_SOURCE_DIR}/deploy/scenarios/default.yaml)
  foreach(_t consistency aoi)
    add_executable(integration_${_t}_test ${_t}_test.cc)
    datri_target_defaults(integration_${_t}_test)
    target_link_libraries(integration_${_t}_test PRIVATE datri_integration_support datri_node_runtime datri_env
                                                         GTest::gtest_main)
    target_compile_definitions(integration_${_t}_test PRIVATE
                               DATRI_LAUNCH_EXE="${_launch}"
                               DATRI_SCENARIO_FILE="${_default_scenario}")
    add_dependencies(integration_${_t}_test ${_deps} datri-launch)
    add_test(NAME integration_${_t} COMMAND integration_${_t}_test)
    set_tests_properties(integration_${_t} PROPERTIES LABELS integration TIMEOUT 150 RUN_SERIAL TRUE)
  endforeach()
endif()

# Online training: datri-trainer pushes PolicyWeights, the agents' later transitions carry the
# new version. DDS domains 148 (Fast DDS) and 149 (Cyclone DDS).
if(TARGET datri-trainer)
  set(_ot ${CMAKE_CURRENT_SOURCE_DIR}/online_training_test.sh)
  if(DATRI_WITH_FASTDDS)
    add_test(NAME integration_online_training COMMAND ${_ot} ${_launch} $<TARGET_FILE:datri-trainer>
             ${_sc}/smoke.yaml 148)
    set_tests_properties(integration_online_training PROPERTIES LABELS integration TIMEOUT 120
                         ENVIRONMENT OPENBLAS_NUM_THREADS=1)
  endif()
  if(DATRI_WITH_FASTDDS AND EXISTS ${PROJECT_SOURCE_DIR}/trainer/policies/noisy.policy)
    # Fine-tuning the shipped policy: critic warm-up, then actor updates. DDS domain 150.
    add_test(NAME integration_finetune COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/finetune_test.sh
             ${_launch} ${_sc}/smoke_training.yaml 150)
    set_tests_properties(integration_finetune PROPERTIES LABELS integration TIMEOUT 120
                         ENVIRONMENT OPENBLAS_NUM_THREADS=1)
  endif()
  if(DATRI_WITH_FASTDDS AND EXISTS ${PROJECT_SOURCE_DIR}/trainer/policies/paper_noisy_residual.policy)
    # The same with the shipped residual policy in its world and layout. DDS domain 180.
    add_test(NAME integration_finetune_residual COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/finetune_test.sh
             ${_launch} ${_sc}/smoke_training.yaml 180
             --set system.policy=${PROJECT_SOURCE_DIR}/trainer/policies/paper_noisy_residual.policy
             --set env.world=paper --set env.observation.nearest_mate=true)
    set_tests_properties(integration_finetune_residual PROPERTIES LABELS integration TIMEOUT 120
                         ENVIRONMENT OPENBLAS_NUM_THREADS=1)
  endif()
  if(DATRI_WITH_CYCLONEDDS)
    add_test(NAME integration_online_training_cyclonedds COMMAND ${_ot} ${_launch}
             $<TARGET_FILE:datri-trainer> ${_sc}/smoke_cyclonedds.yaml 149)
    set_tests_properties(integration_online_training_cyclonedds PROPERTIES LABELS integration
                         TIMEOUT 120 ENVIRONMENT OPENBLAS_NUM_THREADS=1)
  endif()
endif()

# Lockstep equality (datri-launch --lockstep --trace == datri-eval --trace, byte for byte), for
# the scripted baseline and the shipped policy, over Fast DDS, Cyclone DDS, both mixed and the
# in-process bus (every node a thread of datri-launch). DDS domains 152-159 (and 174-177 below).
if(TARGET datri-eval)
  set(_ls ${CMAKE_CURRENT_SOURCE_DIR}/lockstep_test.sh)
  set(_eval $<TARGET_FILE:datri-eval>)
  set(_policy ${PROJECT_SOURCE_DIR}/trainer/policies/noisy.policy)
  set(_ls_cases)
  if(DATRI_WITH_FASTDDS)
    list(APPEND _ls_cases "fastdds_scripted smoke.yaml 152 scripted"
                          "fastdds_policy smoke.yaml 153 ${_policy}")
  endif()
  if(DATRI_WITH_CYCLONEDDS)
    list(APPEND _ls_cases "cyclonedds_scripted smoke_cyclonedds.yaml 154 scripted"
                          "cyclonedds_policy smoke_cyclonedds.yaml 155 ${_policy}")
  endif()
  if(DATRI_WITH_FASTDDS AND DATRI_WITH_CYCLONEDDS)
    list(APPEND _ls_cases "mixed_scripted smoke_mixed.yaml 156 scripted"
                          "mixed_policy smoke_mixed.yaml 157 ${_policy}")
  endif()
  list(APPEND _ls_cases "inproc_scripted smoke.yaml 158 scripted --dds=inproc"
                        "inproc_policy smoke.yaml 159 ${_policy} --dds=inproc")
  # Larger teams: four agents in process, eight real datri-agent processes over Fast DDS (every
  # agent's record crosses the channel to seven teammates and the estimator). DDS domains 176-177.
  list(APPEND _ls_cases "inproc_team4 smoke.yaml 176 scripted --dds=inproc --set env.num_agents=4")
  if(DATRI_WITH_FASTDDS)
    list(APPEND _ls_cases "fastdds_team8 smoke.yaml 177 scripted --set env.num_agents=8")
  endif()
  # observation.use_track: the agents observe the estimator's TargetTrack of the step before,
  # which datri-agent waits for in lockstep. The policy is one update of datri-train with that
  # layout (untrained weights still answer to every input); the easy world, whose cameras see
  # the target from the start, so that tracks exist and the block is exercised (an agent that
  # predicts its track one step too far fails the test). DDS domains 174-175.
  set(_track_fixture)
  if(TARGET datri-train)
    set(_track_policy ${CMAKE_CURRENT_BINARY_DIR}/track_policy/final.policy)
    add_test(NAME integration_track_policy
             COMMAND $<TARGET_FILE:datri-train> --config ${PROJECT_SOURCE_DIR}/trainer/configs/noisy.yaml
                     --set env.observation.use_track=true --envs 8 --steps 64 --threads 1
                     --torch-threads 1 -q --out ${CMAKE_CURRENT_BINARY_DIR}/track_policy)
    set_tests_properties(integration_track_policy PROPERTIES LABELS integration TIMEOUT 300
                         FIXTURES_SETUP track_policy ENVIRONMENT OPENBLAS_NUM_THREADS=1)
    set(_track_set "--set env.observation.use_track=true --set env.world=easy")
    list(APPEND _ls_cases "inproc_track smoke.yaml 174 ${_track_policy} --dds=inproc ${_track_set}")
    if(DATRI_WITH_FASTDDS)
      list(APPEND _ls_cases "fastdds_track smoke.yaml 175 ${_track_policy} ${_track_set}")
    endif()
  endif()
  # A residual policy (trainer.scripted_base) of three agents with the nearest-mate block: every
  # datri-agent runs the scripted controller beside the policy and adds its action to the mean, as
  # the simulator does; one update of datri-train, in the paper world. DDS domains 178-179.
  if(TARGET datri-train)
    set(_res_policy ${CMAKE_CURRENT_BINARY_DIR}/residual_policy/final.policy)
    set(_res_set "--set env.num_agents=3 --set env.observation.nearest_mate=true")
    add_test(NAME integration_residual_policy
             COMMAND $<TARGET_FILE:datri-train> --config ${PROJECT_SOURCE_DIR}/trainer/configs/noisy.yaml
                     --set env.num_agents=3 --set env.observation.nearest_mate=true
                     --set trainer.scripted_base=true --envs 8 --steps 64 --threads 1
                     --torch-threads 1 -q --out ${CMAKE_CURRENT_BINARY_DIR}/residual_policy)
    set_tests_properties(integration_residual_policy PROPERTIES LABELS integration TIMEOUT 300
                         FIXTURES_SETUP residual_policy ENVIRONMENT OPENBLAS_NUM_THREADS=1)
    list(APPEND _ls_cases "inproc_residual smoke.yaml 178 ${_res_policy} --dds=inproc ${_res_set}")
    if(DATRI_WITH_FASTDDS)
      list(APPEND _ls_cases "fastdds_residual smoke.yaml 179 ${_res_policy} ${_res_set}")
    endif()
  endif()
  foreach(_case IN LISTS _ls_cases)
    separate_arguments(_c UNIX_COMMAND "${_case}")
    set(_flags)
    list(LENGTH _c _n)
    if(_n GREATER 4)
      list(SUBLIST _c 4 -1 _flags)
    endif()
    list(GET _c 0 _name)
    list(GET _c 1 _file)
    list(GET _c 2 _domain)
    list(GET _c 3 _pol)
    add_test(NAME integration_lockstep_${_name}
             COMMAND ${_ls} ${_launch} ${_eval} ${_sc}/${_file} ${_domain} ${_pol} ${_flags})
    set_tests_properties(integration_lockstep_${_name} PROPERTIES LABELS integration TIMEOUT 120)
    if(_name MATCHES "_track$")
      set_tests_properties(integration_lockstep_${_name} PROPERTIES FIXTURES_REQUIRED track_policy)
    endif()
    if(_name MATCHES "_residual$")
      set_tests_properties(integration_lockstep_${_name} PROPERTIES FIXTURES_REQUIRED residual_policy)
    endif()
  endforeach()
endif()

# DDS Security on the whole system (security_test.sh): a secured lockstep run is the unsecured
# run (trace and metrics.json), an unsecured listener reads nothing of it, an estimator without
# the permission to publish its estimates fails by name, mixed vendors are refused. Certificates
# from deploy/security/make-certs.sh. DDS domains 210 (Fast DDS) and 211 (Cyclone DDS).
if(TARGET datri_security_peer)
  set(_sec ${CMAKE_CURRENT_SOURCE_DIR}/security_test.sh)
  set(_peer $<TARGET_FILE:datri_security_peer>)
  set(_sec_cases)
  if(DATRI_WITH_FASTDDS)
    list(APPEND _sec_cases "fastdds smoke.yaml 210")
  endif()
  if(DATRI_WITH_CYCLONEDDS)
    list(APPEND _sec_cases "cyclonedds smoke_cyclonedds.yaml 211")
  endif()
  foreach(_case IN LISTS _sec_cases)
    separate_arguments(_c UNIX_COMMAND "${_case}")
    list(GET _c 0 _name)
    list(GET _c 1 _file)
    list(GET _c 2 _domain)
    add_test(NAME integration_security_${_name}
             COMMAND ${_sec} ${_launch} ${_peer} ${_sc}/${_file} ${_sc}/smoke_mixed.yaml ${_domain})
    set_tests_properties(integration_security_${_name} PROPERTIES
                         LABELS "integration;security" TIMEOUT 180
                         ENVIRONMENT OPENBLAS_NUM_THREADS=1)
  endforeach()
endif()
