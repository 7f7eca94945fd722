# datri-trainer's settings for fine-tuning a trained policy online (system.trainer_config of the
# scenarios that start from trainer/policies/noisy.policy). As the warm-start's PPO stage: a small
# actor learning rate and no entropy bonus, since each update sees one episode of two agents
# (about 300 steps) instead of a 16k-step rollout; one minibatch per epoch for the same reason.
# The network shape comes from the policy file. datri-trainer adds 2 critic-only updates when it
# starts from a trained policy (--critic-warmup).
trainer:
  num_epochs: 2
  num_minibatches: 1
  actor_lr: 1.0e-4
  critic_lr: 5.0e-4
  entropy_coef: 0.0
  num_threads: 1
