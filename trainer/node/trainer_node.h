// datri-trainer: online MAPPO from the deployed agents' transitions.
//
// Topics
//   reads   datri/episode          Episode start / end (when to flush sequences and stop)
//   reads   datri/transition       (o_k, a_k, log_prob, r_{k+1}, done, policy_version, s_k)
//                                  from every agent; global_state is the critic input s_k
//                                  (2 x state_dim on a truncated transition: s_k, s_{k+1})
//   writes  datri/policy_weights   the actor's tensors by name (reliable, transient-local:
//                                  late joiners get the latest), version = update count
//
// The agents must act with a policy file (system.policy): a scenario with scripted agents is
// refused. Transitions are grouped by (agent, episode) into sequences. A sequence is complete at
// its terminated / truncated transition, or (open end) when the episode's end was announced and a
// grace period passed. Transitions that cannot be trained on (no log-probability: the action was
// not sampled; a policy version this trainer never published) and malformed ones (unknown agent,
// wrong obs / global_state size, non-finite values, action outside [-1, 1], a stamp in the
// future), and Episode messages that runtime::EpisodeGate refuses, are rejected and counted
// (progress.jsonl: rejected, rejected_no_log_prob, rejected_by_reason); sequences with a step gap
// keep their gap-free prefix; sequences whose behaviour policy is more than max_lag versions
// behind are dropped and counted. Every `batch_episodes` episodes' worth of complete sequences
// (batch_episodes x num_agents) runs Trainer::UpdateFromSequences, then publishes the weights,
// writes <output>/checkpoint.pt and <output>/latest.policy atomically and appends a line to
// <output>/progress.jsonl. It exits 0 after the scenario's last episode (a final update with
// whatever is complete).
//
// Versions. Each update is checkpointed before its weights are published, so every version
// published is in the checkpoint: a trainer resumed after a crash republishes the same weights
// under the same version (the agents ignore it) and never another weight set under a used
// version. Transitions of an episode that began more than 1 s before this process started (a
// restart mid-episode: the sequences' starts and hidden states are lost) are dropped and counted
// (joined_late in progress.jsonl).
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "idl/runtime/episode_gate.h"
#include "idl/runtime/node_support.h"
#include "trainer/core/trainer.h"

namespace datri::trainer {

struct TrainerNodeOptions {
  std::string init;            // policy file to start from ("" = the scenario's policy, if any)
  bool from_scratch = false;   // fresh weights (shapes and obs statistics of the init file)
  std::string config;          // TrainConfig YAML ("" = defaults); root or its `trainer:` key
  std::string output;          // "" = <system.output>/trainer
  int batch_episodes = 1;      // episodes per update [1, 10000]
  int max_lag = 1;             // accepted behaviour-policy lag in versions [0, 1e9]
  double grace_s = 1.0;        // wall seconds to wait for late transitions after an episode end
  // Critic-only updates at the start (trainer.critic_warmup_updates); -1 = automatic: 2 when
  // starting from a trained policy (version > 0, not from_scratch), whose critic is not in the
  // policy file, else the config's value.
  int critic_warmup = -1;
  // After a crash (datri-trainer --resume): continue from <output>/checkpoint.pt (weights,
  // optimisers, counters, so versions go on from the last one published) and append to
  // progress.jsonl; without a checkpoint, a fresh start.
  bool resume = false;
};

// Throws (ConfigError naming system.policy) unless the scenario's agents act with a policy file;
// warns when they will not sample (system.online_training false). datri-trainer calls it before
// Run, --export-init does not (a fresh policy file is what a scripted scenario needs).
void RequireTrainableAgents(const runtime::Scenario& scenario);

class TrainerNode {
 public:
  TrainerNode(const runtime::Scenario& scenario, const TrainerNodeOptions& options);
  // Writes the initial policy file (what the agents must load) and returns.
  void ExportInitial(const std::string& path) const;
  int Run(bus::Bus& bus);

 private:
  struct Open {
    std::vector<bus::Transition> steps;
    bool complete = false;
  };
  bool Check(const bus::Transition& t, std::int64_t now_ns);
  void Update(bus::TopicPublisher<bus::PolicyWeights>& pub);
  void Publish(bus::TopicPublisher<bus::PolicyWeights>& pub);
  bool ToSequence(std::vector<bus::Transition>& steps, AgentSequence* out);

  const runtime::Scenario& sc_;
  TrainerNodeOptions opt_;
  int n_ = 0, obs_dim_ = 0, state_dim_ = 0;
  bool residual_ = false;  // a residual policy: sequences carry the transitions' base actions
  std::unique_ptr<Trainer> trainer_;
  std::map<std::pair<std::uint32_t, std::uint32_t>, Open> open_;  // (episode, agent)
  std::vector<AgentSequence> ready_;
  std::vector<std::uint64_t> ready_versions_;
  runtime::RejectCounts rejected_;  // transitions and Episode messages
  std::uint64_t dropped_stale_ = 0, dropped_gap_ = 0, after_end_ = 0, joined_late_ = 0;
  const std::int64_t started_ns_ = runtime::WallNowNs();
  std::set<std::uint32_t> late_;  // episodes under way when this process started
  std::uint64_t weights_seq_ = 0;
};

}  // namespace datri::trainer
