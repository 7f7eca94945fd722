// MAPPO training configuration: every knob of the learner, with defaults, units and ranges.
// Loaded from YAML (LoadTrainConfig, unknown keys rejected, validated) and checked by Validate.
#pragma once

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <string>
#include <string_view>

#include "agents/core/base/config_fields.h"

namespace datri::trainer {

struct TrainConfig {
  // --- run ---
  std::uint64_t seed = 1;        // seeds network init, sampling, minibatch order and the envs
  int num_threads = 2;           // torch intra-op threads [1, 256]; also set OPENBLAS_NUM_THREADS=1
  std::string device = "cpu";    // "cpu" | "cuda" (cuda requires a CUDA build and a GPU)
  // Optimise the critic on a second thread while the actor's BPTT runs on this one. The two
  // share no parameters and see the same minibatches, so the result is identical to the
  // sequential order; it takes one more core (each thread uses num_threads torch threads).
  bool concurrent_critic = true;

  // --- networks ---
  std::string architecture = "gru";  // actor: "gru" (MLP encoder + GRU) | "mlp" (stacked obs)
  std::string activation = "tanh";   // hidden activation: "tanh" | "relu"
  int encoder_width = 64;        // gru actor: width of each encoder layer [1, 4096]
  int encoder_layers = 2;        // gru actor: number of encoder layers [1, 8]
  int gru_hidden = 64;           // gru actor: GRU hidden units [1, 4096]
  int mlp_width = 256;           // mlp actor: width of each hidden layer [1, 4096]
  int mlp_layers = 3;            // mlp actor: number of hidden layers [1, 8]
  int critic_width = 128;        // critic MLP width [1, 4096]
  int critic_layers = 2;         // critic MLP hidden layers [1, 8]
  double init_log_std = -0.5;    // initial log standard deviation of the action noise [-5, 2]
  // Upper bound of the log standard deviation, kept by projection (after every actor step and
  // whenever weights are loaded). Actions are clipped to [-1, 1], so a wider Gaussian costs the
  // surrogate almost nothing while the entropy bonus keeps rewarding it: unbounded, the noise
  // grows until the rollouts are bang-bang and no longer resemble the mean action that is
  // evaluated and deployed. The default, 5 (std 148), leaves it unbounded in practice. [-5, 5]
  double max_log_std = 5.0;
  bool orthogonal_init = true;   // orthogonal weights, zero biases (else torch defaults)

  // --- rollout ---
  int rollout_length = 64;       // steps per env per update [1, 100000]
  int sequence_length = 32;      // BPTT chunk length in steps; must divide rollout_length

  // --- PPO ---
  int num_epochs = 5;            // optimisation passes over each rollout [1, 1000]
  int num_minibatches = 2;       // minibatches per epoch (of chunks) [1, number of chunks]
  double actor_lr = 5e-4;        // Adam learning rate of the actor (0, 1]
  double critic_lr = 5e-4;       // Adam learning rate of the critic (0, 1]
  double adam_eps = 1e-5;        // Adam epsilon (0, 1]
  bool lr_decay = false;         // linear decay of both learning rates to 0 over total_updates
  int total_updates = 1000;      // updates the decay schedule spans [1, 1e9]
  double gamma = 0.99;           // discount [0, 1]
  double gae_lambda = 0.95;      // GAE lambda [0, 1]
  double clip_ratio = 0.2;       // PPO ratio clip epsilon (0, 1]
  bool clip_value_loss = true;   // clip the (normalised) value change to +-value_clip
  double value_clip = 0.2;       // value clip range, normalised units (0, 100]
  double entropy_coef = 0.01;    // entropy bonus weight [0, 10]
  double value_coef = 1.0;       // value loss weight (critic has its own optimiser) (0, 100]
  double max_grad_norm = 10.0;   // gradient-norm clip per network (0, 1e6]
  bool normalize_advantages = true;  // per-minibatch advantage standardisation

  // --- imitation warm start (DAgger from the env's expert, VecEnv::ExpertActions) ---
  // The first imitation_updates updates regress the actor's mean onto the expert's actions
  // (masked MSE through the same chunked BPTT) instead of the PPO surrogate; the critic learns
  // the returns of the executed actions as usual, so PPO starts with a fitted value function.
  // In update u the executed action of each agent-step is the expert's with probability
  // imitation_expert_mix * (1 - u / imitation_updates), else the actor's mean (DAgger).
  int imitation_updates = 0;        // [0, 1e9]; 0 = plain MAPPO from scratch (the paper)
  int imitation_epochs = 4;         // passes per imitation update [1, 1000]
  double imitation_expert_mix = 1.0;  // initial expert probability [0, 1]
  // After the warm start, expert_coef > 0 keeps an expert term in PPO's actor loss: the same
  // masked squared error of the actor's mean to the expert's action, labelled on the states the
  // actor's own rollouts visit, weighted by expert_coef (not in the paper; 0 = plain PPO). It
  // pulls the policy toward behaviour the reward alone does not teach at these budgets (the
  // scripted expert never loses the target), the PPO surrogate pulls it toward the reward.
  double expert_coef = 0.0;         // [0, 1e6]

