# The distributed system in containers: one service per process, one bridge network, DDS over
# UDP with multicast discovery (each container binds DDS to its own bridge address).
#
#   cd deploy/docker && docker compose up --build          (or docker-compose up --build)
#   DATRI_SCENARIO=smoke docker compose up --build --abort-on-container-exit
#   docker compose --profile training up --build           (adds datri-trainer; torch image)
#   docker compose -f docker-compose.yml -f docker-compose.direct.yml up   (network: direct)
#
# Variables (environment or a .env file next to this file):
#   DATRI_SCENARIO      scenario name in DATRI_SCENARIO_DIR, without .yaml (default: default);
#                       it must have env.num_agents: 2 (one service per agent below)
#   DATRI_SCENARIO_DIR  host folder of scenario files (default: ../scenarios), mounted read-only
#   DATRI_POLICY_DIR    host folder of policy files (default: ../../trainer/policies)
#   DATRI_REPORTS       host folder receiving metrics and reports (default: ./reports)
#   DATRI_IMAGE         image of every service but the trainer (default datri:latest; Dockerfile
#                       target `runtime`, no libtorch)
#   DATRI_TORCH_IMAGE   image of the trainer (default datri-torch:latest; target `runtime-torch`)
#   DATRI_BASE_IMAGE, DATRI_JOBS: build arguments (see Dockerfile)
#   DATRI_DDS_<SERVICE> DDS vendor of one service (fastdds|cyclonedds), e.g. DATRI_DDS_AGENT_1;
#                       unset: the scenario's system.dds / system.dds_override decide
#   DATRI_UID, DATRI_GID  user the processes run as (default 0:0), so reports can be yours
#   DATRI_LOG_LEVEL     trace|debug|info|warn|error (default info)
#   CYCLONEDDS_URI      Cyclone DDS configuration (default: multicast for discovery only, data by
#                       unicast; Fast DDS 2.9 asserts when sent Cyclone's multicast data locators)
#   DATRI_DDS_INTERFACE auto (default: the container's own address, multicast discovery on it),
#                       "" (vendor default interfaces; single-vendor scenarios only), or an address
version: "3.8"

x-build-args: &build-args
  BASE_IMAGE: ${DATRI_BASE_IMAGE:-debian:bookworm}
  DATRI_JOBS: ${DATRI_JOBS:-}

# Every service but the trainer names the same image and the same build (so `up --build` works
# with compose v1 and v2 alike; the build runs once, then comes from the cache). Only the
# trainer needs libtorch: it alone uses the torch image, built when its profile is on.
x-datri: &datri
  image: ${DATRI_IMAGE:-datri:latest}
  build:
    context: ../..
    dockerfile: deploy/docker/Dockerfile
    target: runtime
    args: *build-args
  user: "${DATRI_UID:-0}:${DATRI_GID:-0}"
  networks: [datri]
  volumes:
    - ${DATRI_SCENARIO_DIR:-../scenarios}:/opt/datri/share/deploy/scenarios:ro
    - ${DATRI_POLICY_DIR:-../../trainer/policies}:/opt/datri/share/trainer/policies:ro
    - ${DATRI_REPORTS:-./reports}:/reports
  # DATRI_DDS_INTERFACE=auto: the container's own address (multicast discovery on it); "" lets
  # each vendor pick interfaces itself, which crashes Fast DDS 2.9 (statistics assertion in
  # OutputTrafficManager) as soon as a Cyclone DDS participant is on the network.
  entrypoint: [sh, -c, 'if [ "$${DATRI_DDS_INTERFACE-}" = auto ]; then DATRI_DDS_INTERFACE=$$(hostname -i | cut -d" " -f1); fi; export DATRI_DDS_INTERFACE; exec "$$@"', --]
  restart: "no"
  stop_grace_period: 10s

