// Target motion generators: a value type (no virtual calls, no heap) so the vectorized
// simulator can hold one per world in a flat buffer.
//
// Conventions for Step(dt):
//  - kinematic modes (stationary, constant_velocity, random_waypoints, evasive) first update
//    the velocity (reflection at a bound, a new waypoint, a burst, the speed cap) and then
//    move: p_{k+1} = p_k + v_{k+1} dt. So (p_{k+1} - p_k)/dt equals the reported velocity.
//    Reflection flips a velocity component when the next move would leave the arena
//    [-h, h]^2 x [altitude_min, altitude_max], so the target never leaves it.
//  - lissajous is sampled analytically: p(tau), v(tau) = dp/dt with tau the scaled time.
// The curriculum's motion_level in [0, 1] multiplies every speed (and the evasive burst
// acceleration, and the Lissajous time rate): level 0 is a stationary target.
// Step neither allocates, throws nor logs.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>

#include "agents/core/base/rng.h"
#include "target/core/config.h"

namespace datri::target {

inline constexpr std::size_t kTargetStateDim = 6;

struct TargetState {
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();  // [m]
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();  // [m/s]

  std::array<double, kTargetStateDim> ToArray() const {
    return {p_W.x(), p_W.y(), p_W.z(), v_W.x(), v_W.y(), v_W.z()};
  }
  static TargetState FromArray(const std::array<double, kTargetStateDim>& a) {
    TargetState s;
    s.p_W = {a[0], a[1], a[2]};
    s.v_W = {a[3], a[4], a[5]};
    return s;
  }
};

class TargetMotion {
 public:
  // Copies the configuration; throws datri::ConfigError if it is invalid (see Validate).
  explicit TargetMotion(const TargetConfig& config = TargetConfig());

  // Starts an episode. The motion keeps its own generator, seeded from `seed` or from one
  // draw of `rng`. motion_level is clamped to [0, 1].
  void Reset(std::uint64_t seed, double motion_level);
  void Reset(Rng& rng, double motion_level);

  // Advances by dt > 0.
  void Step(double dt);

  const TargetState& state() const { return state_; }
  const TargetConfig& config() const { return config_; }
  double time() const { return time_; }            // since Reset [s]
  double speed_scale() const { return speed_scale_; }

  // Upper bound of the speed this motion can reach at its current motion level [m/s]:
  // speed (constant_velocity, random_waypoints), the cap (evasive),
  // sqrt(sum_i (A_i 2 pi / T_i)^2) (lissajous), 0 (stationary); all times the level.
  double MaxSpeed() const;

 private:
  void Start();
  Eigen::Vector3d UniformInArena();
  Eigen::Vector3d RandomUnit();
  void ReflectAndMove(double dt);
  void Lissajous();

  TargetConfig config_;
  Rng rng_;
  TargetState state_;
  double speed_scale_ = 0.0;
  double time_ = 0.0;
  // random_waypoints
  Eigen::Vector3d waypoint_ = Eigen::Vector3d::Zero();
  // evasive
  Eigen::Vector3d burst_accel_W_ = Eigen::Vector3d::Zero();
  double burst_left_s_ = 0.0;
  double next_burst_in_s_ = 0.0;
  // lissajous
  Eigen::Vector3d centre_W_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d phase_ = Eigen::Vector3d::Zero();
  double tau_ = 0.0;  // scaled time [s]
};

}  // namespace datri::target
