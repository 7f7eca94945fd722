# Override for `network: direct`: no channel process; agents and estimator read the raw topics
# and the container network itself carries (and, with tc netem in the containers, delays) them.
#
#   docker compose -f docker-compose.yml -f docker-compose.direct.yml up
version: "3.8"

services:
  channel:
    profiles: [emulated]   # never started in direct mode
  target:
    command: [datri-target, --config, "deploy/scenarios/${DATRI_SCENARIO:-default}.yaml",
              --set, system.output=/reports, --set, system.network=direct,
              --log-level, "${DATRI_LOG_LEVEL:-info}"]
  agent-0:
    command: [datri-agent, --id, "0", --config, "deploy/scenarios/${DATRI_SCENARIO:-default}.yaml",
              --set, system.output=/reports, --set, system.network=direct,
              --log-level, "${DATRI_LOG_LEVEL:-info}"]
  agent-1:
    command: [datri-agent, --id, "1", --config, "deploy/scenarios/${DATRI_SCENARIO:-default}.yaml",
              --set, system.output=/reports, --set, system.network=direct,
              --log-level, "${DATRI_LOG_LEVEL:-info}"]
  estimator:
    command: [datri-estimator, --config, "deploy/scenarios/${DATRI_SCENARIO:-default}.yaml",
              --set, system.output=/reports, --set, system.network=direct,
              --log-level, "${DATRI_LOG_LEVEL:-info}"]
  trainer:
    command: [datri-trainer, --config, "deploy/scenarios/${DATRI_SCENARIO:-default}.yaml",
              --set, system.output=/reports, --set, system.network=direct,
              --log-level, "${DATRI_LOG_LEVEL:-info}"]
