#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "agents/core/base/config_error.h"
#include "agents/core/policy.h"
#include "tests/unit/trainer/toy_env.h"
#include "trainer/core/ppo_loss.h"
#include "trainer/core/trainer.h"

namespace datri::trainer {
namespace {

// Ratios r = exp(logp_new - logp_old) inside and outside [0.8, 1.2], clip 0.2; by hand:
//   r=1.1, A= 1: min(1.1, 1.1) =  1.1      r=1.5, A= 1: min(1.5, 1.2)   =  1.2
//   r=0.5, A= 1: min(0.5, 0.8) =  0.5      r=0.7, A=-1: min(-0.7, -0.8) = -0.8
//   r=1.5, A=-2: min(-3.0, -2.4) = -3.0    r=0.9, A=-1: min(-0.9, -0.9) = -0.9
// loss = -(1.1 + 1.2 + 0.5 - 0.8 - 3.0 - 0.9) / 6 = 1.9 / 6; clipped: 1.5, 0.5, 0.7, 1.5 -> 4/6.
TEST(Ppo, ClippedSurrogateHandValues) {
  const std::vector<float> r = {1.1f, 1.5f, 0.5f, 0.7f, 1.5f, 0.9f};
  const std::vector<float> adv = {1, 1, 1, -1, -2, -1};
  std::vector<float> logp_new, logp_old;
  for (float x : r) {
    logp_old.push_back(-1.25f);
    logp_new.push_back(-1.25f + std::log(x));
  }
  const SurrogateTerms s = ClippedSurrogate(logp_new, logp_old, adv, 0.2);
  EXPECT_NEAR(s.loss, 1.9 / 6.0, 1e-6);
  EXPECT_NEAR(s.clip_fraction, 4.0 / 6.0, 1e-6);
  double kl = 0;
  for (float x : r) kl += (x - 1.0) - std::log(static_cast<double>(x));
  EXPECT_NEAR(s.approx_kl, kl / 6.0, 1e-6);
  // Identical policies: loss = -mean(A) = 1/6, nothing clipped, zero KL.
  const SurrogateTerms z = ClippedSurrogate(logp_old, logp_old, adv, 0.2);
  EXPECT_NEAR(z.loss, 1.0 / 6.0, 1e-6);
  EXPECT_EQ(z.clip_fraction, 0.0);
  EXPECT_NEAR(z.approx_kl, 0.0, 1e-7);
}

// Actions with every kind of component: inside (-1, 1), exactly at +-1 (the clipped atoms) and,
// as an unclipped value would be, past them; means from -3 to 3 so the tails reach far.
struct LogProbCase {
  torch::Tensor a, mean, log_std;
};
LogProbCase MixedActions(torch::ScalarType type) {
  torch::manual_seed(7);
  const int64_t L = 5, K = 6, D = 7;
  torch::Tensor a = torch::empty({L, K, D}).uniform_(-1.4, 1.4);
  a = torch::where(a.abs() > 1.0, a.sign(), a);  // about a third of the entries at an atom
  a.index_put_({0, 0, 0}, 1.3f);                // past the bounds: counted as at them
  a.index_put_({0, 0, 1}, -1.2f);
  return {a.to(type), torch::empty({L, K, D}).uniform_(-3.0, 3.0).to(type),
          torch::linspace(-2.0, 0.5, D).to(type)};
}

// The log-probability on tensors is the scalar one of the agents (a separate implementation in
// double), entry by entry, atoms and tails included.
TEST(Ppo, ActionLogProbMatchesTheAgentsClippedGaussian) {
  const LogProbCase c = MixedActions(torch::kFloat32);
  const torch::Tensor lp = ActionLogProb(c.a, c.mean, c.log_std);
  ASSERT_EQ(lp.sizes(), (std::vector<int64_t>{5, 6}));
  const torch::Tensor a = c.a.reshape({-1, 7}).contiguous(), m = c.mean.reshape({-1, 7}).contiguous();
  const torch::Tensor ls = c.log_std.contiguous();
  int atoms = 0;
  for (int64_t r = 0; r < a.size(0); ++r) {
    const double ref = agents::ClippedGaussianLogProb(a[r].data_ptr<float>(), m[r].data_ptr<float>(),
                                                      ls.data_ptr<float>(), 7);
    EXPECT_NEAR(lp.reshape({-1})[r].item<double>(), ref, 1e-4 * (1.0 + std::abs(ref))) << r;
    atoms += (a[r].abs() >= 1.0).sum().item<int>();
  }
  EXPECT_GT(atoms, 40);
  // No component at a bound: the plain Gaussian density.
  const torch::Tensor inner = torch::full({2, 7}, 0.25f), mean0 = torch::zeros({2, 7});
  const torch::Tensor z = (inner - mean0) * torch::exp(-c.log_std);
  EXPECT_TRUE(torch::allclose(ActionLogProb(inner, mean0, c.log_std),
                              (-0.5 * z * z - c.log_std - 0.5 * kLog2Pi).sum(-1)));
}

// Its gradients with respect to the mean and the log-std are those of central finite
// differences (double precision), at the atoms as inside.
TEST(Ppo, ActionLogProbGradientsMatchFiniteDifferences) {
  LogProbCase c = MixedActions(torch::kFloat64);
  c.mean.requires_grad_(true);
  c.log_std.requires_grad_(true);
  const torch::Tensor w = torch::linspace(0.5, 1.5, 30, torch::kFloat64).reshape({5, 6});
  (ActionLogProb(c.a, c.mean, c.log_std) * w).sum().backward();
  const auto f = [&](const torch::Tensor& mean, const torch::Tensor& log_std) {
    torch::NoGradGuard g;
    return (ActionLogProb(c.a, mean, log_std) * w).sum().item<double>();
  };
  const double h = 1e-6;
  const torch::Tensor mean = c.mean.detach(), log_std = c.log_std.detach();
  for (int64_t i : {0, 1, 2, 17, 64, 111, 209}) {
    torch::Tensor up = mean.clone(), down = mean.clone();
    up.view({-1})[i] += h;
    down.view({-1})[i] -= h;
    const double fd = (f(up, log_std) - f(down, log_std)) / (2 * h);
    EXPECT_NEAR(c.mean.grad().view({-1})[i].item<double>(), fd, 1e-6 * (1 + std::abs(fd))) << i;
  }
  for (int64_t d = 0; d < 7; ++d) {
    torch::Tensor up = log_std.clone(), down = log_std.clone();
    up[d] += h;
    down[d] -= h;
    const double fd = (f(mean, up) - f(mean, down)) / (2 * h);
    EXPECT_NEAR(c.log_std.grad()[d].item<double>(), fd, 1e-6 * (1 + std::abs(fd))) << d;
  }
}

// Masked advantage normalisation over padded sequences, by hand: the valid entries
// {1, 2, 3, 6} have mean 3 and sample standard deviation sqrt(14/3); the padded entries (99,
// -50) must not move either and come out 0. Normalising over every entry (mask ignored) or
// dividing by n instead of n - 1 gives other values.
TEST(Ppo, MaskedAdvantageNormalisationUsesTheValidEntriesOnly) {
  const torch::Tensor adv = torch::tensor({1.0f, 99.0f, 2.0f, 3.0f, -50.0f, 6.0f});
  const torch::Tensor mask = torch::tensor({1.0f, 0.0f, 1.0f, 1.0f, 0.0f, 1.0f});
  const torch::Tensor z = NormalizeAdvantages(adv, mask);
  const double sd = std::sqrt(14.0 / 3.0);
  const std::vector<double> want = {-2 / sd, 0, -1 / sd, 0, 0, 3 / sd};
  ASSERT_EQ(z.numel(), 6);
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(z[i].item<float>(), want[i], 1e-5) << i;
  // Without a mask: the plain standardisation of all six.
  const torch::Tensor all = NormalizeAdvantages(adv, {});
  EXPECT_NEAR(all.mean().item<float>(), 0.0, 1e-5);
  EXPECT_NEAR(all.std().item<float>(), 1.0, 1e-5);
}

TEST(Ppo, TrainerRejectsBadSetupNamingTheField) {
  ToyEnvConfig ec;
  ec.num_envs = 1;
  ToyPointMassEnv env(ec);
  TrainConfig c;
  c.rollout_length = 32;
  c.sequence_length = 32;
  c.num_minibatches = 3;  // only 2 chunks (1 env x 2 agents x 1 chunk)
  try {
    Trainer t(c, env);
    FAIL() << "accepted too many minibatches";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), "trainer.num_minibatches");
  }
  c.num_minibatches = 1;
  c.device = "cuda";  // CPU-only libtorch here: a clear error, not a crash
  try {
    Trainer t(c, env);
    SUCCEED() << "CUDA is available";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), "trainer.device");
  }
}

