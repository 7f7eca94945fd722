#include "agents/world/perception.h"

#include "agents/core/frames.h"
#include "agents/world/seeds.h"

namespace datri::world {

Perception PerceiveAgent(const EnvConfig& c, const CurriculumLevels& levels,
                         const agents::AgentState& state, const Eigen::Vector3d& p_WT,
                         std::uint64_t episode_seed, int agent, int step,
                         OcclusionProcess& occlusion) {
  Perception p;
  const double yaw = agents::YawFromQuat(state.q_WB);
  p.pose = agents::CameraPoseFromState(state, yaw);
  p.intrinsics = agents::IntrinsicsAtZoom(c.agent.camera, state.zoom);
  const double scale = Level(levels, CurriculumDim::kDetectionDropout);
  Rng rng = DetectionRng(episode_seed, agent, step);
  rng.Uniform();  // the occlusion draw (OcclusionProcess)
  agents::DetectionDraws draws;
  draws.recall_draw = rng.Uniform();
  draws.occluded = occlusion.At(c.agent.detection, c.dt_s, scale, episode_seed, agent, step);
  p.detection = agents::Detect(p.pose, p.intrinsics, p_WT, c.agent.camera, c.agent.detection,
                               draws, scale);
  p.clean = agents::MakeRecord(state, p.detection, yaw);
  return p;
}

agents::AgentRecord NoisyRecord(const EnvConfig& c, const CurriculumLevels& levels,
                                const agents::AgentRecord& clean, std::uint64_t episode_seed,
                                int agent, int step, PoseNoiseProcess& pose) {
  agents::RecordNoise noise =
      agents::RecordNoiseFromSigmas(c.estimator.sigma, c.velocity_noise_mps, c.agent.camera);
  noise.pixel_px = c.agent.detection.pixel_sigma_px;
  noise.box_fraction = c.agent.detection.box_sigma_fraction;
  const agents::PoseNoiseUnits& units =
      pose.At(c.pose_noise_correlation, c.dt_s, episode_seed, agent, step);
  Rng rng = NoiseRng(episode_seed, agent, step);
  agents::AgentRecord noisy;
  agents::AddRecordNoise(clean, noisy, noise, Level(levels, CurriculumDim::kObservationNoise),
                         units, rng);
  return noisy;
}

agents::AgentRecord WireForm(const agents::AgentRecord& r) {
  agents::AgentRecord w = r;
  const Eigen::Quaterniond q = agents::QuatFromYaw(r.yaw);
  // Component-wise, as the message carries (w, x, y, z) and the receiver rebuilds from them.
  w.yaw = agents::YawFromQuat(Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z()));
  if (!agents::HasDetection(r)) w.u = w.v = w.box_px = 0.0;
  return w;
}

RecordPair EgoPair(const agents::AgentRecord& clean, const agents::AgentRecord& noisy) {
  return {clean, noisy};
}

RecordPair LinkPair(const agents::AgentRecord& clean, const agents::AgentRecord& noisy) {
  return {clean, WireForm(noisy)};
}

void AssembleView(const EnvConfig& c, int self, const agents::HeldRecord& ego,
                  const agents::HeldRecord* by_agent, const agents::Action& prev_action,
                  agents::AgentView& view, bool triangulate) {
  const int n = c.num_agents;
  view.self = self;
  view.num_agents = n;
  view.ego = ego;
  for (int m = 0; m < n - 1; ++m) view.mates[m] = by_agent[agents::MateId(self, m)];
  view.prev_action = prev_action;
  if (triangulate)
    agents::TriangulateView(view, c.agent.camera, c.estimator, c.estimator.covariance_model);
}

}  // namespace datri::world
