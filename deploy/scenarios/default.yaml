# The main scenario (what deploy/run.sh runs): 2 agents, emulated channel at the project defaults
# (inter-agent interval U[33, 100] ms, lognormal latency mean 100 ms std 30 ms, drop 0.1), the
# default `paper` world at full curriculum level. The agents act with the shipped policy
# trainer/policies/paper_noisy.policy (trained in this world), which datri-trainer fine-tunes
# online: it updates the policy after every episode and pushes the weights, which the agents apply
# at their next episode start. Paths are relative to this file.
env:
  num_agents: 2
  episode_s: 20.0
system:
  network: emulated
  dds: fastdds
  domain_id: 17
  policy: ../../trainer/policies/paper_noisy.policy
  episodes: 3
  time_scale: 1.5
  online_training: true
  trainer_config: ../../trainer/configs/online_finetune.yaml
  output: datri-out/default
  estimator_id: 100
  deterministic: true
  seed: 1
  curriculum_level: 1.0
