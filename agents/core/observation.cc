#include "agents/core/observation.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>

#include "agents/core/base/assert.h"
#include "agents/core/base/inline_vector.h"

namespace datri::agents {

namespace {

constexpr double kPi = std::numbers::pi;
constexpr int kEgoDim = 12;
constexpr int kDetDim = 4;
constexpr int kMateBaseDim = 15;
constexpr int kTriDim = 5;
constexpr int kTrackDim = 9;
constexpr int kNearestMateDim = 8;

float F(double x) { return static_cast<float>(x); }

double ZoomNorm(double zoom, const AgentConfig& agent) {
  const double span = agent.zoom.z_max - 1.0;
  return span > 0.0 ? (zoom - 1.0) / span : 0.0;
}

// valid, u_norm, v_norm, box_rel of a record's detection.
float* WriteDetection(const AgentRecord& r, const AgentConfig& agent, const RewardConfig& reward,
                      float* out) {
  if (!HasDetection(r)) {
    out[0] = out[1] = out[2] = out[3] = 0.0f;
    return out + kDetDim;
  }
  const double w = agent.camera.width_px, h = agent.camera.height_px;
  const double box_rel =
      std::clamp(std::log(std::max(r.box_px, 1e-3) / reward.box_ref_px), -3.0, 3.0) / 3.0;
  out[0] = 1.0f;
  out[1] = F(std::clamp(2.0 * r.u / w - 1.0, -1.0, 1.0));
  out[2] = F(std::clamp(2.0 * r.v / h - 1.0, -1.0, 1.0));
  out[3] = F(box_rel);
  return out + kDetDim;
}

}  // namespace

bool MonocularEstimate(const HeldRecord& h, const AgentConfig& agent, Eigen::Vector3d* p_W) {
  if (!h.has_data || !HasDetection(h.record) || h.record.box_px <= 0.0) return false;
  const estimator::CameraObservation cam = CameraObservationFromRecord(h.record, agent.camera);
  // The box side gives the depth along the optical axis (box = f * diameter / Z), so the point
  // is the pixel's ray scaled to unit depth, not to unit length.
  const double depth = cam.fx * agent.detection.target_diameter / h.record.box_px;
  const Eigen::Vector3d ray_c((cam.uv.x() - cam.cx) / cam.fx, (cam.uv.y() - cam.cy) / cam.fy, 1.0);
  *p_W = cam.p_WC + depth * (cam.R_WC * ray_c);
  return true;
}

bool BestTargetEstimate(const AgentView& view, const AgentConfig& agent, Eigen::Vector3d* p_W) {
  if (view.tri.valid) {
    *p_W = view.tri.p_WT;
    return true;
  }
  Eigen::Vector3d sum = Eigen::Vector3d::Zero(), q;
  int n = 0;
  if (MonocularEstimate(view.ego, agent, &q)) sum += q, ++n;
  for (int m = 0; m < view.num_agents - 1; ++m)
    if (MonocularEstimate(view.mates[m], agent, &q)) sum += q, ++n;
  if (n == 0) return false;
  *p_W = sum / n;
  return true;
}

void TriangulateView(AgentView& view, const CameraConfig& camera,
                     const estimator::EstimatorConfig& estimator,
                     estimator::CovarianceModel model) {
  InlineVector<estimator::CameraObservation, kMaxAgents> cams;
  if (view.ego.has_data && HasDetection(view.ego.record))
    cams.push_back(CameraObservationFromRecord(view.ego.record, camera));
  for (int m = 0; m < view.num_agents - 1; ++m) {
    const HeldRecord& h = view.mates[m];
    if (h.has_data && HasDetection(h.record)) cams.push_back(CameraObservationFromRecord(h.record, camera));
  }
  view.tri_rays = static_cast<int>(cams.size());
  view.tri = estimator::Triangulate(
      std::span<const estimator::CameraObservation>(cams.data(), cams.size()), estimator, model);
}

// The nearest_mate block (observation.h) from the held records of ego and teammates.
static float* WriteNearestMate(const AgentView& view, const AgentConfig& agent,
                               const ObservationConfig& config, float* o) {
  const AgentRecord& e = view.ego.record;
  const Eigen::Vector3d p_i(e.p_W[0], e.p_W[1], e.p_W[2]);
  const AgentRecord* nearest = nullptr;
  double best = 0.0;
  for (int m = 0; m < view.num_agents - 1; ++m) {
    const HeldRecord& h = view.mates[m];
    if (!h.has_data) continue;
    const double d =
        (Eigen::Vector3d(h.record.p_W[0], h.record.p_W[1], h.record.p_W[2]) - p_i).norm();
    if (!nearest || d < best) {
      nearest = &h.record;
      best = d;
    }
  }
  if (!nearest) {
    for (int k = 0; k < kNearestMateDim; ++k) *o++ = 0.0f;
    return o;
  }
  const DynamicsConfig& dyn = agent.dynamics;
  const Eigen::Vector3d rel =
      Eigen::Vector3d(nearest->p_W[0], nearest->p_W[1], nearest->p_W[2]) - p_i;
  const Eigen::Vector3d dir = best > 1e-9 ? Eigen::Vector3d(rel / best) : Eigen::Vector3d::Zero();
  *o++ = 1.0f;
  for (int k = 0; k < 3; ++k) *o++ = F(dir[k]);
  *o++ = F(std::min(best / config.nearest_mate_scale_m, 1.0));
  *o++ = F((nearest->v_W[0] - e.v_W[0]) / dyn.vel_xy_scale);
  *o++ = F((nearest->v_W[1] - e.v_W[1]) / dyn.vel_xy_scale);
  *o++ = F((nearest->v_W[2] - e.v_W[2]) / dyn.vel_z_scale);
  return o;
}

std::vector<ObsBlock> FrameLayout(int num_agents, const ObservationConfig& config) {
  std::vector<ObsBlock> blocks;
  blocks.push_back({"ego_state", kEgoDim});
  blocks.push_back({"ego_detection", kDetDim});
  for (int m = 0; m < num_agents - 1; ++m)
    blocks.push_back({"mate" + std::to_string(m), kMateBaseDim + (config.use_aoi ? 1 : 0)});
  blocks.push_back(
      {config.monocular_fallback ? "triangulation_or_monocular" : "triangulation", kTriDim});
  if (config.use_track) blocks.push_back({"track", kTrackDim});
  if (config.nearest_mate) blocks.push_back({"nearest_mate", kNearestMateDim});
  blocks.push_back({"prev_action", static_cast<int>(kActionDim)});
  return blocks;
}

std::vector<ObsBlock> ObservationLayout(int num_agents, const ObservationConfig& config) {
  const std::vector<ObsBlock> frame = FrameLayout(num_agents, config);
  if (config.stack_k <= 1) return frame;
  std::vector<ObsBlock> blocks;
  for (int k = 0; k < config.stack_k; ++k)
    for (const auto& b : frame)
      blocks.push_back({b.name + "@t-" + std::to_string(k * config.stack_skip), b.dim});
  return blocks;
}

std::string PolicyLayoutMismatch(const std::vector<PolicyObsField>& recorded,
                                 const std::vector<ObsBlock>& expected) {
  if (recorded.empty()) return "";
  auto describe = [](const auto& blocks, std::size_t k) {
    return k < blocks.size() ? blocks[k].name + "[" + std::to_string(blocks[k].dim) + "]"
                             : std::string("nothing");
  };
  for (std::size_t k = 0; k < std::max(recorded.size(), expected.size()); ++k) {
    const std::string have = describe(recorded, k), want = describe(expected, k);
    if (have != want)
      return "observation block " + std::to_string(k) + " is " + have + " in the policy file, " +
             want + " in this configuration";
  }
  return "";
}

int FrameDim(int num_agents, const ObservationConfig& config) {
  return kEgoDim + kDetDim + (num_agents - 1) * (kMateBaseDim + (config.use_aoi ? 1 : 0)) +
         kTriDim + (config.use_track ? kTrackDim : 0) +
         (config.nearest_mate ? kNearestMateDim : 0) + static_cast<int>(kActionDim);
}

int ObservationDim(int num_agents, const ObservationConfig& config) {
  return FrameDim(num_agents, config) * config.stack_k;
}

void EncodeFrame(const AgentView& view, const AgentConfig& agent, const ObservationConfig& config,
                 const RewardConfig& reward, float* out) {
  const double L = config.position_scale_m;
  const DynamicsConfig& d = agent.dynamics;
  const AgentRecord& e = view.ego.record;
  float* o = out;
  for (int k = 0; k < 3; ++k) *o++ = F(e.p_W[k] / L);
  *o++ = F(e.v_W[0] / d.vel_xy_scale);
  *o++ = F(e.v_W[1] / d.vel_xy_scale);
  *o++ = F(e.v_W[2] / d.vel_z_scale);
  *o++ = F(std::cos(e.yaw));
  *o++ = F(std::sin(e.yaw));
  *o++ = F(e.yaw_rate / d.yaw_rate_scale);
  *o++ = F(e.pan / kPi);
  *o++ = F(e.tilt / (kPi / 2));
  *o++ = F(ZoomNorm(e.zoom, agent));
  o = WriteDetection(e, agent, reward, o);
  for (int m = 0; m < view.num_agents - 1; ++m) {
    const HeldRecord& h = view.mates[m];
    const AgentRecord& r = h.record;
    if (h.has_data) {
      for (int k = 0; k < 3; ++k) *o++ = F((r.p_W[k] - e.p_W[k]) / L);
      *o++ = F(r.v_W[0] / d.vel_xy_scale);
      *o++ = F(r.v_W[1] / d.vel_xy_scale);
      *o++ = F(r.v_W[2] / d.vel_z_scale);
      *o++ = F(std::cos(r.yaw));
      *o++ = F(std::sin(r.yaw));
      *o++ = F(r.pan / kPi);
      *o++ = F(r.tilt / (kPi / 2));
      *o++ = F(ZoomNorm(r.zoom, agent));
      o = WriteDetection(r, agent, reward, o);
    } else {
      for (int k = 0; k < kMateBaseDim; ++k) *o++ = 0.0f;
    }
    if (config.use_aoi) *o++ = F(std::min(h.aoi_s / config.aoi_scale_s, config.aoi_clip));
  }
  if (view.tri.valid) {
    *o++ = 1.0f;
    for (int k = 0; k < 3; ++k) *o++ = F((view.tri.p_WT[k] - e.p_W[k]) / L);
    *o++ = F(std::clamp(std::log10(std::max(view.tri.sqrt_trace, 1e-9)), -2.0, 2.0) / 2.0);
  } else if (Eigen::Vector3d p_mono; config.monocular_fallback &&
             BestTargetEstimate(view, agent, &p_mono)) {
    // Flagged 0 and at the top of the uncertainty scale: a bearing and a box-size range, not a
    // triangulation, but enough to turn the camera back to a target the agent has just lost.
    *o++ = 0.0f;
    for (int k = 0; k < 3; ++k) *o++ = F((p_mono[k] - e.p_W[k]) / L);
    *o++ = 1.0f;
  } else {
    for (int k = 0; k < kTriDim; ++k) *o++ = 0.0f;
  }
  if (config.use_track) {
    const TrackView& t = view.track;
    if (t.valid) {
      *o++ = 1.0f;
      for (int k = 0; k < 3; ++k) *o++ = F((t.p_W[k] - e.p_W[k]) / L);
      *o++ = F(t.v_W[0] / d.vel_xy_scale);
      *o++ = F(t.v_W[1] / d.vel_xy_scale);
      *o++ = F(t.v_W[2] / d.vel_z_scale);
      *o++ = F(std::clamp(std::log10(std::max(t.sigma_m, 1e-9)), -2.0, 2.0) / 2.0);
      *o++ = F(std::min(t.age_s / config.aoi_scale_s, config.aoi_clip));
    } else {
      for (int k = 0; k < kTrackDim; ++k) *o++ = 0.0f;
    }
  }
  if (config.nearest_mate) o = WriteNearestMate(view, agent, config, o);
  for (std::size_t k = 0; k < kActionDim; ++k) *o++ = F(view.prev_action[k]);
  DATRI_ASSERT(o - out == FrameDim(view.num_agents, config), "observation layout mismatch");
}

FrameStack::FrameStack(int frame_dim, int stack_k, int stack_skip)
    : frame_dim_(frame_dim),
      k_(stack_k),
      skip_(stack_skip),
      capacity_((stack_k - 1) * stack_skip + 1),
      frames_(static_cast<std::size_t>(capacity_) * frame_dim, 0.0f) {
  DATRI_ASSERT(frame_dim > 0 && stack_k >= 1 && stack_skip >= 1, "bad frame stack shape");
}

void FrameStack::Reset(const float* first) {
  for (int s = 0; s < capacity_; ++s)
    std::memcpy(&frames_[static_cast<std::size_t>(s) * frame_dim_], first,
                sizeof(float) * frame_dim_);
  head_ = 0;
}

void FrameStack::Push(const float* frame) {
  head_ = (head_ + 1) % capacity_;
  std::memcpy(&frames_[static_cast<std::size_t>(head_) * frame_dim_], frame,
              sizeof(float) * frame_dim_);
}

bool FrameStack::Restore(int head, const std::vector<float>& history) {
  if (head < 0 || head >= capacity_ || history.size() != frames_.size()) return false;
  head_ = head;
  frames_ = history;
  return true;
}

void FrameStack::Write(float* out) const {
  for (int f = 0; f < k_; ++f) {
    const int slot = ((head_ - f * skip_) % capacity_ + capacity_) % capacity_;
    std::memcpy(out + static_cast<std::size_t>(f) * frame_dim_,
                &frames_[static_cast<std::size_t>(slot) * frame_dim_], sizeof(float) * frame_dim_);
  }
}

}  // namespace datri::agents
