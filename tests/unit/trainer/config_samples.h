// Learner and run configurations with every field set to a valid value other than its default,
// for the writer -> reader round trips of the trainer's configuration tests.
#pragma once

#include "trainer/core/config.h"

namespace datri::trainer::samples {

inline TrainConfig NonDefaultTrainConfig() {
  TrainConfig c;
  c.seed = 123456789012345ull;
  c.num_threads = 3;
  c.device = "cuda";
  c.concurrent_critic = false;
  c.architecture = "mlp";
  c.activation = "relu";
  c.encoder_width = 96;
  c.encoder_layers = 3;
  c.gru_hidden = 48;
  c.mlp_width = 128;
  c.mlp_layers = 2;
  c.critic_width = 256;
  c.critic_layers = 3;
  c.init_log_std = -1.0;
  c.max_log_std = 0.5;
  c.orthogonal_init = false;
  c.rollout_length = 48;
  c.sequence_length = 16;
  c.num_epochs = 4;
  c.num_minibatches = 3;
  c.actor_lr = 3.3e-4;
  c.critic_lr = 7e-4;
  c.adam_eps = 1e-6;
  c.lr_decay = true;
  c.total_updates = 500;
  c.gamma = 0.995;
  c.gae_lambda = 0.9;
  c.clip_ratio = 0.15;
  c.clip_value_loss = false;
  c.value_clip = 0.3;
  c.entropy_coef = 0.005;
  c.value_coef = 0.5;
  c.max_grad_norm = 5.0;
  c.normalize_advantages = false;
  c.imitation_updates = 20;
  c.imitation_epochs = 3;
  c.imitation_expert_mix = 0.8;
  c.expert_coef = 0.1;
  c.scripted_base = true;
  c.critic_warmup_updates = 5;
  c.value_normalization = false;
  c.normalize_observations = false;
  c.normalize_states = false;
  c.obs_clip = 5.0;
  return c;
}

}  // namespace datri::trainer::samples
