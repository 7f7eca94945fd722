#include <cmath>
#include <string>

#include "agents/core/base/config_error.h"
#include "agents/core/base/yaml_util.h"
#include "agents/core/config.h"
#include "agents/core/frames.h"

namespace datri::agents {
namespace {

std::string F(std::string_view path, std::string_view key) { return JoinPath(path, key); }

}  // namespace

void Validate(const DynamicsConfig& c, std::string_view p) {
  CheckAbove(F(p, "velocity_time_constant_s"), c.velocity_time_constant_s, 0.0, 10.0);
  CheckAbove(F(p, "accel_limit"), c.accel_limit, 0.0, 100.0);
  CheckAbove(F(p, "vel_xy_scale"), c.vel_xy_scale, 0.0, 50.0);
  CheckAbove(F(p, "vel_z_scale"), c.vel_z_scale, 0.0, 50.0);
  CheckAbove(F(p, "yaw_rate_scale"), c.yaw_rate_scale, 0.0, 10.0);
  CheckAbove(F(p, "pan_rate_scale"), c.pan_rate_scale, 0.0, 10.0);
  CheckAbove(F(p, "tilt_rate_scale"), c.tilt_rate_scale, 0.0, 10.0);
  CheckAbove(F(p, "zoom_rate_scale"), c.zoom_rate_scale, 0.0, 100.0);
  CheckRange(F(p, "altitude_floor_m"), c.altitude_floor_m, 0.0, 1000.0);
}

void Validate(const GimbalConfig& c, std::string_view p) {
  CheckAbove(F(p, "pan_limit_deg"), c.pan_limit_deg, 0.0, 180.0);
  CheckRange(F(p, "tilt_min_deg"), c.tilt_min_deg, -90.0, 90.0);
  CheckRange(F(p, "tilt_max_deg"), c.tilt_max_deg, -90.0, 90.0);
  CheckOrdered(F(p, "tilt_min_deg"), c.tilt_min_deg, c.tilt_max_deg);
  CheckAbove(F(p, "rate_limit"), c.rate_limit, 0.0, 20.0);
}

void Validate(const ZoomConfig& c, std::string_view p) {
  CheckRange(F(p, "z_max"), c.z_max, 1.0, 100.0);
}

void Validate(const CameraConfig& c, std::string_view p) {
  CheckRange(F(p, "width_px"), c.width_px, 16, 16384);
  CheckRange(F(p, "height_px"), c.height_px, 16, 16384);
  CheckAbove(F(p, "hfov_deg"), c.hfov_deg, 0.0, 179.0);
  if (!std::isfinite(c.cx_px)) throw ConfigError(F(p, "cx_px"), "must be finite");
  if (!std::isfinite(c.cy_px)) throw ConfigError(F(p, "cy_px"), "must be finite");
  if (c.cx_px >= 0) CheckRange(F(p, "cx_px"), c.cx_px, 0.0, c.width_px);
  if (c.cy_px >= 0) CheckRange(F(p, "cy_px"), c.cy_px, 0.0, c.height_px);
}

void Validate(const DetectionConfig& c, std::string_view p) {
  CheckRange(F(p, "pixel_sigma_px"), c.pixel_sigma_px, 0.0, 100.0);
  CheckProbability(F(p, "miss_probability"), c.miss_probability);
  CheckAbove(F(p, "range_limit"), c.range_limit, 0.0, 1e5);
  CheckRange(F(p, "min_box_px"), c.min_box_px, 0.0, 1000.0);
  CheckAbove(F(p, "target_diameter"), c.target_diameter, 0.0, 100.0);
}

void Validate(const RandomizationConfig& c, std::string_view p) {
  auto pair = [&](std::string_view lo_name, double lo, std::string_view hi_name, double hi) {
    CheckAbove(F(p, lo_name), lo, 0.0, 1.0);
    CheckRange(F(p, hi_name), hi, 1.0, 10.0);
  };
  pair("time_constant_scale_min", c.time_constant_scale_min, "time_constant_scale_max",
       c.time_constant_scale_max);
  pair("accel_limit_scale_min", c.accel_limit_scale_min, "accel_limit_scale_max",
       c.accel_limit_scale_max);
  pair("action_scale_min", c.action_scale_min, "action_scale_max", c.action_scale_max);
}

void Validate(const AgentConfig& c, std::string_view p) {
  Validate(c.dynamics, F(p, "dynamics"));
  Validate(c.gimbal, F(p, "gimbal"));
  Validate(c.zoom, F(p, "zoom"));
  Validate(c.camera, F(p, "camera"));
  Validate(c.detection, F(p, "detection"));
  Validate(c.randomization, F(p, "randomization"));
}

DynamicsConfig LoadDynamicsConfig(const YAML::Node& n, std::string_view p) {
  DynamicsConfig c;
  RejectUnknownKeys(n, p,
                    {"velocity_time_constant_s", "accel_limit", "vel_xy_scale", "vel_z_scale",
                     "yaw_rate_scale", "pan_rate_scale", "tilt_rate_scale", "zoom_rate_scale",
                     "altitude_floor_m"});
  ReadField(n, "velocity_time_constant_s", p, c.velocity_time_constant_s);
  ReadField(n, "accel_limit", p, c.accel_limit);
  ReadField(n, "vel_xy_scale", p, c.vel_xy_scale);
  ReadField(n, "vel_z_scale", p, c.vel_z_scale);
  ReadField(n, "yaw_rate_scale", p, c.yaw_rate_scale);
  ReadField(n, "pan_rate_scale", p, c.pan_rate_scale);
  ReadField(n, "tilt_rate_scale", p, c.tilt_rate_scale);
  ReadField(n, "zoom_rate_scale", p, c.zoom_rate_scale);
  ReadField(n, "altitude_floor_m", p, c.altitude_floor_m);
  Validate(c, p);
  return c;
}

GimbalConfig LoadGimbalConfig(const YAML::Node& n, std::string_view p) {
  GimbalConfig c;
  RejectUnknownKeys(n, p, {"pan_limit_deg", "tilt_min_deg", "tilt_max_deg", "rate_limit"});
  ReadField(n, "pan_limit_deg", p, c.pan_limit_deg);
  ReadField(n, "tilt_min_deg", p, c.tilt_min_deg);
  ReadField(n, "tilt_max_deg", p, c.tilt_max_deg);
  ReadField(n, "rate_limit", p, c.rate_limit);
  Validate(c, p);
  return c;
}

ZoomConfig LoadZoomConfig(const YAML::Node& n, std::string_view p) {
  ZoomConfig c;
  RejectUnknownKeys(n, p, {"z_max"});
  ReadField(n, "z_max", p, c.z_max);
  Validate(c, p);
  return c;
}

CameraConfig LoadCameraConfig(const YAML::Node& n, std::string_view p) {
  CameraConfig c;
  RejectUnknownKeys(n, p, {"width_px", "height_px", "hfov_deg", "cx_px", "cy_px"});
  ReadField(n, "width_px", p, c.width_px);
  ReadField(n, "height_px", p, c.height_px);
  ReadField(n, "hfov_deg", p, c.hfov_deg);
  ReadField(n, "cx_px", p, c.cx_px);
  ReadField(n, "cy_px", p, c.cy_px);
  Validate(c, p);
  return c;
}

DetectionConfig LoadDetectionConfig(const YAML::Node& n, std::string_view p) {
  DetectionConfig c;
  RejectUnknownKeys(n, p,
                    {"pixel_sigma_px", "miss_probability", "range_limit", "min_box_px",
                     "target_diameter"});
  ReadField(n, "pixel_sigma_px", p, c.pixel_sigma_px);
  ReadField(n, "miss_probability", p, c.miss_probability);
  ReadField(n, "range_limit", p, c.range_limit);
  ReadField(n, "min_box_px", p, c.min_box_px);
  ReadField(n, "target_diameter", p, c.target_diameter);
  Validate(c, p);
  return c;
}

RandomizationConfig LoadRandomizationConfig(const YAML::Node& n, std::string_view p) {
  RandomizationConfig c;
  RejectUnknownKeys(n, p,
                    {"time_constant_scale_min", "time_constant_scale_max",
                     "accel_limit_scale_min", "accel_limit_scale_max", "action_scale_min",
                     "action_scale_max"});
  ReadField(n, "time_constant_scale_min", p, c.time_constant_scale_min);
  ReadField(n, "time_constant_scale_max", p, c.time_constant_scale_max);
  ReadField(n, "accel_limit_scale_min", p, c.accel_limit_scale_min);
  ReadField(n, "accel_limit_scale_max", p, c.accel_limit_scale_max);
  ReadField(n, "action_scale_min", p, c.action_scale_min);
  ReadField(n, "action_scale_max", p, c.action_scale_max);
  Validate(c, p);
  return c;
}

AgentConfig LoadAgentConfig(const YAML::Node& n, std::string_view p) {
  AgentConfig c;
  RejectUnknownKeys(n, p,
                    {"dynamics", "gimbal", "zoom", "camera", "detection", "randomization"});
  if (!n) return c;
  if (n["dynamics"]) c.dynamics = LoadDynamicsConfig(n["dynamics"], F(p, "dynamics"));
  if (n["gimbal"]) c.gimbal = LoadGimbalConfig(n["gimbal"], F(p, "gimbal"));
  if (n["zoom"]) c.zoom = LoadZoomConfig(n["zoom"], F(p, "zoom"));
  if (n["camera"]) c.camera = LoadCameraConfig(n["camera"], F(p, "camera"));
  if (n["detection"]) c.detection = LoadDetectionConfig(n["detection"], F(p, "detection"));
  if (n["randomization"])
    c.randomization = LoadRandomizationConfig(n["randomization"], F(p, "randomization"));
  Validate(c, p);
  return c;
}

double FocalLength0Px(const CameraConfig& c) {
  return 0.5 * c.width_px / std::tan(0.5 * DegToRad(c.hfov_deg));
}
double PrincipalX(const CameraConfig& c) { return c.cx_px >= 0 ? c.cx_px : 0.5 * c.width_px; }
double PrincipalY(const CameraConfig& c) { return c.cy_px >= 0 ? c.cy_px : 0.5 * c.height_px; }

}  // namespace datri::agents
