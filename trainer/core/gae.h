// Generalised advantage estimation over a rollout of T steps and B parallel sequences
// (B = envs x agents), distinguishing terminations from truncations.
#pragma once

#include <cstdint>

namespace datri::trainer {

// All arrays are [T*B], time-major (index t*B + b), values in return units (denormalised).
//   values[t]            V(s_t) of the state the action was taken in
//   last_values[B]       V(s_T) of the state after the last step (bootstraps the rollout end)
//   terminated[t]        1: s_{t+1} is terminal, no bootstrap
//   truncated[t]         1: the episode was cut after step t; bootstrap from
//                           truncation_values[t] = V(final state) instead of values[t+1]
//                           (values[t+1] belongs to the next episode after the auto-reset)
// delta_t = r_t + gamma * next_v * (1 - terminated_t) - V_t, with next_v = truncation_values[t]
// if truncated_t, last_values at t = T-1, values[t+1] otherwise; A_t = delta_t +
// gamma * lambda * (1 - done_t) * A_{t+1}, done = terminated | truncated; returns = A + V.
void ComputeGae(int T, int B, const float* rewards, const float* values, const float* last_values,
                const std::uint8_t* terminated, const std::uint8_t* truncated,
                const float* truncation_values, float gamma, float lambda, float* advantages,
                float* returns);

}  // namespace datri::trainer
