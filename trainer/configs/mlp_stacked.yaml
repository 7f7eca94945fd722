# Condition 5 of the paper (Table II): MLP with stacked observations: like noisy.yaml but
# the GRU actor is replaced by a 3 x 256 MLP over K = 4 frames 10 steps apart (~1.2 s).
# Differs from noisy.yaml in the actor and the observation stacking.
env:
  reward:
    path: perception
  observation:
    use_aoi: true
    stack_k: 4
    stack_skip: 10
  estimator:
    covariance_model: multi_source
  # The paper's 200k-step, three-phase curriculum (curriculum.h), compressed for short budgets:
  # step_scale 0.02 ends the last ramp at 4000 global steps. datri-train --curriculum-fit F
  # overrides step_scale so that the last ramp ends at F x the --steps budget.
  curriculum:
    step_scale: 0.02
trainer:
  architecture: mlp
  mlp_width: 256
  mlp_layers: 3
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
