// Configuration of the target motion generators. World frame: see agents/core/frames.h (ENU,
// origin on the ground at the arena centre).
#pragma once

#include <yaml-cpp/yaml.h>

#include <string>
#include <string_view>

namespace datri::target {

enum class MotionType {
  kStationary,        // "stationary": hovers at its spawn point
  kConstantVelocity,  // "constant_velocity": straight flight, reflecting at the arena bounds
  kRandomWaypoints,   // "random_waypoints": flies at `speed` to uniformly drawn waypoints
  kEvasive,           // "evasive": random acceleration bursts, speed capped
  kLissajous,         // "lissajous": closed Lissajous curve (figure-8 with a 1:2 period ratio)
};

// Parses the YAML spelling above; throws datri::ConfigError(field, ...) otherwise.
MotionType ParseMotionType(std::string_view text, std::string_view field = "motion");
const char* MotionTypeName(MotionType type);

struct TargetConfig {
  MotionType motion = MotionType::kConstantVelocity;
  double speed = 5.0;              // nominal speed [m/s], [0, 100]; unused by lissajous
  double arena_half_size = 100.0;  // arena is [-h, h]^2 horizontally [m], (0, 1e5]
  double altitude_min = 10.0;      // altitude band [m], [0, altitude_max]
  double altitude_max = 80.0;      // [m], [altitude_min, 1e4]
  double spawn_half_size = 50.0;   // spawn x, y uniform in [-s, s] [m], [0, arena_half_size]

  // Evasive: bursts start after exponential gaps, last an exponential time, and push with a
  // constant acceleration in a uniformly random direction. Speed is capped at
  // evasive_speed_cap_factor * speed.
  double burst_accel = 6.0;               // [m/s^2], [0, 100]
  double burst_duration_mean_s = 0.8;     // [s], (0, 100]
  double burst_interval_mean_s = 2.0;     // mean gap between bursts [s], (0, 1000]
  double evasive_speed_cap_factor = 1.6;  // [-], [1, 10]

  // Lissajous: p = c + (A_xy sin(2 pi t/T_x + phi_x), A_xy sin(2 pi t/T_y + phi_y),
  //                     A_z sin(2 pi t/T_z + phi_z)), c and phi random per episode.
  double lissajous_amplitude_xy = 40.0;  // [m], [0, arena_half_size]
  double lissajous_amplitude_z = 10.0;   // [m], [0, (altitude_max - altitude_min)/2]
  double lissajous_period_x_s = 80.0;    // [s], (0, 1e5]
  double lissajous_period_y_s = 40.0;    // [s], (0, 1e5]
  double lissajous_period_z_s = 60.0;    // [s], (0, 1e5]
};

// Throws datri::ConfigError naming "<path>.<field>".
void Validate(const TargetConfig& config, std::string_view path = "target");

// Starts from the defaults, overwrites the keys present, rejects unknown keys, validates.
TargetConfig LoadTargetConfig(const YAML::Node& node, std::string_view path = "target");

}  // namespace datri::target
