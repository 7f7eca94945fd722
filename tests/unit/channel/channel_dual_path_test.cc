// Dual path: both copies share one delay realisation; the noisy copy carries per-field Gaussian
// noise of sigma * s_noise (checked by Monte Carlo).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "channel/core/dual_path.h"
#include "tests/unit/channel/stats_util.h"

namespace datri::channel {
namespace {

struct Rec {
  double x;
  double y;
  double z;
};
static_assert(kFlatSize<Rec> == 3);

Rec Truth(double t) { return {std::sin(t), 10.0 * std::cos(0.3 * t), t}; }

TEST(ChannelDualPath, SharesTheDelayRealisationOfAPlainStream) {
  const ChannelProfile p = DefaultInterAgentProfile();
  GaussianFieldNoise<Rec> noise;
  noise.sigma = {0.5, 2.0, 0.0};
  DualPathStream<Rec> dual(p, noise, 21);
  DelayStream<Rec> plain(p, 21);  // same seed, no noise path
  const double dt = 1.0 / 30.0;
  for (int k = 0; k < 6000; ++k) {
    const double t = k * dt;
    if (k == 3000) dual.SetNoiseScale(0.3);  // noise changes never touch the delays
    dual.Offer(t, Truth(t));
    plain.Offer(t, Truth(t));
    dual.Advance(t);
    plain.Advance(t);
    ASSERT_EQ(dual.has_data(), plain.has_data());
    ASSERT_EQ(dual.held_gen_time(), plain.held_gen_time());
    ASSERT_EQ(dual.Aoi(t), plain.Aoi(t));
    if (!dual.has_data()) continue;
    // The clean copy is the delayed ground truth: the record generated at the held gen time.
    const Rec truth = Truth(dual.held_gen_time());
    ASSERT_EQ(dual.clean().x, truth.x);
    ASSERT_EQ(dual.clean().y, truth.y);
    ASSERT_EQ(dual.noisy().z, dual.clean().z);  // sigma 0 on z
  }
  EXPECT_EQ(dual.counters().delivered, plain.counters().delivered);
  EXPECT_EQ(dual.counters().dropped_loss, plain.counters().dropped_loss);
  EXPECT_EQ(dual.counters().discarded_stale, plain.counters().discarded_stale);
}

TEST(ChannelDualPath, NoiseHasConfiguredSigmaTimesScale) {
  ChannelProfile p = DefaultInterAgentProfile();
  const std::array<double, 3> sigma = {0.5, 2.0, 0.0};
  for (double s_noise : {1.0, 0.4}) {
    GaussianFieldNoise<Rec> noise;
    noise.sigma = sigma;
    DualPathStream<Rec> dual(p, noise, 22);
    dual.SetNoiseScale(s_noise);
    std::vector<double> dx, dy, dz;
    double last_gen = -1.0;
    for (int k = 0; k < 60000; ++k) {
      const double t = k / 30.0;
      dual.Offer(t, Truth(t));
      dual.Advance(t);
      if (!dual.has_data() || dual.held_gen_time() == last_gen) continue;
      last_gen = dual.held_gen_time();  // one sample per delivered packet
      dx.push_back(dual.noisy().x - dual.clean().x);
      dy.push_back(dual.noisy().y - dual.clean().y);
      dz.push_back(dual.noisy().z - dual.clean().z);
    }
    const double n = static_cast<double>(dx.size());
    ASSERT_GT(n, 5000);
    // Sample std of a normal: relative standard error 1/sqrt(2n); 5 SE. Mean: 5 sigma/sqrt(n).
    for (int f = 0; f < 2; ++f) {
      const auto& d = f == 0 ? dx : dy;
      const double want = sigma[f] * s_noise;
      EXPECT_NEAR(test::StdDev(d), want, 5.0 * want / std::sqrt(2.0 * n)) << f << " " << s_noise;
      EXPECT_NEAR(test::Mean(d), 0.0, 5.0 * want / std::sqrt(n));
    }
    for (double v : dz) ASSERT_EQ(v, 0.0);
    // x and y noise independent: correlation within 5/sqrt(n).
    double cxy = 0.0;
    for (std::size_t i = 0; i < dx.size(); ++i) cxy += dx[i] * dy[i];
    cxy /= n * test::StdDev(dx) * test::StdDev(dy);
    EXPECT_NEAR(cxy, 0.0, 5.0 / std::sqrt(n));
  }
}

TEST(ChannelDualPath, ZeroNoiseScaleGivesIdenticalCopies) {
  GaussianFieldNoise<Rec> noise;
  noise.sigma = {0.5, 2.0, 1.0};
  DualPathStream<Rec> dual(DefaultInterAgentProfile(), noise, 23);
  dual.SetNoiseScale(0.0);
  for (int k = 0; k < 3000; ++k) {
    const double t = k / 30.0;
    dual.Offer(t, Truth(t));
    dual.Advance(t);
    if (!dual.has_data()) continue;
    ASSERT_EQ(dual.noisy().x, dual.clean().x);
    ASSERT_EQ(dual.noisy().y, dual.clean().y);
    ASSERT_EQ(dual.noisy().z, dual.clean().z);
  }
}

// A caller-provided functor: the noisy copy is the clean one plus a constant bias.
struct BiasNoise {
  double bias = 0.0;
  void operator()(const Rec& clean, Rec& noisy, double s_noise, Rng&) const {
    noisy = clean;
    noisy.x += s_noise * bias;
  }
};

TEST(ChannelDualPath, AcceptsACustomNoiseFunctor) {
  DualPathStream<Rec, BiasNoise, 16> dual(DefaultInterAgentProfile(), BiasNoise{3.0}, 24);
  dual.SetNoiseScale(0.5);
  int seen = 0;
  for (int k = 0; k < 600; ++k) {
    const double t = k / 30.0;
    dual.Offer(t, Truth(t));
    dual.Advance(t);
    if (!dual.has_data()) continue;
    ++seen;
    ASSERT_DOUBLE_EQ(dual.noisy().x - dual.clean().x, 1.5);
  }
  EXPECT_GT(seen, 500);
}

}  // namespace
}  // namespace datri::channel
