// One rollout's per-step data, [T, B, ...] time-major (B = envs x agents, row b = e * C + c),
// and its cut into BPTT chunks. No torch.
#pragma once

#include <cstdint>
#include <vector>

#include "trainer/core/sequence_batching.h"

namespace datri::trainer {

struct RolloutBuffer {
  // Sizes every array for T steps of B rows (obs O, state S, hidden H, expert targets when
  // with_expert, the residual policy's base actions when with_base).
  void Allocate(int T, int B, int O, int S, int H, bool with_expert, bool with_base = false);
  // The rollout as chunks of L steps, chunk k * B + b; the expert's actions go along when
  // with_expert (the expert term), not when the actions themselves are the targets.
  ChunkBatch Chunks(int L, bool with_expert) const;

  int T = 0, B = 0, O = 0, S = 0, H = 0;
  std::vector<float> obs, state;  // normalised as the networks saw them
  std::vector<float> actions;     // as stored for the log-probability (imitation: the expert's)
  std::vector<float> log_probs, values, rewards;
  std::vector<std::uint8_t> terminated, truncated;
  std::vector<float> truncation_values;  // V(final state) where truncated, else 0
  std::vector<float> starts;             // 1: the step begins an episode (hidden reset)
  std::vector<float> hidden;             // the actor's input hidden state [T*B*H]
  std::vector<float> last_values;        // [B] V(s_T) after the last step
  std::vector<float> advantages, returns;
  std::vector<float> expert;             // [T*B*7] the expert term's targets (or empty)
  std::vector<float> base;               // [T*B*7] scripted_base: the mean's offset (or empty)
};

}  // namespace datri::trainer