  // --- residual policy (not in the paper) ---
  // scripted_base: the actor's Gaussian mean is added to the scripted controller's action
  // (VecEnv::ExpertActions; agents/core/scripted_policy.h), so the actor learns a correction to
  // it (residual policy learning: Silver et al. 2018, arXiv:1812.06298; Johannink et al., ICRA
  // 2019). With the head's small initial weights the untrained policy's mean action is the
  // controller's: PPO starts from its behaviour instead of having to find a target that starts
  // out of view by chance. The policy file records it (action_base "scripted") and every runtime
  // that runs the policy adds the same controller's action. Imitation then regresses the
  // correction toward zero, where it starts anyway.
  bool scripted_base = false;

  // --- critic warm-up ---
  // The first critic_warmup_updates updates of a trainer process optimise only the critic (the
  // actor and its version's behaviour stay as they are). For starting from a policy trained
  // elsewhere, whose critic and return statistics are not carried over: PPO's first actor steps
  // then use advantages of a fitted value function instead of a fresh one's.
  int critic_warmup_updates = 0;    // [0, 1e9]

  // --- normalisation ---
  bool value_normalization = true;  // running mean/std of returns; critic predicts normalised
  bool normalize_observations = true;  // running mean/std of actor observations
  bool normalize_states = true;     // running mean/std of critic states
  double obs_clip = 10.0;           // clip of normalised observations/states (0, 1e6]

  bool operator==(const TrainConfig&) const = default;
};

// Field visitor (agents/core/base/config_fields.h).
template <ConfigOf<TrainConfig> C, class V>
void VisitFields(C& c, V& v) {
  v("seed", c.seed);
  v("num_threads", c.num_threads, Range(1, 256));
  v("device", c.device, OneOf{"cpu", "cuda"});
  v("concurrent_critic", c.concurrent_critic);
  v("architecture", c.architecture, OneOf{"gru", "mlp"});
  v("activation", c.activation, OneOf{"tanh", "relu"});
  v("encoder_width", c.encoder_width, Range(1, 4096));
  v("encoder_layers", c.encoder_layers, Range(1, 8));
  v("gru_hidden", c.gru_hidden, Range(1, 4096));
  v("mlp_width", c.mlp_width, Range(1, 4096));
  v("mlp_layers", c.mlp_layers, Range(1, 8));
  v("critic_width", c.critic_width, Range(1, 4096));
  v("critic_layers", c.critic_layers, Range(1, 8));
  v("init_log_std", c.init_log_std, Range(-5.0, 2.0), [&c](std::string_view field, double s) {
    if (s > c.max_log_std)
      throw ConfigError(field, "value " + std::to_string(s) + " exceeds max_log_std " +
                                   std::to_string(c.max_log_std));
  });
  v("max_log_std", c.max_log_std, Range(-5.0, 5.0));
  v("orthogonal_init", c.orthogonal_init);
  v("rollout_length", c.rollout_length, Range(1, 100000));
  v("sequence_length", c.sequence_length, Range(1, c.rollout_length),
    [&c](std::string_view field, int n) {
      if (c.rollout_length % n != 0)
        throw ConfigError(field, "value " + std::to_string(n) + " must divide rollout_length " +
                                     std::to_string(c.rollout_length));
    });
  v("num_epochs", c.num_epochs, Range(1, 1000));
  v("num_minibatches", c.num_minibatches, Range(1, 1e9));
  v("actor_lr", c.actor_lr, Above(0.0, 1.0));
  v("critic_lr", c.critic_lr, Above(0.0, 1.0));
  v("adam_eps", c.adam_eps, Above(0.0, 1.0));
  v("lr_decay", c.lr_decay);
  v("total_updates", c.total_updates, Range(1, 1e9));
  v("gamma", c.gamma, Range(0.0, 1.0));
  v("gae_lambda", c.gae_lambda, Range(0.0, 1.0));
  v("clip_ratio", c.clip_ratio, Above(0.0, 1.0));
  v("clip_value_loss", c.clip_value_loss);
  v("value_clip", c.value_clip, Above(0.0, 100.0));
  v("entropy_coef", c.entropy_coef, Range(0.0, 10.0));
  v("value_coef", c.value_coef, Above(0.0, 100.0));
  v("max_grad_norm", c.max_grad_norm, Above(0.0, 1e6));
  v("normalize_advantages", c.normalize_advantages);
  v("imitation_updates", c.imitation_updates, Range(0, 1e9));
  v("imitation_epochs", c.imitation_epochs, Range(1, 1000));
  v("imitation_expert_mix", c.imitation_expert_mix, Range(0.0, 1.0));
  v("expert_coef", c.expert_coef, Range(0.0, 1e6));
  v("scripted_base", c.scripted_base);
  v("critic_warmup_updates", c.critic_warmup_updates, Range(0, 1e9));
  v("value_normalization", c.value_normalization);
  v("normalize_observations", c.normalize_observations);
  v("normalize_states", c.normalize_states);
  v("obs_clip", c.obs_clip, Above(0.0, 1e6));
}

// Throws datri::ConfigError naming the field (path prefix + field name) on an invalid value.
void Validate(const TrainConfig& config, std::string_view path = "trainer");

// Reads a TrainConfig from a YAML mapping; missing keys keep defaults, unknown keys are rejected,
// the result is validated.
TrainConfig LoadTrainConfig(const YAML::Node& node, std::string_view path = "trainer");

// Canonical YAML text of a config (every field, datri::ToYaml) and its 64-bit FNV-1a hash as 16
// hex digits.
std::string TrainConfigToYaml(const TrainConfig& config);
std::string TrainConfigHash(const TrainConfig& config);

}  // namespace datri::trainer
