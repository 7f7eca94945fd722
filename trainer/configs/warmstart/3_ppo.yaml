# Shipped policy, stage 3 of 3: MAPPO with the perception-consistent (noisy) reward from the
# stage-2 actor and critic, learning rate 1e-4, no entropy bonus, 420 s; snapshots every 5
# updates, the shipped one chosen by trainer/tools/select_snapshot.sh (validation seed 1000).
#   datri-train --config trainer/configs/warmstart/3_ppo.yaml --out runs/ws3 --resume runs/ws2/checkpoint.pt \
#               --threads 2 --torch-threads 1 --wall 420 --snapshot-every 5
#   trainer/tools/select_snapshot.sh runs/ws3 --min-valid 89.5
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
  actor_lr: 1.0e-4
  critic_lr: 5.0e-4
  entropy_coef: 0.0
  init_log_std: -1.0
  imitation_updates: 400
  imitation_epochs: 4
  num_threads: 1
run:
  envs: 256
  steps: 0
  checkpoint_every: 10
