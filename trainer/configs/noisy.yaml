# Condition 1 of the paper (Table II): perception-consistent reward (computed on the noisy,
# delayed path), AoI in the observation, GRU actor, multi-source triangulation covariance.
# The other four conditions differ from this file in one setting each.
env:
  reward:
    path: perception
  observation:
    use_aoi: true
    stack_k: 1
  estimator:
    covariance_model: multi_source
  # The paper's 200k-step, three-phase curriculum (curriculum.h), compressed for short budgets:
  # step_scale 0.02 ends the last ramp at 4000 global steps. datri-train --curriculum-fit F
  # overrides step_scale so that the last ramp ends at F x the --steps budget.
  curriculum:
    step_scale: 0.02
trainer:
  architecture: gru
  encoder_width: 64
  encoder_layers: 2
  gru_hidden: 64
  sequence_length: 32
  rollout_length: 64
  num_epochs: 2
  num_minibatches: 2
  actor_lr: 5.0e-4
  critic_lr: 5.0e-4
  entropy_coef: 0.005
  num_threads: 1             # torch threads; on a shared 2-core machine 2 threads stall (6x slower)
run:
  envs: 256
  steps: 5000
  checkpoint_every: 10
