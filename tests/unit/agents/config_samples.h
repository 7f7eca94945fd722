// Agent configurations with every field set to a valid value other than its default, for the
// writer -> reader round trips of the agent's and the world's configuration tests.
#pragma once

#include "agents/core/config.h"
#include "agents/core/task_config.h"

namespace datri::agents::samples {

inline AgentConfig NonDefaultAgent() {
  AgentConfig c;
  c.dynamics = {0.45, 6.5, 5.5, 2.5, 1.25, 1.75, 1.25, 2.5, 4.0};
  c.gimbal = {160.0, -80.0, 45.0, 2.5};
  c.zoom.z_max = 12.5;
  c.camera = {640, 480, 75.0, 300.5, 250.25};
  c.detection = {1.5, 0.15, 0.1, 0.25, 0.9, 12.0, 3.0, 350.0, 4.0, 0.75};
  c.randomization = {0.6, 1.6, 0.7, 1.3, 0.8, 1.2};
  return c;
}

inline ObservationConfig NonDefaultObservation() {
  return {false, 4, 12, 0.25, 8.0, 50.0, true, true, true, 15.0};
}

inline RewardConfig NonDefaultReward() {
  RewardConfig r;
  r.path = RewardPath::kPrivileged;
  r.s_tri = 0.75;
  r.tri_floor_m = 0.3;
  r.tri_exponent = 2.0;
  r.s_ctr = 0.25;
  r.lambda_ctr = 2.5;
  r.s_sz = 0.15;
  r.lambda_sz = 1.5;
  r.box_ref_px = 20.0;
  r.s_coll = 12.0;
  r.d_min_m = 4.0;
  r.w_action = 0.02;
  r.w_jerk = 0.03;
  r.terminal_penalty = 6.0;
  r.s_standoff = 1.5;
  r.d_standoff_m = 25.0;
  r.s_elevation = 2.5;
  r.elevation_limit_deg = 55.0;
  return r;
}

}  // namespace datri::agents::samples
