// Per-agent reward (paper eqs. 15-18) from one reward-path view.
//   r_tri  = w_tri * s_tri / max(sqrt(tr Sigma_X), tri_floor)^p   if the estimate exists, else 0
//            (p = RewardConfig::tri_exponent, 1 in the paper)
//   r_img  = s_ctr exp(-lambda_ctr |c - c0|) + s_sz exp(-lambda_sz |A - A_ref| / A_ref)
//            with c the normalised box centre ([-1,1]^2, c0 = 0) and A the box area; 0 when the
//            agent's own (held) detection is invalid
//   r_coll = -s_coll * dt * #{j != i : |p_i - p_j| < d_min}   (true positions)
//   r_act  = -w_action mean(a^2) - w_jerk mean((a - a_prev)^2)
//   r_standoff = -s_standoff * dt * max(0, 1 - |p_ego - X_hat| / d_standoff)   if the estimate
//            exists (an extension, off by default; RewardConfig::s_standoff)
//   r_elevation = -s_elevation * dt * max(0, (e - e_lim) / (90 deg - e_lim)), e the elevation of
//            X_hat above p_ego, if the estimate exists (an extension, off by default)
// The view is the perception path (noisy delayed records: what the agent observes) or the
// privileged path (clean delayed records, same delays); the caller chooses (RewardConfig::path).
// w_tri is the curriculum weight of the triangulation term. Allocation-free.
#pragma once

#include "agents/core/agent_state.h"
#include "agents/core/config.h"
#include "agents/core/observation.h"
#include "agents/core/task_config.h"

namespace datri::agents {

struct RewardTerms {
  double tri = 0.0;
  double img = 0.0;
  double coll = 0.0;
  double act = 0.0;
  double standoff = 0.0;
  double elevation = 0.0;
  double total() const { return tri + img + coll + act + standoff + elevation; }
};

RewardTerms ComputeReward(const AgentView& reward_view, int close_teammates, const Action& action,
                          const Action& prev_action, const RewardConfig& config,
                          const CameraConfig& camera, double dt, double tri_weight);

}  // namespace datri::agents
