# Condition `noisy` with a wide initial pointing error: at full curriculum each camera starts up to
# 90 deg (azimuth; 45 deg in elevation) off the target instead of 25 deg, so the target is often
# out of view at the start and a policy must search for it, as the paper's convergence times
# (52-89 steps) imply. Everything else as in trainer/configs/noisy.yaml.
#   trainer/tools/train_all.sh --configs trainer/configs/wide_spawn --steps 60000 --envs 256 \
#     --episodes 1000 --threads 2 --out runs/table2-wide
env:
  spawn:
    max_pointing_error_deg: 90.0   # the camera may start up to 90 deg off the target (default 25)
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
