// Recurrent MAPPO (CTDE, parameter sharing) on a VecEnv. One actor is shared by every agent:
// a dense encoder, a GRU (architecture "gru") or a plain MLP ("mlp", for stacked observations),
// and a Gaussian head with state-independent log-std whose draws are clipped to [-1, 1]
// (actions stored as executed, log-probabilities as agents/core/policy.h defines them). A centralized MLP critic reads each
// agent's global state; returns are value-normalised (running mean/std). PPO with clipped ratio,
// GAE that bootstraps truncations but not terminations, chunked BPTT over sequence_length steps
// from stored hidden states (zeroed at episode starts), entropy bonus, optionally clipped value
// loss, per-network gradient-norm clipping, Adam and optional linear learning-rate decay.
//
// Threads: the trainer calls SetUpTorchRuntime(config.num_threads) (torch_runtime.h); set the
// environment variable OPENBLAS_NUM_THREADS=1 so OpenBLAS does not start its own pool on top.
// Torch stays out of this header (pimpl). The parts, one file each: torch_runtime, networks,
// learner (what the parts share), rollout (+ rollout_buffer), sequence_batching, ppo_loss,
// ppo_update, online_update, checkpoint, policy_io.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "agents/core/policy_file.h"
#include "trainer/core/config.h"
#include "trainer/core/env_interface.h"

namespace datri::trainer {

// One agent's consecutive transitions of one episode, collected outside the trainer (deployed
// agents over DDS). T = obs.size() / obs_dim steps; step t holds o_t, a_t, log pi_old(a_t|o_t)
// from the behaviour policy, r_{t+1} and the critic state s_t.
struct AgentSequence {
  std::vector<float> obs;           // [T*O] raw observations (the actor normalises inside)
  std::vector<float> actions;       // [T*7] the actions as executed, in [-1, 1]
  // [T*7] a residual policy's (TrainConfig::scripted_base) base actions, which the behaviour
  // policy's mean was added to; empty for the paper's actor.
  std::vector<float> bases;
  std::vector<float> log_probs;     // [T]   behaviour log-probability of each action [nats]
                                    //       (agents::ClippedGaussianLogProb, policy.h)
  std::vector<float> rewards;       // [T]
  std::vector<float> states;        // [T*S] raw critic states s_t
  bool terminated = false;          // the last step reached a terminal state: no bootstrap
  bool truncated = false;           // the episode was cut after the last step: bootstrap
  // Raw critic state after the last step (s_T), used to bootstrap a truncation or a sequence
  // that simply stops (neither flag); empty: V(s_{T-1}) of the last state is used instead.
  std::vector<float> final_state;
  // True when step 0 is the episode's first step: the actor's hidden state starts at zero
  // there exactly as the deployed policy's did. False: the hidden state still starts at zero
  // (an approximation) and the sequence is left out of the log-probability self-check.
  bool starts_episode = true;
};

// Per-step quantities of an update's batch before optimisation (for tests and diagnostics),
// one entry per sequence (UpdateFromSequences) or per agent row (RunUpdate), in return units.
struct SequenceTargets {
  std::vector<float> values;      // [T] V(s_t)
  std::vector<float> advantages;  // [T] GAE
  std::vector<float> returns;     // [T] advantages + values
  std::vector<float> log_probs;   // [T] log pi(a_t|o_t) of the trainer's actor before updating
  float bootstrap_value = 0.0f;   // V(final state) used after the last step (0 if terminated)
};

struct UpdateStats {
  std::int64_t update = 0;        // updates done, including this one
  std::int64_t global_step = 0;   // env steps so far (vector steps x num_envs)
  bool critic_only = false;       // a critic warm-up update (the actor did not change)
  bool imitation = false;         // an imitation warm-start update (policy_loss = the actor's
                                  // squared error to the expert's actions; no KL, no clipping)
  double mean_reward = 0.0;       // mean per-agent reward over the rollout
  int episodes = 0;               // episodes that ended during the rollout
  double episode_return = 0.0;    // mean return of those episodes (0 when none ended)
  double episode_length = 0.0;    // mean length of those episodes, steps
  double valid_triangulation_rate = 0.0;  // mean of their rates
  double policy_loss = 0.0;       // means over all minibatches of all epochs
  double value_loss = 0.0;        // normalised-value units
  double entropy = 0.0;           // per agent-step, nats
  double approx_kl = 0.0;         // E[(r - 1) - log r]
  double clip_fraction = 0.0;     // fraction of samples with |r - 1| > clip_ratio
  double expert_loss = 0.0;       // expert term (expert_coef > 0): the actor's squared error
                                  // to the expert's actions, before the weight; else 0
  double actor_lr = 0.0;          // learning rate used in this update
  // max |logp_train - logp_rollout| in the first minibatch, before any gradient step: 0 up to
  // rounding when the chunked BPTT (stored hidden states, resets) reproduces the rollout.
  double initial_max_abs_log_ratio = 0.0;
  // UpdateFromSequences: max |logp_trainer - logp_behaviour| over every step of the sequences
  // that start at their episode start, hidden states recomputed from zero (0 up to float
  // rounding when the behaviour policy had the trainer's current weights).
  double sequence_max_abs_log_ratio = 0.0;
  double fps = 0.0;               // env steps per second (rollout + optimisation)
  double seconds = 0.0;           // wall time of the update
  double rollout_seconds = 0.0;   // of which collecting the rollout (env + actor + critic)
  double critic_seconds = 0.0;    // the critic's optimisation steps (on their own thread with
                                  // concurrent_critic, overlapping the actor's)
  double actor_seconds = 0.0;     // the actor's BPTT, loss and Adam steps (with imitation: its
                                  // regression steps)
};

class Trainer {
 public:
  // Validates the config (ConfigError naming the field); seeds everything from config.seed and
  // resets the envs with it. The env must outlive the trainer.
  Trainer(const TrainConfig& config, VecEnv& env);
  // A trainer without an env, fed by UpdateFromSequences (online training over DDS); spec gives
  // obs_dim, state_dim, num_agents (num_envs is only checked against checkpoints). RunUpdate
  // throws std::logic_error on such a trainer.
  Trainer(const TrainConfig& config, const EnvSpec& spec);
  ~Trainer();
  Trainer(const Trainer&) = delete;
  Trainer& operator=(const Trainer&) = delete;

