# The noisy condition (noisy.yaml) as a residual policy: the GRU actor's mean is added to the
# scripted controller's action (trainer.scripted_base; not in the paper), and the observation
# carries the nearest teammate (observation.nearest_mate), which matters from three agents on.
# The recipe of trainer/README.md ("A residual policy"): full difficulty from the first update,
# 20 critic-only updates (the actor starts as the controller, the critic from nothing), then PPO
# with a small fixed action noise (std 0.1: the controller's gains leave little room; a wider or
# growing noise, with the entropy bonus, drifted the mean away from it) and a low learning rate.
# For C = 3 or 4: --set env.num_agents=3. trainer/policies/paper_noisy_residual.policy was trained
# with --set trainer.expert_coef=0.1 (an expert term toward the controller's action) --seed 2.
env:
  reward:
    path: perception
  observation:
    use_aoi: true
    stack_k: 1
    nearest_mate: true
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
  actor_lr: 1.5e-4
  critic_lr: 5.0e-4
  entropy_coef: 0.0
  init_log_std: -2.3
  max_log_std: -2.3
  scripted_base: true
  critic_warmup_updates: 20
  concurrent_critic: false
  num_threads: 1
run:
  envs: 256
  steps: 40000
  checkpoint_every: 10
