#include "trainer/core/gae.h"

namespace datri::trainer {

void ComputeGae(int T, int B, const float* rewards, const float* values, const float* last_values,
                const std::uint8_t* terminated, const std::uint8_t* truncated,
                const float* truncation_values, float gamma, float lambda, float* advantages,
                float* returns) {
  for (int b = 0; b < B; ++b) {
    float next_adv = 0.0f;
    for (int t = T - 1; t >= 0; --t) {
      const int i = t * B + b;
      const bool term = terminated[i] != 0;
      const bool trunc = truncated[i] != 0 && !term;
      float next_v;
      if (term) {
        next_v = 0.0f;
      } else if (trunc) {
        next_v = truncation_values[i];
      } else {
        next_v = (t == T - 1) ? last_values[b] : values[i + B];
      }
      const float delta = rewards[i] + gamma * next_v - values[i];
      const float carry = (term || trunc) ? 0.0f : gamma * lambda * next_adv;
      advantages[i] = delta + carry;
      returns[i] = advantages[i] + values[i];
      next_adv = advantages[i];
    }
  }
}

}  // namespace datri::trainer
