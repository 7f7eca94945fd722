# The main scenario: 2 agents, emulated channel at the project defaults (inter-agent interval
# U[33, 100] ms, lognormal latency mean 100 ms std 30 ms, drop 0.1), full curriculum level, online
# training on (datri-trainer updates the policy after every episode and pushes the weights).
env:
  num_agents: 2
  episode_s: 20.0
system:
  network: emulated
  dds: fastdds
  domain_id: 17
  policy: scripted
  episodes: 3
  time_scale: 1.5
  online_training: true
  output: datri-out/default
  estimator_id: 100
  deterministic: true
  seed: 1
  curriculum_level: 1.0
