# The main scenario (what deploy/run.sh runs): 2 agents, emulated channel at the project defaults
# (inter-agent interval U[33, 100] ms, lognormal latency mean 100 ms std 30 ms, drop 0.1), the
# default `paper` world at full curriculum level. The agents act with the shipped policy
# trainer/policies/paper_noisy_residual.policy (trained in this world: a correction to the
# scripted controller, which each agent runs beside it; its layout has the nearest-mate block),
# which datri-trainer fine-tunes online: it updates the policy after every episode and pushes the
# weights, which the agents apply at their next episode start. Paths are relative to this file.
env:
  num_agents: 2
  episode_s: 20.0
  observation:
    nearest_mate: true
system:
  network: emulated
  dds: fastdds
  domain_id: 17
  policy: ../../trainer/policies/paper_noisy_residual.policy
  episodes: 3
  time_scale: 1.5
  online_training: true
  trainer_config: ../../trainer/configs/online_finetune.yaml
  output: datri-out/default
  estimator_id: 100
  deterministic: true
  seed: 1
  curriculum_level: 1.0
