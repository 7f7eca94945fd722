// Perception rules of the world: what an agent's camera sees each step, the record it shares
// (clean and noisy), the form in which a record crosses the wire, and the view an agent
// assembles from its held records. The vectorized simulator (World) and the processes
// (datri-agent, datri-channel, datri-estimator) call these functions for their part, so the same
// seed gives the same detections, noise and views in both.
#pragma once

#include <cstddef>
#include <cstdint>

#include <Eigen/Core>

#include "agents/core/agent_state.h"
#include "agents/core/camera.h"
#include "agents/core/detection.h"
#include "agents/core/observation.h"
#include "agents/core/record.h"
#include "agents/world/curriculum.h"
#include "agents/world/env_config.h"
#include "agents/world/sensor_processes.h"
#include "channel/core/delay_stream.h"
#include "channel/core/dual_path.h"

namespace datri::world {

// Records exist from before the episode: every stream is offered, at step 0, a record generated
// kPreRollS before the start (AoI starts near 1 s instead of "no data").
inline constexpr double kPreRollS = 1.0;
// In-flight slots of every record stream (ego, inter-agent, agent -> estimator) in every
// runtime: (max latency / min interval) + margin for the default profiles is about 5.
inline constexpr std::size_t kStreamCapacity = 16;

using RecordPair = channel::CleanNoisy<agents::AgentRecord>;
using RecordStream = channel::DelayStream<RecordPair, kStreamCapacity>;

// Simulated time of step k [s]. Every runtime uses this (never an accumulated sum of dt), so
// stream schedules and AoI agree to the last bit.
inline double StepTimeS(const EnvConfig& c, int step) { return step * c.dt_s; }
// Generation time of a record generated at `step`, or of the pre-roll record.
inline double RecordGenTimeS(const EnvConfig& c, int step, bool pre_roll) {
  return pre_roll ? -kPreRollS : StepTimeS(c, step);
}
// AoI of a record generated at gen_s, seen at now_s (as channel::DelayStream::Aoi).
inline double AoiAt(double now_s, double gen_s) {
  const double age = now_s - gen_s;
  return age > 0.0 ? age : 0.0;
}

// Offers a record generated at `gen` (of `step`) to a stream at time `now`; the first offer of an
// episode, at step 0, is preceded by `pre_roll` (the same record, generated kPreRollS before the
// start). Every runtime feeds its record streams through this.
template <class Stream, class Record>
void OfferRecord(Stream& s, int step, double now, double gen, const Record& record,
                 const Record& pre_roll) {
  if (step == 0 && s.counters().offered == 0) s.Offer(-kPreRollS, pre_roll, -kPreRollS);
  s.Offer(now, record, gen);
}
// As OfferRecord with the pre-roll equal to the record, which `make()` returns and is asked for
// only when a packet enters the stream (the simulator builds a link's wire form, a quaternion
// round trip, only on the steps some link transmits).
template <class Stream, class Make>
void OfferRecordLazily(Stream& s, int step, double now, double gen, Make&& make) {
  if (step == 0 && s.counters().offered == 0)
    s.OfferWith(-kPreRollS, -kPreRollS, [&](auto& out) { out = make(); });
  s.OfferWith(now, gen, [&](auto& out) { out = make(); });
}

// What agent `agent`'s camera yields at `step`: its detection of the true target (occlusion from
// `occlusion`, the recall draw the second variate of DetectionRng) with the camera pose and
// intrinsics at capture, and the clean record.
struct Perception {
  agents::CameraPose pose;
  agents::Intrinsics intrinsics;
  agents::Detection detection;
  agents::AgentRecord clean;
};
Perception PerceiveAgent(const EnvConfig& c, const CurriculumLevels& levels,
                         const agents::AgentState& state, const Eigen::Vector3d& p_WT,
                         std::uint64_t episode_seed, int agent, int step,
                         OcclusionProcess& occlusion);

// The noisy path of agent's record of `step` (perception noise x the curriculum's s_noise: the
// pose error from `pose` (its correlation times env.pose_noise_correlation), the rest from
// NoiseRng; pixel and box noise of agent.detection): the same in every process that computes it.
agents::AgentRecord NoisyRecord(const EnvConfig& c, const CurriculumLevels& levels,
                                const agents::AgentRecord& clean, std::uint64_t episode_seed,
                                int agent, int step, PoseNoiseProcess& pose);

// A record as a receiver rebuilds it from the AgentState and Detection messages it was written
// into (idl/runtime WriteRecord / RecordFromMessages): the heading goes through the attitude
// quaternion, so it comes back rounded. Records that travel over links (inter-agent and to the
// estimator) are in this form in every runtime; miss_drawn (simulator bookkeeping) is kept.
agents::AgentRecord WireForm(const agents::AgentRecord& r);

// The (clean, noisy) pair an agent offers on its streams: `ego` keeps the local noisy record;
// links carry the noisy record in its wire form (the clean record is sent as the raw messages,
// which rebuild it exactly).
RecordPair EgoPair(const agents::AgentRecord& clean, const agents::AgentRecord& noisy);
RecordPair LinkPair(const agents::AgentRecord& clean, const agents::AgentRecord& noisy);

// Agent `self`'s view from its held records: `ego` and `by_agent[j]` for every teammate j
// (by_agent[self] is ignored), its previous action and, when `triangulate`, its triangulation
// with the configured covariance model (the clean view needs one only for the privileged reward).
void AssembleView(const EnvConfig& c, int self, const agents::HeldRecord& ego,
                  const agents::HeldRecord* by_agent, const agents::Action& prev_action,
                  agents::AgentView& view, bool triangulate = true);

}  // namespace datri::world
