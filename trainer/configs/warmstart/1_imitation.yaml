# Shipped policy, stage 1 of 3: 200 DAgger updates from the scripted expert, expert probability
# 1 -> 0 over the stage, at full difficulty (curriculum pinned at 1: the expert needs none).
#   datri-train --config trainer/configs/warmstart/1_imitation.yaml --out runs/ws1 --threads 2 --torch-threads 1
env:
  reward:
    path: perception
  observation:
    use_aoi: true
    stack_k: 1
  estimator:
    covariance_model: multi_source
  curriculum:
    pinned_level: 1.0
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
  entropy_coef: 0.0
  init_log_std: -1.0
  imitation_updates: 200
  imitation_epochs: 4
  num_threads: 1
run:
  envs: 256
  steps: 12800
  checkpoint_every: 10