services:
  target:
    <<: *datri
    hostname: target
    environment:
      DATRI_DDS: ${DATRI_DDS_TARGET:-}
      DATRI_DDS_INTERFACE: ${DATRI_DDS_INTERFACE-auto}
      CYCLONEDDS_URI: ${CYCLONEDDS_URI-<CycloneDDS><Domain Id="any"><General><AllowMulticast>spdp</AllowMulticast></General></Domain></CycloneDDS>}
    command: [datri-target, --config, "deploy/scenarios/${DATRI_SCENARIO:-default}.yaml",
              --set, system.output=/reports, --log-level, "${DATRI_LOG_LEVEL:-info}"]

  channel:
    <<: *datri
    hostname: channel
    environment:
      DATRI_DDS: ${DATRI_DDS_CHANNEL:-}
      DATRI_DDS_INTERFACE: ${DATRI_DDS_INTERFACE-auto}
      CYCLONEDDS_URI: ${CYCLONEDDS_URI-<CycloneDDS><Domain Id="any"><General><AllowMulticast>spdp</AllowMulticast></General></Domain></CycloneDDS>}
    command: [datri-channel, --config, "deploy/scenarios/${DATRI_SCENARIO:-default}.yaml",
              --set, system.output=/reports, --log-level, "${DATRI_LOG_LEVEL:-info}"]

  agent-0:
    <<: *datri
    hostname: agent-0
    environment:
      DATRI_DDS: ${DATRI_DDS_AGENT_0:-}
      DATRI_DDS_INTERFACE: ${DATRI_DDS_INTERFACE-auto}
      CYCLONEDDS_URI: ${CYCLONEDDS_URI-<CycloneDDS><Domain Id="any"><General><AllowMulticast>spdp</AllowMulticast></General></Domain></CycloneDDS>}
    command: [datri-agent, --id, "0", --config, "deploy/scenarios/${DATRI_SCENARIO:-default}.yaml",
              --set, system.output=/reports, --log-level, "${DATRI_LOG_LEVEL:-info}"]

  agent-1:
    <<: *datri
    hostname: agent-1
    environment:
      DATRI_DDS: ${DATRI_DDS_AGENT_1:-}
      DATRI_DDS_INTERFACE: ${DATRI_DDS_INTERFACE-auto}
      CYCLONEDDS_URI: ${CYCLONEDDS_URI-<CycloneDDS><Domain Id="any"><General><AllowMulticast>spdp</AllowMulticast></General></Domain></CycloneDDS>}
    command: [datri-agent, --id, "1", --config, "deploy/scenarios/${DATRI_SCENARIO:-default}.yaml",
              --set, system.output=/reports, --log-level, "${DATRI_LOG_LEVEL:-info}"]

  estimator:
    <<: *datri
    hostname: estimator
    environment:
      DATRI_DDS: ${DATRI_DDS_ESTIMATOR:-}
      DATRI_DDS_INTERFACE: ${DATRI_DDS_INTERFACE-auto}
      CYCLONEDDS_URI: ${CYCLONEDDS_URI-<CycloneDDS><Domain Id="any"><General><AllowMulticast>spdp</AllowMulticast></General></Domain></CycloneDDS>}
    command: [datri-estimator, --config, "deploy/scenarios/${DATRI_SCENARIO:-default}.yaml",
              --set, system.output=/reports, --log-level, "${DATRI_LOG_LEVEL:-info}"]

  # Online training only (system.online_training: true).
  trainer:
    <<: *datri
    image: ${DATRI_TORCH_IMAGE:-datri-torch:latest}
    build:
      context: ../..
      dockerfile: deploy/docker/Dockerfile
      target: runtime-torch
      args: *build-args
    profiles: [training]
    hostname: trainer
    environment:
      DATRI_DDS: ${DATRI_DDS_TRAINER:-}
      DATRI_DDS_INTERFACE: ${DATRI_DDS_INTERFACE-auto}
      CYCLONEDDS_URI: ${CYCLONEDDS_URI-<CycloneDDS><Domain Id="any"><General><AllowMulticast>spdp</AllowMulticast></General></Domain></CycloneDDS>}
      OPENBLAS_NUM_THREADS: "1"
    command: [datri-trainer, --config, "deploy/scenarios/${DATRI_SCENARIO:-default}.yaml",
              --set, system.output=/reports, --log-level, "${DATRI_LOG_LEVEL:-info}"]

networks:
  # A plain user-defined bridge: containers reach each other by UDP unicast and multicast
  # (DDS discovery). Not `internal: true`, which would drop the multicast discovery traffic.
  datri:
    driver: bridge
