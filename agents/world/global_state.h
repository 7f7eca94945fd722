// The centralized critic's input for agent i (CTDE: the critic reads ground truth, actors never
// do). Shared by the vectorized simulator and the distributed processes so a critic trained in
// one sees the same features in the other. Layout (15 C + 12 + (C - 1) values):
//   for agent i first, then each teammate (ids ascending): true p/L (3), v/scale (3),
//   cos yaw, sin yaw, pan/pi, tilt/(pi/2), zoom (norm.), true detection: valid, u, v (norm.),
//   box (log, norm.)                                                         15 per agent
//   target true p/L (3), v/6 (3)                                                        6
//   agent i's triangulation from its own view: valid, (p_est - p_i)/L (3), log sqrt tr   5
//   elapsed fraction of the episode                                                     1
//   AoI of each teammate as agent i holds it (normalised as in the observation)      C - 1
#pragma once

#include "agents/core/agent_state.h"
#include "agents/core/detection.h"
#include "agents/core/observation.h"
#include "target/core/target_motion.h"
#include "agents/world/env_config.h"

namespace datri::world {

int GlobalStateDim(int num_agents);

// The 15 values of one agent's block (the first C blocks of the layout), the same whichever
// agent's critic reads them.
inline constexpr int kTrueAgentDim = 15;
void EncodeTrueAgent(const EnvConfig& config, const agents::AgentState& agent,
                     const agents::Detection& detection, float* out);

// agents[0..C) and detections[0..C) are the true states and current detections of all agents.
// Writes GlobalStateDim(C) floats. Allocation-free.
void EncodeGlobalState(const EnvConfig& config, int self, const agents::AgentState* agents,
                       const agents::Detection* detections, const target::TargetState& target,
                       const agents::AgentView& view, double elapsed_fraction, float* out);

// The same with the C agent blocks made before (EncodeTrueAgent of agent a at
// blocks + a * kTrueAgentDim): a world writing every agent's state makes each block once, not C
// times.
void EncodeGlobalStateFromBlocks(const EnvConfig& config, int self, const float* blocks,
                                 const agents::AgentState* agents,
                                 const target::TargetState& target, const agents::AgentView& view,
                                 double elapsed_fraction, float* out);

}  // namespace datri::world
