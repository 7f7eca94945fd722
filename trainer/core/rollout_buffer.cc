#include "trainer/core/rollout_buffer.h"

#include "trainer/core/env_interface.h"

namespace datri::trainer {

void RolloutBuffer::Allocate(int steps, int rows, int obs_dim, int state_dim, int hidden_dim,
                             bool with_expert, bool with_base) {
  T = steps;
  B = rows;
  O = obs_dim;
  S = state_dim;
  H = hidden_dim;
  const std::size_t n = static_cast<std::size_t>(T) * B;
  obs.assign(n * O, 0.0f);
  state.assign(n * S, 0.0f);
  actions.assign(n * kActionDim, 0.0f);
  for (auto* v : {&log_probs, &values, &rewards, &truncation_values, &starts, &advantages,
                  &returns})
    v->assign(n, 0.0f);
  terminated.assign(n, 0);
  truncated.assign(n, 0);
  hidden.assign(n * H, 0.0f);
  last_values.assign(static_cast<std::size_t>(B), 0.0f);
  expert.assign(with_expert ? n * kActionDim : 0, 0.0f);
  base.assign(with_base ? n * kActionDim : 0, 0.0f);
}

ChunkBatch RolloutBuffer::Chunks(int L, bool with_expert) const {
  StepArrays s;
  s.obs_dim = O;
  s.state_dim = S;
  s.action_dim = kActionDim;
  s.hidden_dim = H;
  s.obs = obs.data();
  s.state = state.data();
  s.actions = actions.data();
  s.log_probs = log_probs.data();
  s.starts = starts.data();
  s.advantages = advantages.data();
  s.returns = returns.data();
  s.values = values.data();
  s.hidden = hidden.data();
  s.expert = with_expert && !expert.empty() ? expert.data() : nullptr;
  s.base = base.empty() ? nullptr : base.data();
  return GatherChunks(TrackLayout::Interleaved(T, B), RolloutChunks(T, B, L), L, s);
}

}  // namespace datri::trainer
