#include "target/core/target_motion.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace datri::target {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr double kMaxClimbAngle = 0.2;  // constant_velocity initial climb angle bound [rad]

}  // namespace

TargetMotion::TargetMotion(const TargetConfig& config) : config_(config) { Validate(config_); }

void TargetMotion::Reset(std::uint64_t seed, double motion_level) {
  rng_.Seed(seed);
  speed_scale_ = std::isfinite(motion_level) ? std::clamp(motion_level, 0.0, 1.0) : 0.0;
  Start();
}

void TargetMotion::Reset(Rng& rng, double motion_level) { Reset(rng(), motion_level); }

Eigen::Vector3d TargetMotion::UniformInArena() {
  const double h = config_.arena_half_size;
  const double x = rng_.Uniform(-h, h);
  const double y = rng_.Uniform(-h, h);
  const double z = rng_.Uniform(config_.altitude_min, config_.altitude_max);
  return {x, y, z};
}

Eigen::Vector3d TargetMotion::RandomUnit() {
  for (int i = 0; i < 16; ++i) {
    const double x = rng_.Normal(), y = rng_.Normal(), z = rng_.Normal();
    const Eigen::Vector3d d(x, y, z);
    const double n = d.norm();
    if (n > 1e-9) return d / n;
  }
  return Eigen::Vector3d::UnitX();
}

double TargetMotion::MaxSpeed() const {
  const TargetConfig& c = config_;
  switch (c.motion) {
    case MotionType::kStationary: return 0.0;
    case MotionType::kConstantVelocity:
    case MotionType::kRandomWaypoints: return speed_scale_ * c.speed;
    case MotionType::kEvasive: return speed_scale_ * c.speed * c.evasive_speed_cap_factor;
    case MotionType::kLissajous: {
      const double vx = c.lissajous_amplitude_xy * kTwoPi / c.lissajous_period_x_s;
      const double vy = c.lissajous_amplitude_xy * kTwoPi / c.lissajous_period_y_s;
      const double vz = c.lissajous_amplitude_z * kTwoPi / c.lissajous_period_z_s;
      return speed_scale_ * std::sqrt(vx * vx + vy * vy + vz * vz);
    }
  }
  return 0.0;
}

void TargetMotion::Start() {
  const TargetConfig& c = config_;
  time_ = 0.0;
  tau_ = 0.0;
  burst_left_s_ = 0.0;
  burst_accel_W_.setZero();
  const double s = c.spawn_half_size;
  const double sx = rng_.Uniform(-s, s);
  const double sy = rng_.Uniform(-s, s);
  const double sz = rng_.Uniform(c.altitude_min, c.altitude_max);
  state_.p_W = {sx, sy, sz};
  state_.v_W.setZero();
  const double speed = speed_scale_ * c.speed;
  switch (c.motion) {
    case MotionType::kStationary: break;
    case MotionType::kConstantVelocity:
    case MotionType::kEvasive: {
      const double heading = rng_.Uniform(-std::numbers::pi, std::numbers::pi);
      const double climb = rng_.Uniform(-kMaxClimbAngle, kMaxClimbAngle);
      state_.v_W = speed * Eigen::Vector3d(std::cos(climb) * std::cos(heading),
                                           std::cos(climb) * std::sin(heading), std::sin(climb));
      next_burst_in_s_ = rng_.Exponential(c.burst_interval_mean_s);
      break;
    }
    case MotionType::kRandomWaypoints: {
      waypoint_ = UniformInArena();
      const Eigen::Vector3d d = waypoint_ - state_.p_W;
      if (d.norm() > 1e-9) state_.v_W = speed * d / d.norm();
      break;
    }
    case MotionType::kLissajous: {
      const double mx = c.arena_half_size - c.lissajous_amplitude_xy;
      const double cx = rng_.Uniform(-mx, mx);
      const double cy = rng_.Uniform(-mx, mx);
      const double cz = rng_.Uniform(c.altitude_min + c.lissajous_amplitude_z,
                                     c.altitude_max - c.lissajous_amplitude_z);
      centre_W_ = {cx, cy, cz};
      const double px = rng_.Uniform(0.0, kTwoPi);
      const double py = rng_.Uniform(0.0, kTwoPi);
      const double pz = rng_.Uniform(0.0, kTwoPi);
      phase_ = {px, py, pz};
      Lissajous();
      break;
    }
  }
}

