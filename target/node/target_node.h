// datri-target: the episode master of a simulated run.
//
// Topics
//   writes  datri/episode        Episode{start} (id, seed, curriculum level, start_time_ns,
//                                num_agents, steps) before, Episode{end} (steps actually run)
//                                after every episode
//   writes  datri/target_state   TargetState truth, one per step k at start + k dt / time_scale
//   reads   datri/agent_state    readiness (an agent's step-0 state) and truth for terminations
//   reads   datri/detection      validity per step for the target-lost termination
//   reads   datri/channel_stats  readiness of datri-channel (network: emulated)
//   reads   datri/target_estimate lockstep: step k + 1 is published once step k is scored
//   reads   datri/policy_weights online training: the first episode starts once the trainer
//                                has published its starting weights
//
// The target's initial state comes from runtime::SpawnFromSeed(seed), the same call the agents
// make, so the truth matches what they spawned around. Terminations are the world's
// (world::EvaluateStep on every agent's state and detection of the step): crash, out of bounds,
// target lost; the episode then ends after that step (Episode{end}.steps = last step). In
// lockstep no step is paced by the wall clock: step k + 1 follows once every agent's state and
// detection of step k and the estimate of step k are in.
//
// Progress: <output>/target.json ({"episode", "phase": "start" | "end", "start_time_ns",
// "steps"}) is rewritten atomically at every start and end it publishes. After a crash,
// datri-target --resume reads it: an episode left open is ended (Episode{end} with the steps its
// wall-clock time had reached) and the run continues with the next episode, so the receivers
// keep one unbroken sequence of episodes.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <vector>

#include "agents/world/step_rules.h"
#include "idl/runtime/node_support.h"

namespace datri::target {

class TargetNode {
 public:
  TargetNode(const runtime::Scenario& scenario, bus::Bus& bus);
  // Continue the run from <output>/target.json (see the top); missing file: a fresh start.
  void Resume();
  // Runs every episode; returns the exit code.
  int Run();
  // Inputs refused so far, by reason.
  const runtime::RejectCounts& rejections() const { return rejected_; }

 private:
  bool WaitReady(std::uint32_t episode, double timeout_s);
  // Reads agent inputs; returns the step at which the episode failed (0: none yet).
  std::uint32_t Poll(std::uint32_t episode);
  // Lockstep: waits until step k is checked and scored; returns the failing step (0: none).
  std::uint32_t WaitStep(std::uint32_t episode, std::uint32_t k);

  const runtime::Scenario& sc_;
  bus::TopicPublisher<bus::Episode> episode_pub_;
  bus::TopicPublisher<bus::TargetState> state_pub_;
  bus::TopicSubscriber<bus::AgentState> agent_sub_;
  bus::TopicSubscriber<bus::Detection> det_sub_;
  bus::TopicSubscriber<bus::ChannelStats> stats_sub_;
  std::optional<bus::TopicSubscriber<bus::TargetEstimate>> estimate_sub_;  // lockstep
  std::optional<bus::TopicSubscriber<bus::ObserverReady>> observer_sub_;  // lockstep
  std::optional<bus::TopicSubscriber<bus::PolicyWeights>> weights_sub_;   // online training
  // Rewrites <output>/target.json for `ep` (its phase, start and steps).
  void WriteProgress(const bus::Episode& ep) const;

  std::int64_t estimated_ = -1;  // lockstep: newest step the estimator scored
  std::uint32_t first_episode_ = 0;         // Resume: the episode to continue with
  std::optional<bus::Episode> pending_end_;  // Resume: the end of the episode left open
  std::uint64_t seq_ = 0;
  runtime::RejectCounts rejected_;
  // Per episode bookkeeping for terminations.
  struct StepTruth {
    std::vector<int> have;  // per agent: state seen (bit 1), detection seen (bit 2)
    std::vector<Eigen::Vector3d> p;
    std::vector<bool> det;
  };
  std::map<std::uint32_t, StepTruth> steps_;
  std::uint32_t next_check_ = 1;
  world::LostTimers lost_s_{};
  std::vector<bool> ready_;
};

}  // namespace datri::target
