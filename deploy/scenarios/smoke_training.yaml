# The smoke scenario with online training: the agents start from the shipped noisy-reward policy,
# datri-trainer updates it after every episode and pushes the weights (PolicyWeights), the agents
# apply each new version at their next episode start. For the containers' training profile
# (deploy/docker/e2e.sh --training) and quick checks of the online loop. Paths are relative to
# this file.
env:
  # The plumbing tests' world: every camera sees the target from the start (agents/world/worlds).
  world: easy
  num_agents: 2
  episode_s: 5.0
system:
  network: emulated
  dds: fastdds
  domain_id: 43
  policy: ../../trainer/policies/noisy.policy
  online_training: true
  trainer_config: ../../trainer/configs/online_finetune.yaml
  episodes: 3
  time_scale: 2.0
  output: datri-out/smoke_training
  seed: 7
  settle_s: 10
