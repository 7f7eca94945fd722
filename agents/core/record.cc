#include "agents/core/record.h"

#include "agents/core/frames.h"

namespace datri::agents {

AgentRecord MakeRecord(const AgentState& state, const Detection& detection) {
  AgentRecord r;
  for (int k = 0; k < 3; ++k) {
    r.p_W[k] = state.p_W[k];
    r.v_W[k] = state.v_W[k];
  }
  r.yaw = YawFromQuat(state.q_WB);
  r.yaw_rate = state.omega_B.z();
  r.pan = state.pan;
  r.tilt = state.tilt;
  r.zoom = state.zoom;
  r.det_valid = detection.valid ? 1.0 : 0.0;
  r.u = detection.valid ? detection.u : 0.0;
  r.v = detection.valid ? detection.v : 0.0;
  r.box_px = detection.valid ? detection.w_px : 0.0;
  r.miss_drawn = detection.miss_drawn ? 1.0 : 0.0;
  return r;
}

RecordNoise RecordNoiseFromSigmas(const estimator::NoiseSigmas& sigma, double velocity_mps) {
  RecordNoise n;
  n.position_m = sigma.position;
  n.velocity_mps = velocity_mps;
  n.yaw_rad = sigma.attitude;
  n.gimbal_rad = sigma.gimbal;
  n.zoom_fraction = sigma.focal_fraction;
  n.pixel_px = sigma.pixel;
  return n;
}

void AddRecordNoise(const AgentRecord& clean, AgentRecord& noisy, const RecordNoise& noise,
                    double s_noise, Rng& rng) {
  noisy = clean;
  // A fixed number of draws per call keeps every world's random stream independent of state.
  for (int k = 0; k < 3; ++k) noisy.p_W[k] += s_noise * noise.position_m * rng.Normal();
  for (int k = 0; k < 3; ++k) noisy.v_W[k] += s_noise * noise.velocity_mps * rng.Normal();
  noisy.yaw = WrapAngle(noisy.yaw + s_noise * noise.yaw_rad * rng.Normal());
  noisy.yaw_rate += s_noise * noise.yaw_rate_radps * rng.Normal();
  noisy.pan += s_noise * noise.gimbal_rad * rng.Normal();
  noisy.tilt += s_noise * noise.gimbal_rad * rng.Normal();
  noisy.zoom *= 1.0 + s_noise * noise.zoom_fraction * rng.Normal();
  const double du = s_noise * noise.pixel_px * rng.Normal();
  const double dv = s_noise * noise.pixel_px * rng.Normal();
  if (HasDetection(clean)) {
    noisy.u += du;
    noisy.v += dv;
  }
}

estimator::CameraObservation CameraObservationFromRecord(const AgentRecord& r,
                                                         const CameraConfig& camera) {
  estimator::CameraObservation c;
  c.p_WC = Eigen::Vector3d(r.p_W[0], r.p_W[1], r.p_W[2]);
  c.R_WC = RWCFromYawPanTilt(r.yaw, r.pan, r.tilt);
  const Intrinsics k = IntrinsicsAtZoom(camera, r.zoom);
  c.fx = k.fx;
  c.fy = k.fy;
  c.cx = k.cx;
  c.cy = k.cy;
  c.uv = Eigen::Vector2d(r.u, r.v);
  return c;
}

}  // namespace datri::agents