  // Collects rollout_length steps from every env, computes GAE and optimises. targets (for
  // tests and diagnostics): one entry per agent row b = env * num_agents + agent, the rollout's
  // T steps of that row with their behaviour log-probabilities; bootstrap_value = V(s_T).
  UpdateStats RunUpdate(std::vector<SequenceTargets>* targets = nullptr);

  // One PPO update from externally collected sequences (every sequence non-empty, sizes as in
  // AgentSequence, else std::invalid_argument). Hidden states are recomputed by running the
  // actor over each sequence from zero; values from the critic; GAE per sequence (terminated:
  // no bootstrap, truncated or open end: bootstrap from V(final_state)); then the same epochs,
  // minibatches and chunked BPTT (sequence_length steps, padded chunks masked) as RunUpdate.
  // Observation normalisation is frozen here (deployed agents keep the statistics of their
  // policy file; PolicyWeights carries the weights only); critic states and returns update
  // their running statistics. global_step grows by the steps / num_agents.
  UpdateStats UpdateFromSequences(const std::vector<AgentSequence>& sequences,
                                  std::vector<SequenceTargets>* targets = nullptr);

  // Loads the actor (weights, log-std, observation normalisation) from a policy file whose
  // shapes match this trainer's (std::runtime_error naming the mismatch); num_updates becomes
  // the file's policy_version so versions keep counting. The critic is left as it is.
  void LoadActor(const agents::PolicyFile& file);

  std::int64_t global_step() const;
  std::int64_t num_updates() const;
  const TrainConfig& config() const;

  // Checkpoint: actor, critic, both optimisers, normalisers, counters, random generator,
  // rollout carry-over (current observations, hidden states), the env state when the env
  // supports SaveState, and the config. Written atomically (temp file + rename).
  void SaveCheckpoint(const std::string& path) const;
  // Restores a checkpoint written by a trainer with the same network shapes and env spec
  // (throws std::runtime_error naming the mismatch). The next RunUpdate then continues exactly
  // as the saved run would have (bit-identical when the env supports LoadState). Returns
  // whether the env's state was restored; false: the envs were reset with a derived seed.
  bool LoadCheckpoint(const std::string& path);

  // The actor as a policy file for deployed agents (agents/core/policy_file.h), written
  // atomically; policy_version = num_updates.
  agents::PolicyFile MakePolicyFile() const;
  void ExportPolicy(const std::string& path) const;

  // Every actor then critic parameter, flattened (for tests and diagnostics).
  std::vector<float> ActorParameters() const;
  std::vector<float> CriticParameters() const;
  // Deterministic actor forward on `rows` raw observations (normalised inside like in training):
  // obs [rows*obs_dim], hidden_in [rows*H] -> mean [rows*7] (unclipped), hidden_out [rows*H].
  // For mlp, H = 0 and the hidden arguments may be null.
  void ActorForward(const float* obs, const float* hidden_in, int rows, float* mean,
                    float* hidden_out) const;
  int hidden_size() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The PPO clipped surrogate exactly as training computes it (for tests):
//   r = exp(logp_new - logp_old), loss = -mean(min(r A, clip(r, 1-eps, 1+eps) A)),
//   clip_fraction = mean(|r - 1| > eps), approx_kl = mean((r - 1) - log r).
struct SurrogateTerms {
  double loss = 0.0;
  double clip_fraction = 0.0;
  double approx_kl = 0.0;
};
// The config with its actor network fields (architecture, activation, widths, layers, GRU
// units, obs_clip, normalize_observations) taken from a policy file, so that a Trainer built with
// it can LoadActor the file. Throws std::runtime_error when the file is not a valid actor.
TrainConfig ConfigForPolicy(TrainConfig config, const agents::PolicyFile& file);

SurrogateTerms ClippedSurrogate(const std::vector<float>& logp_new,
                                const std::vector<float>& logp_old,
                                const std::vector<float>& advantages, double clip_ratio);

}  // namespace datri::trainer
