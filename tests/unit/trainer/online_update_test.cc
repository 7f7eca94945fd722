// Trainer::UpdateFromSequences (online training from externally collected rollouts): the
// behaviour log-probabilities of the deployed Eigen actor are reproduced by the torch actor with
// hidden states recomputed from zero, GAE of a truncated / terminated / open sequence against a
// hand computation, padding that leaves the update unchanged, and an update that changes both
// networks with finite losses.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>
#include <string>

#include "agents/core/base/rng.h"
#include "agents/core/policy.h"
#include "trainer/core/trainer.h"

namespace datri::trainer {
namespace {

constexpr int kObs = 5, kState = 6, kAgents = 2;

EnvSpec SmallSpec() {
  EnvSpec s;
  s.num_envs = 1;
  s.num_agents = kAgents;
  s.obs_dim = kObs;
  s.state_dim = kState;
  return s;
}

TrainConfig SmallConfig() {
  TrainConfig c;
  c.seed = 11;
  c.num_threads = 1;
  c.encoder_width = 16;
  c.encoder_layers = 2;
  c.gru_hidden = 12;
  c.critic_width = 16;
  c.sequence_length = 4;
  c.num_epochs = 2;
  c.num_minibatches = 2;
  c.init_log_std = -0.3;
  return c;
}

// One episode segment as a deployed agent records it: Eigen policy, hidden from zero, and what
// Policy::Sample returns, the executed (clipped) action with its log-probability (the agent
// node stores exactly these; agents/core/policy.h defines the convention, which
// action_distribution_test checks against the sampled distribution).
// A residual policy's agent also records the base action each mean was added to (random here).
AgentSequence Rollout(agents::Policy& policy, int steps, Rng& rng) {
  AgentSequence s;
  std::vector<float> h(static_cast<std::size_t>(policy.hidden_size()), 0.0f);
  for (int t = 0; t < steps; ++t) {
    std::array<float, kObs> o{};
    for (auto& x : o) x = static_cast<float>(rng.Normal(0.5, 2.0));
    std::array<float, 7> a{}, base{};
    if (policy.scripted_base())
      for (auto& b : base) b = static_cast<float>(rng.Uniform(-1.0, 1.0));
    const float lp = policy.Sample(o.data(), h.data(), rng, a.data(), h.data(),
                                   policy.scripted_base() ? base.data() : nullptr);
    if (policy.scripted_base()) s.bases.insert(s.bases.end(), base.begin(), base.end());
    s.obs.insert(s.obs.end(), o.begin(), o.end());
    s.actions.insert(s.actions.end(), a.begin(), a.end());
    s.log_probs.push_back(lp);
    s.rewards.push_back(static_cast<float>(rng.Normal(-1.0, 0.5)));
    for (int k = 0; k < kState; ++k) s.states.push_back(static_cast<float>(rng.Normal()));
  }
  return s;
}

// Non-trivial observation statistics in the deployed file (the trainer must use them).
agents::PolicyFile WithObsStats(agents::PolicyFile f) {
  f.obs_mean = {0.4f, -0.2f, 1.0f, 0.0f, 0.3f};
  f.obs_std = {1.5f, 2.0f, 0.7f, 3.0f, 1.1f};
  f.obs_clip = 10.0f;
  return f;
}

// A residual policy: the trainer adds each transition's base action to the recomputed mean, so
// the deployed actor's log-probabilities are reproduced; with the bases zeroed they are not, and
// sequences without bases are refused by name.
TEST(OnlineUpdate, ResidualPolicyLogProbsUseTheTransitionsBaseActions) {
  TrainConfig c = SmallConfig();
  c.scripted_base = true;
  Trainer trainer(c, SmallSpec());
  const agents::PolicyFile file = trainer.MakePolicyFile();
  EXPECT_EQ(file.action_base, "scripted");
  auto policy = agents::Policy::FromFile(file, "test");
  Rng rng(8);
  std::vector<AgentSequence> seqs;
  for (int len : {9, 5, 12}) seqs.push_back(Rollout(*policy, len, rng));
  Trainer probe(c, SmallSpec());
  probe.LoadActor(file);
  std::vector<AgentSequence> zeroed = seqs;
  for (auto& q : zeroed) std::fill(q.bases.begin(), q.bases.end(), 0.0f);
  EXPECT_GT(probe.UpdateFromSequences(zeroed).sequence_max_abs_log_ratio, 1e-2);
  std::vector<AgentSequence> missing = seqs;
  missing[1].bases.clear();
  try {
    probe.UpdateFromSequences(missing);
    ADD_FAILURE() << "sequences without base actions were accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("bases size"), std::string::npos) << e.what();
  }
  const UpdateStats st = trainer.UpdateFromSequences(seqs);
  EXPECT_LT(st.sequence_max_abs_log_ratio, 1e-4);
  EXPECT_LT(st.initial_max_abs_log_ratio, 1e-4);
}

TEST(OnlineUpdate, RecomputedLogProbsMatchTheDeployedActor) {
  Trainer trainer(SmallConfig(), SmallSpec());
  trainer.LoadActor(WithObsStats(trainer.MakePolicyFile()));
  const agents::PolicyFile file = trainer.MakePolicyFile();
  ASSERT_EQ(file.obs_std.size(), static_cast<std::size_t>(kObs));
  EXPECT_NEAR(file.obs_std[1], 2.0f, 1e-5f);
  auto policy = agents::Policy::FromFile(file, "test");
  Rng rng(5);
  std::vector<AgentSequence> seqs;
  for (int len : {9, 4, 3, 13}) seqs.push_back(Rollout(*policy, len, rng));
  seqs[0].truncated = true;
  seqs[1].terminated = true;
  // Saturated components are common (std 0.74 around means near 0): the trainer must give
  // them the agent's tail mass, not a density (the two conventions differ there only).
  int saturated = 0;
  for (const AgentSequence& q : seqs)
    for (float a : q.actions) saturated += std::abs(a) >= 1.0f;
  EXPECT_GT(saturated, 20);
  std::vector<SequenceTargets> tg;
  const UpdateStats st = trainer.UpdateFromSequences(seqs, &tg);
  std::printf("max |dlogp| over sequences %.3g, first minibatch %.3g\n",
              st.sequence_max_abs_log_ratio, st.initial_max_abs_log_ratio);
  // Float Eigen vs float torch: agreement to rounding (measured ~1e-6).
  EXPECT_LT(st.sequence_max_abs_log_ratio, 1e-4);
  // The first minibatch of the chunked, padded BPTT from the recomputed hidden states.
  EXPECT_LT(st.initial_max_abs_log_ratio, 1e-4);
  for (std::size_t q = 0; q < seqs.size(); ++q)
    for (std::size_t t = 0; t < seqs[q].log_probs.size(); ++t)
      EXPECT_NEAR(tg[q].log_probs[t], seqs[q].log_probs[t], 1e-4) << q << " " << t;
  EXPECT_EQ(st.episodes, 2);
  // Another actor's log-probs do not match: the check is sensitive.
  TrainConfig other = SmallConfig();
  other.seed = 12;
  Trainer t2(other, SmallSpec());
  t2.LoadActor(WithObsStats(t2.MakePolicyFile()));
  EXPECT_GT(t2.UpdateFromSequences(seqs).sequence_max_abs_log_ratio, 1e-2);
}

TEST(OnlineUpdate, UpdateChangesBothNetworksWithFiniteLosses) {
  Trainer trainer(SmallConfig(), SmallSpec());
  auto policy = agents::Policy::FromFile(trainer.MakePolicyFile(), "test");
  Rng rng(9);
  std::vector<AgentSequence> seqs;
  for (int len : {10, 7}) seqs.push_back(Rollout(*policy, len, rng));
  const std::vector<float> a0 = trainer.ActorParameters(), c0 = trainer.CriticParameters();
  const std::int64_t v0 = trainer.MakePolicyFile().policy_version;
  const UpdateStats st = trainer.UpdateFromSequences(seqs);
  EXPECT_TRUE(std::isfinite(st.policy_loss));
  EXPECT_TRUE(std::isfinite(st.value_loss));
  EXPECT_TRUE(std::isfinite(st.entropy));
  EXPECT_GT(st.value_loss, 0.0);
  EXPECT_EQ(trainer.MakePolicyFile().policy_version, v0 + 1);
  EXPECT_EQ(st.global_step, 17 / kAgents);
  const std::vector<float> a1 = trainer.ActorParameters(), c1 = trainer.CriticParameters();
  ASSERT_EQ(a0.size(), a1.size());
  double da = 0.0, dc = 0.0;
  for (std::size_t i = 0; i < a0.size(); ++i) da = std::max(da, double(std::abs(a1[i] - a0[i])));
  for (std::size_t i = 0; i < c0.size(); ++i) dc = std::max(dc, double(std::abs(c1[i] - c0[i])));
  EXPECT_GT(da, 1e-6);
  EXPECT_GT(dc, 1e-6);
  // Malformed input is refused.
  AgentSequence bad = seqs[0];
  bad.states.pop_back();
  EXPECT_THROW(trainer.UpdateFromSequences({bad}), std::invalid_argument);
}

// critic_warmup_updates: the first updates of the process fit only the critic (the actor and
// its log-std are bit-identical, the critic moves, the value loss falls on the same batch); the
// update after the warm-up moves the actor.
TEST(OnlineUpdate, CriticWarmupLeavesTheActorAlone) {
  TrainConfig c = SmallConfig();
  c.critic_warmup_updates = 2;
  Trainer trainer(c, SmallSpec());
  auto policy = agents::Policy::FromFile(trainer.MakePolicyFile(), "test");
  Rng rng(5);
  std::vector<AgentSequence> seqs;
  for (int len : {12, 9}) seqs.push_back(Rollout(*policy, len, rng));
  const std::vector<float> a0 = trainer.ActorParameters(), c0 = trainer.CriticParameters();
  const UpdateStats s1 = trainer.UpdateFromSequences(seqs);
  const UpdateStats s2 = trainer.UpdateFromSequences(seqs);
  EXPECT_TRUE(s1.critic_only && s2.critic_only);
  EXPECT_EQ(trainer.ActorParameters(), a0);
  EXPECT_NE(trainer.CriticParameters(), c0);
  EXPECT_LT(s2.value_loss, s1.value_loss);
  EXPECT_EQ(s1.approx_kl, 0.0);
  EXPECT_NEAR(s1.entropy, 7 * (0.5 + 0.5 * std::log(2.0 * std::numbers::pi) + c.init_log_std), 1e-5);
  EXPECT_EQ(trainer.num_updates(), 2);  // versions still count
  const UpdateStats s3 = trainer.UpdateFromSequences(seqs);
  EXPECT_FALSE(s3.critic_only);
  EXPECT_NE(trainer.ActorParameters(), a0);
}

// GAE of 3-step sequences against a hand computation with the critic values the update used.
TEST(OnlineUpdate, TruncationBootstrapsTerminationDoesNot) {
  TrainConfig c = SmallConfig();
  c.gamma = 0.9;
  c.gae_lambda = 0.8;
  Trainer trainer(c, SmallSpec());
  auto policy = agents::Policy::FromFile(trainer.MakePolicyFile(), "test");
  Rng rng(21);
  AgentSequence base = Rollout(*policy, 3, rng);
  base.rewards = {1.0f, -2.0f, 0.5f};
  base.final_state = {0.3f, -1.0f, 2.0f, 0.1f, 0.0f, -0.4f};
  AgentSequence trunc = base, term = base, open = base, probe = Rollout(*policy, 1, rng);
  trunc.truncated = true;
  term.terminated = true;
  probe.states = base.final_state;  // V(final state) as an ordinary step, same call
  std::vector<SequenceTargets> tg;
  trainer.UpdateFromSequences({trunc, term, open, probe}, &tg);
  const double g = c.gamma, l = c.gae_lambda;
  const double vf = tg[3].values[0];
  EXPECT_NEAR(tg[0].bootstrap_value, vf, 1e-6);
  EXPECT_NEAR(tg[1].bootstrap_value, 0.0, 0.0);
  for (int q = 0; q < 3; ++q) {
    const auto& v = tg[q].values;
    ASSERT_EQ(v.size(), 3u);
    for (int t = 0; t < 3; ++t) EXPECT_NEAR(v[t], tg[0].values[t], 1e-6);  // same states
    const double next = q == 1 ? 0.0 : vf;
    const double d2 = base.rewards[2] + g * next - v[2];
    const double d1 = base.rewards[1] + g * v[2] - v[1];
    const double d0 = base.rewards[0] + g * v[1] - v[0];
    const double a2 = d2, a1 = d1 + g * l * a2, a0 = d0 + g * l * a1;
    EXPECT_NEAR(tg[q].advantages[2], a2, 1e-5) << q;
    EXPECT_NEAR(tg[q].advantages[1], a1, 1e-5) << q;
    EXPECT_NEAR(tg[q].advantages[0], a0, 1e-5) << q;
    EXPECT_NEAR(tg[q].returns[0], a0 + v[0], 1e-5) << q;
  }
  // The truncated target exceeds the terminated one by exactly gamma V(final) at the last step.
  EXPECT_NEAR(tg[0].returns[2] - tg[1].returns[2], g * vf, 1e-5);
}

// Padding must not enter the update: the same two sequences (5 and 3 steps) chunked with
// L = 5 (2 padded entries) and L = 8 (8 padded entries) are one chunk each either way, so the
// BPTT is the same and a correct update gives the same networks up to float rounding (1e-5:
// far above the ~1e-8 rounding of weights of order 0.1, far below Adam's ~lr = 5e-4 steps).
// Catches the advantage normalisation taking its mean and std over the padded entries (and any
// other unmasked mean: surrogate, value loss), which changes the direction of those steps.
TEST(OnlineUpdate, PaddingDoesNotChangeTheUpdate) {
  std::vector<std::vector<float>> actor, critic;
  std::vector<double> policy_loss;
  for (int L : {5, 8}) {
    TrainConfig c = SmallConfig();
    c.rollout_length = 40;  // a multiple of both chunk lengths (the config requires it)
    c.sequence_length = L;
    c.num_minibatches = 1;
    ASSERT_TRUE(c.normalize_advantages);
    Trainer trainer(c, SmallSpec());
    auto policy = agents::Policy::FromFile(trainer.MakePolicyFile(), "test");
    Rng rng(31);
    std::vector<AgentSequence> seqs;
    for (int len : {5, 3}) seqs.push_back(Rollout(*policy, len, rng));
    seqs[1].terminated = true;
    policy_loss.push_back(trainer.UpdateFromSequences(seqs).policy_loss);
    actor.push_back(trainer.ActorParameters());
    critic.push_back(trainer.CriticParameters());
  }
  EXPECT_NEAR(policy_loss[0], policy_loss[1], 1e-6);
  double da = 0.0, dc = 0.0;
  for (std::size_t i = 0; i < actor[0].size(); ++i)
    da = std::max(da, double(std::abs(actor[0][i] - actor[1][i])));
  for (std::size_t i = 0; i < critic[0].size(); ++i)
    dc = std::max(dc, double(std::abs(critic[0][i] - critic[1][i])));
  EXPECT_LT(da, 1e-5);
  EXPECT_LT(dc, 1e-5);
}

TEST(OnlineUpdate, LoadActorCopiesEveryActorTensor) {
  TrainConfig a = SmallConfig(), b = SmallConfig();
  b.seed = 99;
  Trainer ta(a, SmallSpec()), tb(b, SmallSpec());
  agents::PolicyFile f = ta.MakePolicyFile();
  f.policy_version = 41;
  EXPECT_NE(ta.ActorParameters(), tb.ActorParameters());
  tb.LoadActor(f);
  EXPECT_EQ(ta.ActorParameters(), tb.ActorParameters());
  EXPECT_EQ(tb.num_updates(), 41);
  // The config a policy file implies builds a trainer that accepts it.
  TrainConfig plain;
  plain.num_threads = 1;
  const TrainConfig implied = ConfigForPolicy(plain, f);
  EXPECT_EQ(implied.encoder_width, 16);
  EXPECT_EQ(implied.gru_hidden, 12);
  Trainer tc(implied, SmallSpec());
  tc.LoadActor(f);
  EXPECT_EQ(ta.ActorParameters(), tc.ActorParameters());
  // A file of another shape is refused.
  TrainConfig wide = SmallConfig();
  wide.encoder_width = 8;
  Trainer tw(wide, SmallSpec());
  EXPECT_THROW(tw.LoadActor(f), std::runtime_error);
}

}  // namespace
}  // namespace datri::trainer
