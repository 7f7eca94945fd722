#include "agents/core/dynamics.h"

#include <algorithm>
#include <cmath>

#include "agents/core/frames.h"

namespace datri::agents {

DynamicsParams NominalDynamicsParams(const AgentConfig& c) {
  DynamicsParams p;
  p.time_constant = c.dynamics.velocity_time_constant_s;
  p.accel_limit = c.dynamics.accel_limit;
  p.action_scale = {c.dynamics.vel_xy_scale,   c.dynamics.vel_xy_scale,
                    c.dynamics.vel_z_scale,    c.dynamics.yaw_rate_scale,
                    c.dynamics.pan_rate_scale, c.dynamics.tilt_rate_scale,
                    c.dynamics.zoom_rate_scale};
  p.gimbal_rate_limit = c.gimbal.rate_limit;
  p.pan_limit = DegToRad(c.gimbal.pan_limit_deg);
  p.tilt_min = DegToRad(c.gimbal.tilt_min_deg);
  p.tilt_max = DegToRad(c.gimbal.tilt_max_deg);
  p.zoom_max = c.zoom.z_max;
  p.altitude_floor = c.dynamics.altitude_floor_m;
  return p;
}

namespace {

double ScaleDraw(double lo, double hi, double level, Rng& rng) {
  const double a = 1.0 + level * (lo - 1.0);
  const double b = 1.0 + level * (hi - 1.0);
  return rng.Uniform(a, b);
}

}  // namespace

DynamicsParams SampleDynamicsParams(const AgentConfig& c, double level, Rng& rng) {
  level = std::isfinite(level) ? std::clamp(level, 0.0, 1.0) : 0.0;
  const RandomizationConfig& r = c.randomization;
  DynamicsParams p = NominalDynamicsParams(c);
  p.time_constant *= ScaleDraw(r.time_constant_scale_min, r.time_constant_scale_max, level, rng);
  p.accel_limit *= ScaleDraw(r.accel_limit_scale_min, r.accel_limit_scale_max, level, rng);
  for (double& s : p.action_scale) s *= ScaleDraw(r.action_scale_min, r.action_scale_max, level, rng);
  return p;
}

bool SanitizeAction(Action& action) {
  bool finite = true;
  for (double& a : action) {
    if (!std::isfinite(a)) {
      a = 0.0;
      finite = false;
    } else {
      a = std::clamp(a, -1.0, 1.0);
    }
  }
  return finite;
}

int Step(AgentState& s, const Action& action, const DynamicsParams& prm, double dt) {
  Action a = action;
  int non_finite = 0;
  for (double x : a) non_finite += std::isfinite(x) ? 0 : 1;
  SanitizeAction(a);
  const auto& k = prm.action_scale;

  // Velocity: first-order tracking with an acceleration-norm limit.
  Eigen::Vector3d v_cmd(k[kActVx] * a[kActVx], k[kActVy] * a[kActVy], k[kActVz] * a[kActVz]);
  if (prm.altitude_floor > 0.0) {
    // Proportional guard with a 2 s time constant: with the velocity lag tau the approach has
    // the damping ratio 1/(2 sqrt(0.5 tau)), 1.29 at the nominal 0.3 s and 1.05 at the slowest
    // randomised 0.45 s, so the vehicle settles onto the floor without passing through it.
    constexpr double kFloorGainPerS = 0.5;
    v_cmd.z() = std::max(v_cmd.z(), kFloorGainPerS * (prm.altitude_floor - s.p_W.z()));
  }
  const Eigen::Vector3d v_old = s.v_W;
  Eigen::Vector3d dv = (v_cmd - v_old) * (1.0 - std::exp(-dt / prm.time_constant));
  const double dv_max = prm.accel_limit * dt;
  const double dv_norm = dv.norm();
  if (dv_norm > dv_max) dv *= dv_max / dv_norm;
  s.v_W = v_old + dv;
  s.p_W += 0.5 * (v_old + s.v_W) * dt;

  // Yaw: the vehicle stays level.
  const double yaw_rate = k[kActYawRate] * a[kActYawRate];
  const double yaw = WrapAngle(YawFromQuat(s.q_WB) + yaw_rate * dt);
  s.q_WB = QuatFromYaw(yaw);
  s.omega_B = Eigen::Vector3d(0.0, 0.0, yaw_rate);

  // Gimbal and zoom.
  const double pan_rate =
      std::clamp(k[kActPanRate] * a[kActPanRate], -prm.gimbal_rate_limit, prm.gimbal_rate_limit);
  const double tilt_rate = std::clamp(k[kActTiltRate] * a[kActTiltRate], -prm.gimbal_rate_limit,
                                      prm.gimbal_rate_limit);
  s.pan = std::clamp(s.pan + pan_rate * dt, -prm.pan_limit, prm.pan_limit);
  s.tilt = std::clamp(s.tilt + tilt_rate * dt, prm.tilt_min, prm.tilt_max);
  s.zoom = std::clamp(s.zoom + k[kActZoomRate] * a[kActZoomRate] * dt, 1.0, prm.zoom_max);
  return non_finite;
}

}  // namespace datri::agents
