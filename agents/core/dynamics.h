// Body, gimbal and zoom dynamics of one agent. Frames: see frames.h.
//
// Per step of length dt, with the action first sanitised (SanitizeAction) and scaled:
//   v_cmd  = (s_vx a_vx, s_vy a_vy, s_vz a_vz)                           (world frame)
//   with an altitude floor h > 0: v_cmd_z = max(v_cmd_z, 0.5/s * (h - z))   (minimum-altitude guard)
//   dv     = (v_cmd - v)(1 - exp(-dt/tau)), its norm clipped to accel_limit * dt
//            (exact discretisation of v_dot = (v_cmd - v)/tau while the limit is inactive)
//   p     += (v_old + v_new)/2 * dt
//   yaw   += s_yaw a_yaw * dt, q_WB stays a pure yaw rotation, omega_B = (0, 0, s_yaw a_yaw)
//   pan   += clip(s_pan a_pan, +-gimbal_rate_limit) * dt, then clipped to +-pan_limit
//   tilt  += clip(s_tilt a_tilt, +-gimbal_rate_limit) * dt, then clipped to [tilt_min, tilt_max]
//   zoom  += s_zoom a_zoom * dt, then clipped to [1, z_max]
// Step neither allocates, throws nor logs.
#pragma once

#include <array>

#include "agents/core/agent_state.h"
#include "agents/core/base/rng.h"
#include "agents/core/config.h"

namespace datri::agents {

// The numbers one episode runs with (possibly randomised), all SI.
struct DynamicsParams {
  double time_constant = 0.3;                        // [s]
  double accel_limit = 8.0;                          // [m/s^2]
  std::array<double, kActionDim> action_scale{};     // physical command per unit action
  double gimbal_rate_limit = 2.0;                    // [rad/s]
  double pan_limit = 0.0;                            // [rad], |pan| <= pan_limit
  double tilt_min = 0.0;                             // [rad]
  double tilt_max = 0.0;                             // [rad]
  double zoom_max = 10.0;                            // zoom in [1, zoom_max]
  double altitude_floor = 0.0;                       // [m], 0 = no floor
};

// The configuration's nominal numbers.
DynamicsParams NominalDynamicsParams(const AgentConfig& config);

// Randomised numbers for one episode (see RandomizationConfig). randomization_level is
// clamped to [0, 1]; level 0 returns the nominal numbers (and still draws from rng, so the
// stream consumption does not depend on the level).
DynamicsParams SampleDynamicsParams(const AgentConfig& config, double randomization_level,
                                    Rng& rng);

// Replaces every non-finite component by 0 and clips the others to [-1, 1]. Returns false if
// any component was non-finite (the caller decides what to do, e.g. count or end the episode).
bool SanitizeAction(Action& action);

// Advances the state by dt (> 0). The action is sanitised on a copy as in SanitizeAction;
// returns the number of non-finite action components that were replaced by 0.
int Step(AgentState& state, const Action& action, const DynamicsParams& params, double dt);

}  // namespace datri::agents
