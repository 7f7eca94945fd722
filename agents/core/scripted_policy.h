// A hand-written controller that uses only what an agent observes (its AgentView: delayed noisy
// records and its own detection): gimbal centring with yaw following the gimbal, zoom toward the
// reference box size, a standoff distance from the triangulated target with the rays spread to
// 180/C degrees apart (90 degrees for two agents), and separation from teammates. It is the
// reference a learned policy must beat and a sanity check of the environment.
#pragma once

#include "agents/core/agent_state.h"
#include "agents/core/config.h"
#include "agents/core/observation.h"
#include "agents/core/task_config.h"

namespace datri::agents {

struct ScriptedConfig {
  double gimbal_gain = 3.0;        // gimbal rate per rad of pointing error [1/s]
  double yaw_gain = 1.0;           // yaw rate per rad of pan [1/s]
  double zoom_gain = 1.5;          // zoom rate per ln(box_ref / box) [1/s]
  double standoff_m = 60.0;        // horizontal distance to keep from the target [m]
  double radial_gain = 0.3;        // [1/s]
  double tangential_speed = 4.0;   // speed used to spread the bearings [m/s]
  double altitude_offset_m = -5.0; // fly this far relative to the target's altitude [m]
  double min_altitude_m = 8.0;     // never command below this altitude [m]
  double separation_m = 20.0;      // push away from teammates closer than this [m]
  double search_pan_rate = 0.6;    // gimbal sweep while the target is not detected [rad/s]
};

Action ScriptedAction(const AgentView& view, const AgentConfig& agent, const RewardConfig& reward,
                      const ScriptedConfig& config);

}  // namespace datri::agents
