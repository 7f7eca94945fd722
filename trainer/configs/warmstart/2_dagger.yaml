# Shipped policy, stage 2 of 3: 200 more imitation updates on the actor's own states only
# (imitation_expert_mix 0: pure DAgger), continuing stage 1.
#   datri-train --config trainer/configs/warmstart/2_dagger.yaml --out runs/ws2 --resume runs/ws1/checkpoint.pt \
#               --threads 2 --torch-threads 1 --snapshot-every 25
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
  imitation_updates: 400
  imitation_epochs: 4
  imitation_expert_mix: 0.0
  num_threads: 1
run:
  envs: 256
  steps: 25600
  checkpoint_every: 10