void TargetMotion::Lissajous() {
  const TargetConfig& c = config_;
  const Eigen::Vector3d amp(c.lissajous_amplitude_xy, c.lissajous_amplitude_xy,
                            c.lissajous_amplitude_z);
  const Eigen::Vector3d omega(kTwoPi / c.lissajous_period_x_s, kTwoPi / c.lissajous_period_y_s,
                              kTwoPi / c.lissajous_period_z_s);
  for (int i = 0; i < 3; ++i) {
    const double arg = omega[i] * tau_ + phase_[i];
    state_.p_W[i] = centre_W_[i] + amp[i] * std::sin(arg);
    state_.v_W[i] = speed_scale_ * amp[i] * omega[i] * std::cos(arg);
  }
}

void TargetMotion::ReflectAndMove(double dt) {
  const double lo[3] = {-config_.arena_half_size, -config_.arena_half_size, config_.altitude_min};
  const double hi[3] = {config_.arena_half_size, config_.arena_half_size, config_.altitude_max};
  for (int i = 0; i < 3; ++i) {
    const double next = state_.p_W[i] + state_.v_W[i] * dt;
    if ((next > hi[i] && state_.v_W[i] > 0) || (next < lo[i] && state_.v_W[i] < 0))
      state_.v_W[i] = -state_.v_W[i];
    // The clamp only acts if a single step is longer than the band is wide.
    state_.p_W[i] = std::clamp(state_.p_W[i] + state_.v_W[i] * dt, lo[i], hi[i]);
  }
}

void TargetMotion::Step(double dt) {
  time_ += dt;
  const TargetConfig& c = config_;
  switch (c.motion) {
    case MotionType::kStationary: return;
    case MotionType::kConstantVelocity: ReflectAndMove(dt); return;
    case MotionType::kRandomWaypoints: {
      const double speed = speed_scale_ * c.speed;
      if (speed <= 0.0) return;
      // Pick the next waypoint when the current one is within one step.
      for (int i = 0; i < 8 && (waypoint_ - state_.p_W).norm() <= speed * dt; ++i)
        waypoint_ = UniformInArena();
      const Eigen::Vector3d d = waypoint_ - state_.p_W;
      const double n = d.norm();
      state_.v_W = n > 1e-9 ? Eigen::Vector3d(speed * d / n) : Eigen::Vector3d::Zero();
      ReflectAndMove(dt);  // never reflects: the box is convex and both ends are inside
      return;
    }
    case MotionType::kEvasive: {
      if (burst_left_s_ > 0.0) {
        state_.v_W += burst_accel_W_ * dt;
        burst_left_s_ -= dt;
        if (burst_left_s_ <= 0.0) next_burst_in_s_ = rng_.Exponential(c.burst_interval_mean_s);
      } else {
        next_burst_in_s_ -= dt;
        if (next_burst_in_s_ <= 0.0) {
          burst_accel_W_ = speed_scale_ * c.burst_accel * RandomUnit();
          burst_left_s_ = rng_.Exponential(c.burst_duration_mean_s);
        }
      }
      const double cap = speed_scale_ * c.speed * c.evasive_speed_cap_factor;
      const double v = state_.v_W.norm();
      if (v > cap) state_.v_W *= (v > 0.0 ? cap / v : 0.0);
      ReflectAndMove(dt);
      return;
    }
    case MotionType::kLissajous:
      tau_ += speed_scale_ * dt;
      Lissajous();
      return;
  }
}

}  // namespace datri::target
