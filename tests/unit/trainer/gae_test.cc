#include "trainer/core/gae.h"

#include <gtest/gtest.h>

#include <vector>

namespace datri::trainer {
namespace {

// Hand computation (gamma 0.9, lambda 0.8, gamma*lambda 0.72), termination after step 1,
// truncation after step 3 with V(final state) = 10:
//   t=4: 5 + 0.9*3.0 - 2.5 = 5.2
//   t=3: 4 + 0.9*10 - 2.0 = 11.0                    (no carry across the truncation)
//   t=2: 3 + 0.9*2.0 - 1.5 = 3.3, + 0.72*11.0 -> 11.22
//   t=1: 2 - 1.0 = 1.0                               (terminal: no bootstrap, no carry)
//   t=0: 1 + 0.9*1.0 - 0.5 = 1.4, + 0.72*1.0  -> 2.12
TEST(Gae, HandComputedTerminationAndTruncation) {
  const std::vector<float> r = {1, 2, 3, 4, 5}, v = {0.5f, 1.0f, 1.5f, 2.0f, 2.5f};
  const std::vector<float> last = {3.0f}, trunc_v = {0, 0, 0, 10.0f, 0};
  const std::vector<std::uint8_t> term = {0, 1, 0, 0, 0}, trunc = {0, 0, 0, 1, 0};
  std::vector<float> adv(5), ret(5);
  ComputeGae(5, 1, r.data(), v.data(), last.data(), term.data(), trunc.data(), trunc_v.data(),
             0.9f, 0.8f, adv.data(), ret.data());
  const std::vector<float> want = {2.12f, 1.0f, 11.22f, 11.0f, 5.2f};
  for (int t = 0; t < 5; ++t) {
    EXPECT_NEAR(adv[t], want[t], 1e-5) << "t=" << t;
    EXPECT_NEAR(ret[t], want[t] + v[t], 1e-5) << "t=" << t;
  }
}

// Without episode ends the GAE return equals the lambda-return, computed here by its own
// recursion G_t = r_t + gamma * ((1 - lambda) V_{t+1} + lambda G_{t+1}), G_T = V_T. Two
// interleaved sequences (B = 2) check the time-major indexing; the second one terminates.
TEST(Gae, MatchesLambdaReturnAndInterleavedSequences) {
  const int T = 6, B = 2;
  const float g = 0.97f, l = 0.9f;
  std::vector<float> r(T * B), v(T * B), trunc_v(T * B, 0.0f), last = {0.7f, 123.0f};
  std::vector<std::uint8_t> term(T * B, 0), trunc(T * B, 0);
  for (int i = 0; i < T * B; ++i) {
    r[i] = 0.1f * static_cast<float>((i * 7) % 5) - 0.2f;
    v[i] = 0.3f * static_cast<float>((i * 3) % 4);
  }
  term[(T - 1) * B + 1] = 1;  // sequence 1 ends in a terminal state: last value unused
  std::vector<float> adv(T * B), ret(T * B);
  ComputeGae(T, B, r.data(), v.data(), last.data(), term.data(), trunc.data(), trunc_v.data(), g,
             l, adv.data(), ret.data());
  for (int b = 0; b < B; ++b) {
    double G = b == 0 ? last[0] : 0.0;
    double next_v = G;
    for (int t = T - 1; t >= 0; --t) {
      const int i = t * B + b;
      G = r[i] + g * ((1 - l) * next_v + l * G);
      EXPECT_NEAR(ret[i], G, 1e-5) << "b=" << b << " t=" << t;
      next_v = v[i];
    }
  }
}

}  // namespace
}  // namespace datri::trainer
