// datri-agent --id i: one camera drone.
//
// Topics
//   reads   datri/episode                 Episode start (spawn from the seed) / end
//   reads   datri/target_state            target truth: ONLY to simulate this agent's camera
//   reads   datri/agent_state             every teammate's raw true state: the episode's outcome
//                                         and the reward's safety terms (as datri-target and the
//                                         simulator); network: direct also their shared record
//   reads   datri/detection               every teammate's raw detection: the outcome (target
//                                         lost) and the critic's global state; network: direct
//                                         also their shared record (noisy path drawn on receipt)
//   reads   datri/link/agent_state,       network: emulated, dst_id == i: teammates' delayed
//           datri/link/detection          noisy records (observation path)
//   reads   datri/link_clean/agent_state, network: emulated, dst_id == i: the same packets on
//           datri/link_clean/detection    the clean path (privileged reward)
//   reads   datri/lockstep/step_done      lockstep, dst_id == i: the channel's end of each step
//   reads   datri/policy_weights          online training: applied at the next episode start
//   reads   datri/target_track            observation.use_track: the estimator's track, newest
//                                         step before this one (lockstep: that of step k - 1)
//   writes  datri/agent_state             raw true state, every step (and step 0 as readiness)
//   writes  datri/detection               raw detection of the TRUE target with camera pose and
//                                         intrinsics at capture, every step
//   writes  datri/transition              (o_{k-1}, a_{k-1}, log_prob, r_k, done_k, s_{k-1}) at
//                                         step k (online_training: waits for its reader, the
//                                         trainer, before readiness)
//
// Step k is driven by TargetState k: dynamics with a_{k-1} (k > 0), perception
// (world::PerceiveAgent), publication, the ego stream (world::RecordStream, ego profile, simulated
// time), teammates' held records with their AoI, the view (world::AssembleView), the episode's
// outcome from every agent's true state and detection of step k (world::EvaluateStep, the same
// decision datri-target takes), the reward (world::AgentReward), the observation (EncodeFrame +
// FrameStack) and the next action. In lockstep (system.lockstep) step k completes only once the
// channel's StepDone of step k and every packet it announces, and every teammate's raw state and
// detection of step k are in; the result equals the vectorized simulator's world step by step.
//
// Transition.global_state (online_training only, else empty): the critic input s_{k-1}
// (world::EncodeGlobalState) of the step the action was taken in. The truncated transition
// carries s_{k-1} followed by s_k (2 x GlobalStateDim values): the trainer bootstraps the cut
// episode from V(s_k). Teammates' true state and detection are those of step k when they are in
// (always in lockstep), else the latest held. These truth inputs feed only the outcome, the
// reward's safety terms and global_state, never the observation.
//
// An episode that started more than 1 s before this process (off lockstep: a restart; Episode
// is transient-local) is not joined: the agent's dynamics state went with the process that
// crashed, so it sits that episode out (publishing nothing, reporting no transition of it) and
// joins the next one. It keeps nothing else between episodes, so --resume changes nothing.
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <vector>

#include "agents/core/base/rng.h"
#include "agents/core/detection.h"
#include "agents/core/observation.h"
#include "agents/core/policy.h"
#include "agents/core/scripted_policy.h"
#include "agents/core/policy_file.h"
#include "agents/world/perception.h"
#include "agents/world/step_rules.h"
#include "estimator/core/tracker.h"
#include "idl/runtime/episode_gate.h"
#include "idl/runtime/node_support.h"
#include "idl/runtime/pairing.h"

namespace datri::agents {

class AgentNode {
 public:
  AgentNode(const runtime::Scenario& scenario, bus::Bus& bus, int id);
  int Run();

  // Inputs refused so far, by reason.
  const runtime::RejectCounts& rejections() const { return rejected_; }

 private:
  // A teammate's record held on one path, with what its AoI needs.
  struct Held {
    AgentRecord rec{};
    bool has = false;
    std::int64_t gen_ns = 0;
    std::uint32_t gen_step = 0;
  };
  // Every agent's raw truth of one step (the episode's outcome, safety terms, critic).
  struct StepTruth {
    std::array<AgentState, kMaxAgents> state{};
    std::array<Detection, kMaxAgents> det{};
    std::array<bool, kMaxAgents> has_state{}, has_det{};
  };