// Before the first gradient step, the training forward over sequence chunks (stored hidden state
// at each chunk start, resets at episode starts inside chunks) must give the log-probabilities
// the rollout recorded step by step. Episodes of 13 steps in 16-step chunks put resets mid-chunk.
TEST(Ppo, ChunkedBpttReproducesRolloutLogProbs) {
  for (const char* arch : {"gru", "mlp"}) {
    ToyEnvConfig ec;
    ec.num_envs = 3;
    ec.episode_steps = 13;
    ec.partial_observability = true;
    ToyPointMassEnv env(ec);
    TrainConfig c;
    c.architecture = arch;
    c.num_threads = 1;
    c.rollout_length = 32;
    c.sequence_length = 16;
    c.num_epochs = 1;
    c.num_minibatches = 1;
    Trainer t(c, env);
    for (int u = 0; u < 3; ++u) {  // later updates start mid-episode with carried hidden states
      const UpdateStats s = t.RunUpdate();
      EXPECT_LT(s.initial_max_abs_log_ratio, 1e-5) << arch << " update " << u;
      EXPECT_GT(s.episodes, 0);
    }
  }
}

std::vector<float> LogStdOf(const Trainer& t) { return t.MakePolicyFile().Tensor("log_std").data; }

TrainConfig EntropyDrivenConfig() {
  TrainConfig c;
  c.seed = 5;
  c.num_threads = 1;
  c.rollout_length = 32;
  c.sequence_length = 16;
  c.num_epochs = 2;
  c.entropy_coef = 1.0;  // dominates the surrogate: every step widens the noise
  c.actor_lr = 0.01;
  c.init_log_std = -1.0;
  return c;
}

