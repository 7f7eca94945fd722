#include "agents/world/global_state.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include "agents/core/base/assert.h"
#include "agents/core/frames.h"

namespace datri::world {

namespace {
float F(double x) { return static_cast<float>(x); }
}  // namespace

int GlobalStateDim(int c) { return kTrueAgentDim * c + 6 + 5 + 1 + (c - 1); }

void EncodeTrueAgent(const EnvConfig& c, const agents::AgentState& s,
                     const agents::Detection& det, float* out) {
  constexpr double kPi = std::numbers::pi;
  const double L = c.observation.position_scale_m;
  const agents::DynamicsConfig& d = c.agent.dynamics;
  const double zspan = std::max(c.agent.zoom.z_max - 1.0, 1e-9);
  float* o = out;
  for (int k = 0; k < 3; ++k) *o++ = F(s.p_W[k] / L);
  *o++ = F(s.v_W.x() / d.vel_xy_scale);
  *o++ = F(s.v_W.y() / d.vel_xy_scale);
  *o++ = F(s.v_W.z() / d.vel_z_scale);
  const double yaw = agents::YawFromQuat(s.q_WB);
  *o++ = F(std::cos(yaw));
  *o++ = F(std::sin(yaw));
  *o++ = F(s.pan / kPi);
  *o++ = F(s.tilt / (kPi / 2));
  *o++ = F((s.zoom - 1.0) / zspan);
  *o++ = det.valid ? 1.0f : 0.0f;
  *o++ = F(det.valid ? 2.0 * det.u / c.agent.camera.width_px - 1.0 : 0.0);
  *o++ = F(det.valid ? 2.0 * det.v / c.agent.camera.height_px - 1.0 : 0.0);
  *o++ = F(det.valid ? std::clamp(std::log(std::max(det.w_px, 1e-3) / c.reward.box_ref_px),
                                  -3.0, 3.0) / 3.0
                     : 0.0);
  DATRI_ASSERT(o - out == kTrueAgentDim, "agent block layout mismatch");
}

void EncodeGlobalStateFromBlocks(const EnvConfig& c, int self, const float* blocks,
                                 const agents::AgentState* agents,
                                 const target::TargetState& target, const agents::AgentView& v,
                                 double elapsed_fraction, float* out) {
  const int n = c.num_agents;
  const double L = c.observation.position_scale_m;
  float* o = out;
  for (int m = 0; m < n; ++m) {
    const int a = m == 0 ? self : agents::MateId(self, m - 1);
    o = std::copy_n(blocks + a * kTrueAgentDim, kTrueAgentDim, o);
  }
  for (int k = 0; k < 3; ++k) *o++ = F(target.p_W[k] / L);
  for (int k = 0; k < 3; ++k) *o++ = F(target.v_W[k] / 6.0);
  *o++ = v.tri.valid ? 1.0f : 0.0f;
  for (int k = 0; k < 3; ++k) *o++ = F(v.tri.valid ? (v.tri.p_WT[k] - agents[self].p_W[k]) / L : 0.0);
  *o++ = F(v.tri.valid ? std::clamp(std::log10(std::max(v.tri.sqrt_trace, 1e-9)), -2.0, 2.0) / 2.0
                       : 0.0);
  *o++ = F(elapsed_fraction);
  for (int m = 0; m < n - 1; ++m)
    *o++ = F(std::min(v.mates[m].aoi_s / c.observation.aoi_scale_s, c.observation.aoi_clip));
  DATRI_ASSERT(o - out == GlobalStateDim(n), "global state layout mismatch");
}

void EncodeGlobalState(const EnvConfig& c, int self, const agents::AgentState* agents,
                       const agents::Detection* detections, const target::TargetState& target,
                       const agents::AgentView& v, double elapsed_fraction, float* out) {
  std::array<float, kTrueAgentDim * agents::kMaxAgents> blocks;
  for (int a = 0; a < c.num_agents; ++a)
    EncodeTrueAgent(c, agents[a], detections[a], blocks.data() + a * kTrueAgentDim);
  EncodeGlobalStateFromBlocks(c, self, blocks.data(), agents, target, v, elapsed_fraction, out);
}

}  // namespace datri::world
