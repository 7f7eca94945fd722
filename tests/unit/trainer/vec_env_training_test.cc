// MAPPO on the real vectorized environment (not a toy): at pinned curriculum level 0
// (stationary target, clean observations, no delays, no dropout) a seeded short run improves the
// mean per-step reward by a clear margin. Reference: the untrained policy's own first rollouts.
// Also checks that the trainer drives the env's curriculum through SetGlobalStep in vector steps.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include <unistd.h>

#include "trainer/core/env/evaluate.h"
#include "trainer/core/env/vec_env.h"
#include "trainer/core/policy_writer.h"
#include "trainer/core/trainer.h"
#include "trainer/tools/train_run.h"

namespace datri::trainer {
namespace {

// The margin (mean per-step reward of the last 3 updates minus that of the first 3), measured
// over training seeds 1-10 (seed 7 here: 0.101 -> 0.177, margin 0.076):
//   trained                      mean 0.0786, sd 0.0044 between seeds
//   frozen (learning rates 1e-12) mean -0.0092, sd 0.0052 (what no learning gives)
// Asserted: trained mean - 4 sd, so a legitimate change of seed or of floating-point rounding
// fails it about once in 30 000, while no learning (13 of its sd below the bound) or learning at
// half the measured rate fails.
constexpr double kMargin = 0.0786 - 4 * 0.0044;

world::EnvConfig EasyEnv() {
  world::EnvConfig c;
  c.curriculum.pinned_level = 0.0;
  c.episode_s = 5.0;  // 150 steps: episodes end within the run
  return c;
}

TrainConfig FastTrainer() {
  TrainConfig t;
  t.seed = 7;
  t.num_threads = 1;  // ctest runs suites side by side
  t.rollout_length = 32;
  t.sequence_length = 16;
  t.num_epochs = 4;
  t.num_minibatches = 2;
  t.actor_lr = 1e-3;
  t.critic_lr = 1e-3;
  return t;
}

TEST(VecEnvTraining, ShortRunImprovesTheRewardAtLevelZero) {
  VectorEnv env(EasyEnv(), 64, 1);
  Trainer trainer(FastTrainer(), env);
  const int kUpdates = 16;
  double first = 0.0, last = 0.0;
  for (int u = 0; u < kUpdates; ++u) {
    const UpdateStats s = trainer.RunUpdate();
    std::printf("update %2d reward %.4f episodes %d return %.2f valid %.3f kl %.4f %.2fs\n", u,
                s.mean_reward, s.episodes, s.episode_return, s.valid_triangulation_rate,
                s.approx_kl, s.seconds);
    if (u < 3) first += s.mean_reward / 3.0;
    if (u >= kUpdates - 3) last += s.mean_reward / 3.0;
  }
  std::printf("mean reward first 3 updates %.4f, last 3 %.4f, margin %.4f\n", first, last,
              last - first);
  EXPECT_GT(last - first, kMargin);
}

// The curriculum follows the trainer's counter in vector steps (one Step of every world):
// after k updates of T steps the levels are world::LevelsAt(k*T), independent of the number of worlds.
TEST(VecEnvTraining, TrainerDrivesTheCurriculumInVectorSteps) {
  world::EnvConfig ec;
  ec.curriculum.step_scale = 1e-3;  // last ramp ends at global step 200
  VectorEnv venv(ec, 8, 1);
  TimedEnv env(venv);
  TrainConfig tc = FastTrainer();
  tc.num_epochs = 1;
  Trainer trainer(tc, env);
  for (int u = 0; u < 3; ++u) {
    trainer.RunUpdate();
    const std::int64_t expected = static_cast<std::int64_t>(u) * tc.rollout_length;
    EXPECT_EQ(env.last_global_step(), expected);
    const world::CurriculumLevels want = world::LevelsAt(ec.curriculum, static_cast<double>(expected));
    for (int d = 0; d < world::kNumCurriculumDims; ++d) EXPECT_DOUBLE_EQ(venv.levels()[d], want[d]);
  }
  EXPECT_EQ(trainer.global_step(), 3LL * tc.rollout_length * 8);
}

// datri-train --resume on the vectorized env: a checkpoint taken after two updates, loaded into
// a fresh trainer and env (reset with another seed), gives the third and fourth updates of the
// uninterrupted run bit for bit (the worlds' state travels in the checkpoint).
TEST(VecEnvTraining, ResumeFromACheckpointReproducesTheUninterruptedRun) {
  world::EnvConfig ec;
  ec.episode_s = 2.0;  // episodes end inside the rollouts
  TrainConfig tc = FastTrainer();
  tc.num_epochs = 1;
  const std::string path = ::testing::TempDir() + "datri_vec_ckpt_" + std::to_string(::getpid());
  VectorEnv env_a(ec, 4, 1);
  Trainer a(tc, env_a);
  a.RunUpdate();
  a.RunUpdate();
  a.SaveCheckpoint(path);
  const UpdateStats a3 = a.RunUpdate();
  const UpdateStats a4 = a.RunUpdate();

  VectorEnv env_b(ec, 4, 2);
  TrainConfig other_seed = tc;
  other_seed.seed = tc.seed + 1;
  Trainer b(other_seed, env_b);
  b.LoadCheckpoint(path);
  const UpdateStats b3 = b.RunUpdate();
  const UpdateStats b4 = b.RunUpdate();
  EXPECT_EQ(b3.mean_reward, a3.mean_reward);
  EXPECT_EQ(b3.episodes, a3.episodes);
  EXPECT_EQ(b4.mean_reward, a4.mean_reward);
  EXPECT_EQ(b4.policy_loss, a4.policy_loss);
  EXPECT_EQ(b.ActorParameters(), a.ActorParameters());
  EXPECT_EQ(b.CriticParameters(), a.CriticParameters());
  std::remove(path.c_str());
}

// A residual policy (trainer.scripted_base): the update's forward over sequence chunks adds the
// same scripted actions the rollout did (before the first step its log-probabilities are the
// rollout's; without the base they differ by the base's shift), the policy file says so, and a
// residual policy whose head is zero acts exactly as the scripted controller in an evaluation.
TEST(VecEnvTraining, ResidualPolicyKeepsItsLogProbsAndStartsAsTheScriptedController) {
  world::EnvConfig ec;
  ec.episode_s = 2.0;
  TrainConfig tc = FastTrainer();
  tc.scripted_base = true;
  tc.num_epochs = 1;
  tc.num_minibatches = 1;
  VectorEnv env(ec, 4, 1);
  Trainer t(tc, env);
  for (int u = 0; u < 3; ++u) {
    const UpdateStats s = t.RunUpdate();
    EXPECT_LT(s.initial_max_abs_log_ratio, 1e-5) << "update " << u;
  }
  agents::PolicyFile f = t.MakePolicyFile();
  EXPECT_EQ(f.action_base, "scripted");
  agents::PolicyFile plain = f;
  plain.action_base = "none";
  EXPECT_THROW(t.LoadActor(plain), std::runtime_error);
  for (auto& tensor : f.tensors)
    if (tensor.name.rfind("head.", 0) == 0) std::fill(tensor.data.begin(), tensor.data.end(), 0.0f);
  const std::string path =
      ::testing::TempDir() + "datri_residual_" + std::to_string(::getpid()) + ".policy";
  WritePolicyFile(f, path);

  EvalOptions opt;
  opt.episodes = 8;
  opt.seed = 4;
  VectorEnv env_a(ec, 4, 1), env_b(ec, 4, 1);
  FileEvalPolicy residual(path, env_a);
  ScriptedEvalPolicy scripted;
  const EvalResult a = Evaluate(env_a, residual, opt);
  const EvalResult b = Evaluate(env_b, scripted, opt);
  ASSERT_EQ(a.episodes.episodes().size(), b.episodes.episodes().size());
  EXPECT_EQ(a.steps, b.steps);
  for (std::size_t i = 0; i < a.episodes.episodes().size(); ++i) {
    EXPECT_EQ(a.episodes.episodes()[i].tri_valid_pct, b.episodes.episodes()[i].tri_valid_pct);
    const double ta = a.mean_sqrt_trace[i], tb = b.mean_sqrt_trace[i];
    EXPECT_TRUE(ta == tb || (std::isnan(ta) && std::isnan(tb))) << ta << " " << tb;
  }
  std::remove(path.c_str());
}

}  // namespace
}  // namespace datri::trainer