// With an entropy bonus pushing the noise up, the unbounded run's log-std climbs past the
// bound while the bounded run sits exactly at it (a projection, not a penalty).
TEST(Ppo, LogStdBoundHoldsAgainstTheEntropyBonus) {
  ToyEnvConfig ec;
  ec.num_envs = 2;
  ToyPointMassEnv env_free(ec), env_bound(ec);
  TrainConfig free = EntropyDrivenConfig();
  TrainConfig bound = free;
  bound.max_log_std = -0.9;
  Trainer tf(free, env_free), tb(bound, env_bound);
  for (int u = 0; u < 5; ++u) {
    tf.RunUpdate();
    tb.RunUpdate();
  }
  for (float v : LogStdOf(tf)) EXPECT_GT(v, -0.9 + 0.05);
  for (float v : LogStdOf(tb)) EXPECT_FLOAT_EQ(v, -0.9f);
}

// Weights loaded from a policy of wider noise are projected onto the bound, and the bound does
// not freeze the parameter: without the entropy bonus PPO still moves it below the bound.
TEST(Ppo, LogStdBoundAppliesToLoadedWeights) {
  ToyEnvConfig ec;
  ec.num_envs = 2;
  ToyPointMassEnv env_a(ec), env_b(ec);
  TrainConfig wide = EntropyDrivenConfig();
  wide.init_log_std = 1.0;
  Trainer ta(wide, env_a);
  const agents::PolicyFile f = ta.MakePolicyFile();
  TrainConfig narrow = EntropyDrivenConfig();
  narrow.max_log_std = -1.0;
  narrow.entropy_coef = 0.0;
  Trainer tb(narrow, env_b);
  tb.LoadActor(f);
  for (float v : LogStdOf(tb)) EXPECT_FLOAT_EQ(v, -1.0f);
  bool moved_below = false;
  for (int u = 0; u < 5 && !moved_below; ++u) {
    tb.RunUpdate();
    for (float v : LogStdOf(tb)) {
      EXPECT_LE(v, -1.0f);
      moved_below = moved_below || v < -1.0f - 1e-4f;
    }
  }
  EXPECT_TRUE(moved_below);
}

}  // namespace
}  // namespace datri::trainer
