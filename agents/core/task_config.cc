#include "agents/core/task_config.h"

#include <string>

#include "agents/core/base/config_error.h"
#include "agents/core/base/yaml_util.h"

namespace datri::agents {

RewardPath ParseRewardPath(std::string_view s, std::string_view field) {
  if (s == "perception") return RewardPath::kPerception;
  if (s == "privileged") return RewardPath::kPrivileged;
  throw ConfigError(field, "expected 'perception' or 'privileged', got '" + std::string(s) + "'");
}

std::string_view ToString(RewardPath p) {
  return p == RewardPath::kPerception ? "perception" : "privileged";
}

void Validate(const ObservationConfig& c) {
  CheckRange("observation.stack_k", c.stack_k, 1, 8);
  CheckRange("observation.stack_skip", c.stack_skip, 1, 60);
  CheckAbove("observation.aoi_scale_s", c.aoi_scale_s, 0.0);
  CheckAbove("observation.aoi_clip", c.aoi_clip, 0.0);
  CheckAbove("observation.position_scale_m", c.position_scale_m, 0.0);
}

void Validate(const RewardConfig& c) {
  CheckRange("reward.s_tri", c.s_tri, 0.0, 1e6);
  CheckAbove("reward.tri_floor_m", c.tri_floor_m, 0.0);
  CheckRange("reward.s_ctr", c.s_ctr, 0.0, 1e6);
  CheckAbove("reward.lambda_ctr", c.lambda_ctr, 0.0);
  CheckRange("reward.s_sz", c.s_sz, 0.0, 1e6);
  CheckAbove("reward.lambda_sz", c.lambda_sz, 0.0);
  CheckAbove("reward.box_ref_px", c.box_ref_px, 0.0);
  CheckRange("reward.s_coll", c.s_coll, 0.0, 1e6);
  CheckAbove("reward.d_min_m", c.d_min_m, 0.0);
  CheckRange("reward.w_action", c.w_action, 0.0, 1e6);
  CheckRange("reward.w_jerk", c.w_jerk, 0.0, 1e6);
  CheckRange("reward.terminal_penalty", c.terminal_penalty, 0.0, 1e6);
  CheckRange("reward.s_standoff", c.s_standoff, 0.0, 1e6);
  CheckAbove("reward.d_standoff_m", c.d_standoff_m, 0.0);
  CheckRange("reward.s_elevation", c.s_elevation, 0.0, 1e6);
  CheckRange("reward.elevation_limit_deg", c.elevation_limit_deg, 0.0, 89.0);
}

ObservationConfig LoadObservationConfig(const YAML::Node& node, std::string_view path) {
  ObservationConfig c;
  RejectUnknownKeys(node, path,
                    {"use_aoi", "stack_k", "stack_skip", "aoi_scale_s", "aoi_clip",
                     "position_scale_m", "monocular_fallback"});
  if (node) {
    ReadField(node, "use_aoi", path, c.use_aoi);
    ReadField(node, "stack_k", path, c.stack_k);
    ReadField(node, "stack_skip", path, c.stack_skip);
    ReadField(node, "aoi_scale_s", path, c.aoi_scale_s);
    ReadField(node, "aoi_clip", path, c.aoi_clip);
    ReadField(node, "position_scale_m", path, c.position_scale_m);
    ReadField(node, "monocular_fallback", path, c.monocular_fallback);
  }
  Validate(c);
  return c;
}

RewardConfig LoadRewardConfig(const YAML::Node& node, std::string_view path) {
  RewardConfig c;
  RejectUnknownKeys(node, path,
                    {"path", "s_tri", "tri_floor_m", "s_ctr", "lambda_ctr", "s_sz", "lambda_sz",
                     "box_ref_px", "s_coll", "d_min_m", "w_action", "w_jerk",
                     "terminal_penalty", "s_standoff", "d_standoff_m",
                     "s_elevation", "elevation_limit_deg"});
  if (node) {
    std::string p = std::string(ToString(c.path));
    ReadField(node, "path", path, p);
    c.path = ParseRewardPath(p, JoinPath(path, "path"));
    ReadField(node, "s_tri", path, c.s_tri);
    ReadField(node, "tri_floor_m", path, c.tri_floor_m);
    ReadField(node, "s_ctr", path, c.s_ctr);
    ReadField(node, "lambda_ctr", path, c.lambda_ctr);
    ReadField(node, "s_sz", path, c.s_sz);
    ReadField(node, "lambda_sz", path, c.lambda_sz);
    ReadField(node, "box_ref_px", path, c.box_ref_px);
    ReadField(node, "s_coll", path, c.s_coll);
    ReadField(node, "d_min_m", path, c.d_min_m);
    ReadField(node, "w_action", path, c.w_action);
    ReadField(node, "w_jerk", path, c.w_jerk);
    ReadField(node, "terminal_penalty", path, c.terminal_penalty);
    ReadField(node, "s_standoff", path, c.s_standoff);
    ReadField(node, "d_standoff_m", path, c.d_standoff_m);
    ReadField(node, "s_elevation", path, c.s_elevation);
    ReadField(node, "elevation_limit_deg", path, c.elevation_limit_deg);
  }
  Validate(c);
  return c;
}

}  // namespace datri::agents
