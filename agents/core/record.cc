#include "agents/core/record.h"

#include <algorithm>

#include <Eigen/Geometry>

#include "agents/core/frames.h"

namespace datri::agents {

AgentRecord MakeRecord(const AgentState& state, const Detection& detection) {
  return MakeRecord(state, detection, YawFromQuat(state.q_WB));
}

AgentRecord MakeRecord(const AgentState& state, const Detection& detection, double yaw) {
  AgentRecord r;
  for (int k = 0; k < 3; ++k) {
    r.p_W[k] = state.p_W[k];
    r.v_W[k] = state.v_W[k];
  }
  r.yaw = yaw;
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

RecordNoise RecordNoiseFromSigmas(const estimator::NoiseSigmas& sigma, double velocity_mps,
                                  const CameraConfig& camera) {
  RecordNoise n;
  n.position_m = sigma.position;
  n.velocity_mps = velocity_mps;
  n.attitude_rad = sigma.attitude;
  n.gimbal_rad = sigma.gimbal;
  n.zoom_fraction = sigma.focal_fraction;
  n.f0_px = FocalLength0Px(camera);
  n.zoom_offset = sigma.focal / n.f0_px;  // f = zoom * f0, so df = f0 * dzoom
  n.principal_px = sigma.principal;
  n.pixel_px = sigma.pixel;
  n.cx_px = PrincipalX(camera);
  n.cy_px = PrincipalY(camera);
  return n;
}

namespace {

// Rotation by the rotation vector w (axis times angle), by Rodrigues' formula.
Eigen::Matrix3d ExpRotation(const Eigen::Vector3d& w) {
  const double angle = w.norm();
  if (angle == 0.0) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(angle, w / angle).toRotationMatrix();
}

}  // namespace

void AddRecordNoise(const AgentRecord& clean, AgentRecord& noisy, const RecordNoise& noise,
                    double s_noise, const PoseNoiseUnits& pose, Rng& rng) {
  noisy = clean;
  // A fixed number of draws per call keeps every world's random stream independent of state.
  for (int k = 0; k < 3; ++k) noisy.p_W[k] += s_noise * noise.position_m * pose.position[k];
  for (int k = 0; k < 3; ++k) noisy.v_W[k] += s_noise * noise.velocity_mps * rng.Normal();
  Eigen::Vector3d w_W;  // attitude error, a rotation vector in world (isotropic)
  for (int k = 0; k < 3; ++k) w_W[k] = s_noise * noise.attitude_rad * pose.attitude[k];
  noisy.yaw_rate += s_noise * noise.yaw_rate_radps * rng.Normal();
  noisy.pan += s_noise * noise.gimbal_rad * pose.pan;
  noisy.tilt += s_noise * noise.gimbal_rad * pose.tilt;
  const double focal_rel = s_noise * noise.zoom_fraction * rng.Normal();
  const double focal_off = s_noise * noise.zoom_offset * rng.Normal();
  const double dcx = s_noise * noise.principal_px * rng.Normal();
  const double dcy = s_noise * noise.principal_px * rng.Normal();
  const double du = s_noise * noise.pixel_px * rng.Normal();
  const double dv = s_noise * noise.pixel_px * rng.Normal();
  const double box_rel = s_noise * noise.box_fraction * rng.Normal();

  noisy.yaw = WrapAngle(clean.yaw + w_W.z());
  noisy.zoom = clean.zoom * (1.0 + focal_rel) + focal_off;
  if (!HasDetection(clean)) return;
  // A box never shrinks to nothing: the detector reports at least a pixel.
  noisy.box_px = std::max(1.0, clean.box_px * (1.0 + box_rel));
  // The pixel the true camera reports: its principal point is offset, and the detector adds
  // its own noise.
  const double u_obs = clean.u + dcx + du;
  const double v_obs = clean.v + dcy + dv;
  noisy.u = u_obs;
  noisy.v = v_obs;
  const double f = noise.f0_px * noisy.zoom;
  if (w_W.x() == 0.0 && w_W.y() == 0.0) return;
  if (!(f > 0.0)) return;  // an absurd focal error: the estimator rejects the record anyway
  // The reported camera is R_rep = Exp(w_W) R_g (R_g: true heading, reported gimbal angles);
  // the receiver rebuilds R_recv = Rz(w_z) R_g from yaw, pan and tilt. The pixel whose ray in
  // R_recv is the ray of the observed pixel in R_rep carries the roll and pitch part exactly.
  const Eigen::Matrix3d r_g = RWCFromYawPanTilt(clean.yaw, noisy.pan, noisy.tilt);
  const Eigen::Matrix3d r_recv_rep = r_g.transpose() * RotZ(-w_W.z()) * ExpRotation(w_W) * r_g;
  const Eigen::Vector3d ray =
      r_recv_rep * Eigen::Vector3d((u_obs - noise.cx_px) / f, (v_obs - noise.cy_px) / f, 1.0);
  if (!(ray.z() > 0.0)) return;
  noisy.u = f * ray.x() / ray.z() + noise.cx_px;
  noisy.v = f * ray.y() / ray.z() + noise.cy_px;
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
