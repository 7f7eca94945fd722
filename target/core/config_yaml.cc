#include <string>

#include "agents/core/base/config_error.h"
#include "agents/core/base/yaml_util.h"
#include "target/core/config.h"

namespace datri::target {

MotionType ParseMotionType(std::string_view text, std::string_view field) {
  if (text == "stationary") return MotionType::kStationary;
  if (text == "constant_velocity") return MotionType::kConstantVelocity;
  if (text == "random_waypoints") return MotionType::kRandomWaypoints;
  if (text == "evasive") return MotionType::kEvasive;
  if (text == "lissajous") return MotionType::kLissajous;
  throw ConfigError(field, "unknown motion type '" + std::string(text) +
                               "' (expected stationary, constant_velocity, random_waypoints, "
                               "evasive or lissajous)");
}

const char* MotionTypeName(MotionType type) {
  switch (type) {
    case MotionType::kStationary: return "stationary";
    case MotionType::kConstantVelocity: return "constant_velocity";
    case MotionType::kRandomWaypoints: return "random_waypoints";
    case MotionType::kEvasive: return "evasive";
    case MotionType::kLissajous: return "lissajous";
  }
  return "unknown";
}

void Validate(const TargetConfig& c, std::string_view p) {
  auto f = [&](std::string_view key) { return JoinPath(p, key); };
  CheckRange(f("speed"), c.speed, 0.0, 100.0);
  CheckAbove(f("arena_half_size"), c.arena_half_size, 0.0, 1e5);
  CheckRange(f("altitude_min"), c.altitude_min, 0.0, 1e4);
  CheckRange(f("altitude_max"), c.altitude_max, 0.0, 1e4);
  CheckOrdered(f("altitude_min"), c.altitude_min, c.altitude_max);
  CheckRange(f("spawn_half_size"), c.spawn_half_size, 0.0, c.arena_half_size);
  CheckRange(f("burst_accel"), c.burst_accel, 0.0, 100.0);
  CheckAbove(f("burst_duration_mean_s"), c.burst_duration_mean_s, 0.0, 100.0);
  CheckAbove(f("burst_interval_mean_s"), c.burst_interval_mean_s, 0.0, 1000.0);
  CheckRange(f("evasive_speed_cap_factor"), c.evasive_speed_cap_factor, 1.0, 10.0);
  CheckRange(f("lissajous_amplitude_xy"), c.lissajous_amplitude_xy, 0.0, c.arena_half_size);
  CheckRange(f("lissajous_amplitude_z"), c.lissajous_amplitude_z, 0.0,
             0.5 * (c.altitude_max - c.altitude_min));
  CheckAbove(f("lissajous_period_x_s"), c.lissajous_period_x_s, 0.0, 1e5);
  CheckAbove(f("lissajous_period_y_s"), c.lissajous_period_y_s, 0.0, 1e5);
  CheckAbove(f("lissajous_period_z_s"), c.lissajous_period_z_s, 0.0, 1e5);
}

TargetConfig LoadTargetConfig(const YAML::Node& n, std::string_view p) {
  TargetConfig c;
  RejectUnknownKeys(n, p,
                    {"motion", "speed", "arena_half_size", "altitude_min", "altitude_max",
                     "spawn_half_size", "burst_accel", "burst_duration_mean_s",
                     "burst_interval_mean_s", "evasive_speed_cap_factor",
                     "lissajous_amplitude_xy", "lissajous_amplitude_z", "lissajous_period_x_s",
                     "lissajous_period_y_s", "lissajous_period_z_s"});
  if (!n) return c;
  std::string motion = MotionTypeName(c.motion);
  ReadField(n, "motion", p, motion);
  c.motion = ParseMotionType(motion, JoinPath(p, "motion"));
  ReadField(n, "speed", p, c.speed);
  ReadField(n, "arena_half_size", p, c.arena_half_size);
  ReadField(n, "altitude_min", p, c.altitude_min);
  ReadField(n, "altitude_max", p, c.altitude_max);
  ReadField(n, "spawn_half_size", p, c.spawn_half_size);
  ReadField(n, "burst_accel", p, c.burst_accel);
  ReadField(n, "burst_duration_mean_s", p, c.burst_duration_mean_s);
  ReadField(n, "burst_interval_mean_s", p, c.burst_interval_mean_s);
  ReadField(n, "evasive_speed_cap_factor", p, c.evasive_speed_cap_factor);
  ReadField(n, "lissajous_amplitude_xy", p, c.lissajous_amplitude_xy);
  ReadField(n, "lissajous_amplitude_z", p, c.lissajous_amplitude_z);
  ReadField(n, "lissajous_period_x_s", p, c.lissajous_period_x_s);
  ReadField(n, "lissajous_period_y_s", p, c.lissajous_period_y_s);
  ReadField(n, "lissajous_period_z_s", p, c.lissajous_period_z_s);
  Validate(c, p);
  return c;
}

}  // namespace datri::target