  void StartEpisode(const bus::Episode& ep);
  void StepTo(const bus::TargetState& ts);
  void ReadTeammates();
  void TakeRaw(const bus::AgentState& s);
  void TakeRaw(const bus::Detection& d);
  void TakeLinks(int path);
  void TakeTracks();
  // The track the view of step k observes (world::TrackForView); observation.use_track only.
  TrackView TrackAt(std::uint32_t step) const;
  void Accept(int path, const bus::AgentState& s, const bus::Detection& d);
  bool LockstepComplete(std::uint32_t step) const;
  const AgentState& MateTruth(int j, std::uint32_t step) const;
  bool MateDetValid(int j, std::uint32_t step) const;
  // The scripted controller's action at step k (its memory advanced to k), in single precision.
  std::array<float, kActionDim> ScriptedStep(const AgentView& v, int k);
  void EncodeCriticState(const Detection& own_det, const bus::TargetState& ts,
                         const AgentView& view);
  void PublishTransition(const bus::TargetState& ts, double reward, bool terminated,
                         bool truncated);
  void ApplyWeights();
  bool Valid(std::uint32_t agent, std::uint32_t episode) const;
  // Why a teammate's sample (sent by `agent`) is malformed; kNone when it is well formed.
  template <class M>
  runtime::RejectReason Malformed(std::uint32_t agent, const M& m) const;
  // Drops a sample of `episode`, malformed for `why` (kNone: well formed).
  void Drop(std::uint32_t episode, runtime::RejectReason why);
  // False (and counted) for an Episode message the gate refuses.
  bool FollowEpisode(const bus::Episode& ep);
  // The episode began well before this process did (see the top): it is sat out.
  bool JoinedLate(const bus::Episode& ep);

  const runtime::Scenario& sc_;
  const int id_;
  const int n_;
  const bool emulated_;
  bus::TopicSubscriber<bus::Episode> episode_sub_;
  bus::TopicSubscriber<bus::TargetState> target_sub_;
  bus::TopicSubscriber<bus::AgentState> raw_state_sub_;
  bus::TopicSubscriber<bus::Detection> raw_det_sub_;
  std::optional<bus::TopicSubscriber<bus::LinkAgentState>> link_state_sub_[2];  // noisy, clean
  std::optional<bus::TopicSubscriber<bus::LinkDetection>> link_det_sub_[2];
  std::optional<bus::TopicSubscriber<bus::StepDone>> step_done_sub_;
  std::optional<bus::TopicSubscriber<bus::PolicyWeights>> weights_sub_;
  std::optional<bus::TopicSubscriber<bus::TargetTrack>> track_sub_;  // observation.use_track
  bus::TopicPublisher<bus::AgentState> state_pub_;
  bus::TopicPublisher<bus::Detection> det_pub_;
  bus::TopicPublisher<bus::Transition> transition_pub_;

  // Policy.
  std::unique_ptr<Policy> policy_;
  PolicyFile policy_file_;
  std::optional<bus::PolicyWeights> pending_weights_;
  std::vector<float> hidden_;
  bool sample_ = false;

  // Episode.
  bool in_episode_ = false;
  bus::Episode episode_{};
  runtime::SimClock clock_;
  world::CurriculumLevels levels_{};
  Rng rng_;  // sampled actions (world::PolicyRng)
  AgentState state_{};
  DynamicsParams dyn_{};
  std::unique_ptr<world::RecordStream> ego_;
  // The scripted controller's (system.policy: scripted, or a residual policy's base).
  ScriptedMemory scripted_memory_;
  world::OcclusionProcess occlusion_;                      // own camera
  std::array<world::PoseNoiseProcess, kMaxAgents> pose_noise_{};  // by agent (own and direct)
  std::array<std::array<Held, kMaxAgents>, 2> held_{};  // [path][agent]: noisy, clean
  runtime::RecordPairing pairing_[2];                   // link (or direct) halves per path
  std::map<std::uint32_t, StepTruth> truth_;            // by step
  // Each teammate's newest state and detection among the steps pruned from truth_: the latest
  // held when its sample of the current step is late or lost (wall clock). Without it a
  // teammate whose state of step k is not in yet had no position at all, and the outcome took
  // the origin for it (out of bounds: the agent ended its episode at once, the target did not).
  StepTruth pruned_;
  std::map<std::uint32_t, estimator::TrackEstimate> tracks_;  // the episode's, by step (use_track)
  std::map<std::uint32_t, std::uint32_t> announced_;    // lockstep: step -> StepDone.released
  std::map<std::uint32_t, std::array<std::uint32_t, 4>> arrived_;  // lockstep: step -> link
                                                                   // messages per topic
  world::LostTimers lost_s_{};
  std::int32_t last_step_ = -1;
  Action action_{}, prev_action_{};
  std::array<float, kActionDim> base_action_{};  // a residual policy's base for action_
  // A mean action or the scripted baseline's has no log-probability to train on: the wire says
  // so with NaN, which datri-trainer rejects (idl/datri.idl, Transition.log_prob).
  static constexpr float kNoLogProb = std::numeric_limits<float>::quiet_NaN();
  float log_prob_ = kNoLogProb;
  std::unique_ptr<FrameStack> stack_;
  std::vector<float> frame_, obs_, prev_obs_;
  std::vector<float> gstate_, prev_gstate_;  // critic input s_k, s_{k-1} (online training)
  std::uint64_t state_seq_ = 0, det_seq_ = 0, tr_seq_ = 0;
  runtime::EpisodeGate episode_gate_;
  runtime::RejectCounts rejected_;
  std::uint64_t boundary_ = 0;  // well-formed messages of the neighbouring episode (dropped,
                                // not counted as rejected)
  int episodes_done_ = 0;
  const std::int64_t started_ns_ = runtime::WallNowNs();
  std::set<std::uint32_t> late_skipped_;  // episodes under way when this process started
};

}  // namespace datri::agents
