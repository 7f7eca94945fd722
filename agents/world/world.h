// One simulated world of the paper's Dec-POMDP (Section III): C agents and one target, the record
// streams between them (ego, inter-agent, agent -> estimator) and the centralized estimator's
// view. Structs in, structs out: Reset from an episode seed and curriculum levels, Step with the
// agents' actions; neither allocates, throws nor logs after construction.
//
// One step (k -> k + 1):
//   1. agent dynamics from the actions, target motion;
//   2. each agent's camera detects the true target, its record is made clean and noisy
//      (PerceiveAgent, NoisyRecord) and offered to its streams: the ego stream, the inter-agent
//      streams to each teammate and the stream to the estimator (delays, sample-and-hold, AoI);
//   3. each agent's view from its held records, with its triangulation (AssembleView);
//   4. safety, termination and truncation (EvaluateStep), each agent's reward (AgentReward);
//   5. the estimator's step metrics from the records it holds (ScoreHeld, ScoreStep), and its
//      target track (TrackHeld, ScoreTrack).
// Every random draw comes from the seed table (seeds.h), so the processes of the distributed
// system, which call the same functions for their part, reproduce a world step by step.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "agents/core/agent_state.h"
#include "agents/core/detection.h"
#include "agents/core/dynamics.h"
#include "agents/core/observation.h"
#include "agents/world/curriculum.h"
#include "agents/world/env_config.h"
#include "agents/world/perception.h"
#include "agents/world/scoring.h"
#include "agents/world/state_archive.h"
#include "agents/world/step_rules.h"
#include "agents/world/trace.h"
#include "agents/world/tracking.h"
#include "estimator/core/metrics.h"
#include "target/core/target_motion.h"

namespace datri::world {

static_assert(agents::kMaxAgents == kMaxScenarioAgents, "every runtime holds a scenario's team");
static_assert(estimator::kMaxCameras >= agents::kMaxAgents, "the estimator triangulates a whole team");

class World {
 public:
  // `config` must be valid (Validate) and outlive the world.
  explicit World(const EnvConfig& config);

  // Starts an episode: spawn from SpawnRng(episode_seed), streams from StreamSeed, the pre-roll
  // records and the first perception (step 0).
  void Reset(std::uint64_t episode_seed, const CurriculumLevels& levels);
  // One step with C actions of kActionDim values each (non-finite components act as 0); writes
  // C rewards. When the step ends the episode (last_step().end != kNone) the world keeps its
  // final state until the next Reset.
  void Step(const float* actions, float* rewards);

  int num_agents() const { return config_->num_agents; }
  std::uint64_t episode_seed() const { return episode_seed_; }
  const CurriculumLevels& levels() const { return levels_; }
  int step() const { return step_; }
  double time_s() const { return StepTimeS(*config_, step_); }
  const agents::AgentState& agent(int i) const { return agents_[i]; }
  const agents::AgentState* agents() const { return agents_.data(); }
  const agents::Detection* detections() const { return detection_.data(); }
  const target::TargetState& target() const { return target_.state(); }
  // Agent i's view on the noisy path (its observation) and on the clean path.
  const agents::AgentView& view(int i) const { return view_[i]; }
  const agents::AgentView& clean_view(int i) const { return clean_view_[i]; }
  // What the estimator holds of agent i (noisy path) and its triangulation.
  const agents::HeldRecord& estimator_held(int i) const { return estimator_held_[i]; }
  const EstimatorScore& estimator_score() const { return score_; }
  // The estimator's target track at this step (tracking.h).
  const TrackState& track() const { return track_; }
  const StepMetrics& last_step() const { return last_step_; }
  // The metrics of the episode that the last step ended (valid when last_step().end != kNone).
  const estimator::EpisodeMetrics& last_episode() const { return last_episode_; }
  double episode_return() const { return episode_return_; }

  // The estimator's target track (track(), the step's and the episode's track metrics) is kept
  // while tracking is on (the default) and whenever the observation carries it
  // (observation.use_track). Off, the track stays invalid and the track metrics empty, and no
  // other output changes: a trainer, which reads none of them, turns it off.
  void SetTracking(bool on) { tracking_ = on; }
  bool tracking() const { return tracking_ || config_->observation.use_track; }

  // The full state (bodies, target, streams with their generators, accumulators), so that a
  // resumed run continues bit-identically; Load returns false on a snapshot of another layout.
  void Save(StateWriter& out) const;
  bool Load(StateReader& in);

  // Asks the cache for the header of every stream. The streams of a world are kilobytes apart,
  // so their first touch misses; a pool stepping many worlds calls this for the next world
  // while it steps the current one (measured by vecenv_bench).
  void PrefetchStreams() const {
    for (const RecordStream& s : links_) __builtin_prefetch(&s);
    for (const RecordStream& s : to_estimator_) __builtin_prefetch(&s);
  }

 private:
  void Perceive();

  const EnvConfig* config_;
  std::uint64_t episode_seed_ = 0;
  CurriculumLevels levels_{};
  int step_ = 0;

  std::array<agents::AgentState, agents::kMaxAgents> agents_{};
  std::array<agents::DynamicsParams, agents::kMaxAgents> dynamics_{};
  std::array<agents::Action, agents::kMaxAgents> prev_action_{};
  std::array<agents::Detection, agents::kMaxAgents> detection_{};
  // Caches of pure functions of (episode seed, agent, step): neither saved nor loaded.
  std::array<OcclusionProcess, agents::kMaxAgents> occlusion_{};
  std::array<PoseNoiseProcess, agents::kMaxAgents> pose_noise_{};
  LostTimers lost_s_{};
  target::TargetMotion target_;

  std::vector<RecordStream> links_;         // links_[src * C + dst]; src == dst is the ego stream
  std::vector<RecordStream> to_estimator_;  // agent -> estimator
  // C views each (an AgentView has room for a full team's records, so only C are kept).
  std::vector<agents::AgentView> view_;
  std::vector<agents::AgentView> clean_view_;
  std::array<agents::HeldRecord, agents::kMaxAgents> estimator_held_{};
  EstimatorScore score_;
  TrackState track_;

  estimator::EpisodeAccumulator accumulator_;
  estimator::EpisodeMetrics last_episode_;
  StepMetrics last_step_;
  double episode_return_ = 0.0;
  bool tracking_ = true;
};

// The trace row of the world's last step (call before the next Reset), with the C rewards the
// step returned (nullptr at step 0).
TraceRow MakeTraceRow(const World& w, int episode, const float* rewards);

}  // namespace datri::world
