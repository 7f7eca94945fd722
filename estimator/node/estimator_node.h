// datri-estimator: the centralized estimator and the Table I metrics of a distributed run.
//
// Topics
//   reads   datri/episode            episode start / end (end.steps = steps to score)
//   reads   datri/target_state       truth, for the metrics only
//   reads   datri/agent_state        truth of every agent, collisions (pairs closer than d_min);
//                                    network: direct also the shared state (noise on receipt)
//   reads   datri/detection          network: direct only
//   reads   datri/link/agent_state,  network: emulated, dst_id == system.estimator_id: the
//           datri/link/detection     delayed noisy records of every agent
//   writes  datri/target_estimate    one per step: multi-source triangulation of the held
//                                    records, validity reason, covariance, AoI per agent [wall ns]
//
//   writes  datri/target_track       one per step: the tracker's target at the step's time
//                                    (world::TrackHeld: the simulator's call)
//
//   reads   datri/lockstep/step_done lockstep, dst_id == system.estimator_id: the channel's end of
//                                    each step
//
// Step k (k >= 1) is scored with the world's rules (world::ScoreHeld, world::ScoreStep,
// world::CountCollisions) once its truth (target and every agent) is in: tri valid, visible =
// >= 2 held detections, error, collisions; estimator::EpisodeAccumulator per episode and
// MetricsAggregator over the run, written atomically to <output>/metrics.json after every
// episode (a crash loses at most the episode under way; --resume continues the file). In
// lockstep step k is scored once the channel's StepDone of step k and every packet it announces
// are in.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "agents/core/observation.h"
#include "agents/core/record.h"
#include "agents/world/sensor_processes.h"
#include "agents/world/tracking.h"
#include "idl/runtime/episode_gate.h"
#include "idl/runtime/node_support.h"
#include "idl/runtime/early_inputs.h"
#include "idl/runtime/pairing.h"
#include "estimator/core/metrics.h"

namespace datri::estimator {

class EstimatorNode {
 public:
  EstimatorNode(const runtime::Scenario& scenario, bus::Bus& bus);
  // After a crash of this process (datri-estimator --resume): the finished episodes of
  // <output>/metrics.json are kept and the next ones appended, so the file still describes the
  // whole run; the AoI percentiles and rejection counts restart with the process, and
  // "restarts" counts the resumptions. The episode under way when it joins is skipped
  // (JoinedLate). A missing file is a fresh start; an unreadable one is an error.
  void Resume();
  int Run();

 private:
  struct StepTruth {
    bool has_target = false;
    Eigen::Vector3d p_T = Eigen::Vector3d::Zero();
    std::vector<bool> have;
    std::vector<Eigen::Vector3d> p;
  };
  struct Held {
    agents::AgentRecord rec{};
    bool has = false;
    std::int64_t gen_ns = 0;
    std::uint32_t gen_step = 0;
  };

  void StartEpisode(const bus::Episode& ep);
  // Off lockstep: the episode started more than 1 s before this process (a restart); it is
  // skipped (logged once) rather than scored from its remainder.
  bool JoinedLate(const bus::Episode& ep);
  void FinishEpisode(std::uint32_t steps);
  void TakeInputs();
  // Lockstep: the inputs of an episode whose Episode message has not been read yet are kept
  // for it, since every sample of a step-locked run is needed and the Episode message and the
  // data come from different writers, in either order. Moves such samples of `fresh` to `early`
  // and, within an episode, that episode's kept samples from `early` to the front of `fresh`.
  // Lockstep: inputs of an episode not started yet are kept for it (idl/runtime/early_inputs.h).
  template <class T, class EpisodeOf>
  void SortEarly(std::vector<T>& fresh, std::vector<T>& early, EpisodeOf episode_of) const {
    runtime::SortEarly(sc_.system.lockstep, {in_episode_, episode_.episode_id, next_episode_id_},
                       fresh, early, episode_of);
  }
  void Accept(const bus::AgentState& s, const bus::Detection& d);
  // Counts a refused input under `why` (and in the total).
  void Reject(runtime::RejectReason why);
  bool LockstepComplete(std::uint32_t step) const;
  void Score(std::uint32_t step, StepTruth& s);
  void PublishTrack(std::uint32_t step);
  void ScoreReady(bool force_all, std::uint32_t up_to);
  // rejected_ by reason name (metrics.json, rejected_inputs_by_reason).
  std::map<std::string, std::uint64_t> RejectedByReason() const;
  void WriteMetrics() const;

  const runtime::Scenario& sc_;
  const int n_;
  bus::TopicSubscriber<bus::Episode> episode_sub_;
  bus::TopicSubscriber<bus::TargetState> target_sub_;
  bus::TopicSubscriber<bus::AgentState> state_sub_;
  std::optional<bus::TopicSubscriber<bus::Detection>> det_sub_;
  std::optional<bus::TopicSubscriber<bus::LinkAgentState>> link_state_sub_;
  std::optional<bus::TopicSubscriber<bus::LinkDetection>> link_det_sub_;
  bus::TopicPublisher<bus::TargetEstimate> estimate_pub_;
  bus::TopicPublisher<bus::TargetTrack> track_pub_;

  bool in_episode_ = false;
  bus::Episode episode_{};
  std::array<Held, agents::kMaxAgents> held_{};
  std::uint32_t next_episode_id_ = 0;  // lockstep: the first episode not yet ended
  std::vector<bus::TargetState> early_truth_;
  std::vector<bus::AgentState> early_states_;
  std::vector<bus::Detection> early_dets_;
  std::vector<bus::LinkAgentState> early_link_states_;
  std::vector<bus::LinkDetection> early_link_dets_;
  std::vector<bus::StepDone> early_done_;
  std::array<world::PoseNoiseProcess, agents::kMaxAgents> pose_noise_{};  // direct: by agent
  runtime::RecordPairing pairing_;
  std::optional<bus::TopicSubscriber<bus::StepDone>> step_done_sub_;
  std::map<std::uint32_t, std::uint32_t> announced_;               // lockstep: step -> released
  std::map<std::uint32_t, std::array<std::uint32_t, 2>> arrived_;  // lockstep: step -> per topic
  std::map<std::uint32_t, StepTruth> truth_;
  std::uint32_t next_step_ = 1;
  world::TrackState track_;
  AgeHistogram aoi_hist_;  // every scored step's held records, outages included
  EpisodeAccumulator acc_;
  MetricsAggregator agg_;
  std::vector<std::uint32_t> episode_ids_;
  runtime::EpisodeGate episode_gate_;
  std::uint64_t seq_ = 0, track_seq_ = 0, rejected_ = 0;
  runtime::RejectCounts rejected_by_;  // the inputs of rejected_ refused in TakeInputs and Run
  int episodes_done_ = 0;
  int restarts_ = 0;
  const std::int64_t started_ns_ = runtime::WallNowNs();
  std::set<std::uint32_t> late_skipped_;
};

}  // namespace datri::estimator
