#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "tests/unit/trainer/toy_env.h"
#include "trainer/core/trainer.h"

namespace datri::trainer {
namespace {

TrainConfig SmallConfig() {
  TrainConfig c;
  c.seed = 21;
  c.num_threads = 1;
  c.rollout_length = 32;
  c.sequence_length = 16;
  c.num_epochs = 2;
  c.lr_decay = true;  // the schedule depends on the restored update counter
  c.total_updates = 10;
  return c;
}

ToyEnvConfig SmallEnv() {
  ToyEnvConfig e;
  e.num_envs = 4;
  e.episode_steps = 20;
  return e;
}

std::string TempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("datri_" + name + "_" +
                                                    std::to_string(::getpid()))).string();
}

// The critic optimised on its own thread while the actor's BPTT runs (the default) gives the
// parameters and losses of the sequential order bit for bit, over PPO, imitation and
// critic-only updates.
TEST(ConcurrentCritic, EqualsTheSequentialOrder) {
  TrainConfig warmup_then_ppo = SmallConfig();
  warmup_then_ppo.num_minibatches = 2;
  warmup_then_ppo.critic_warmup_updates = 1;
  TrainConfig imitation = SmallConfig();
  imitation.imitation_updates = 2;
  for (const TrainConfig& c : {warmup_then_ppo, imitation}) {
    SCOPED_TRACE(c.imitation_updates > 0 ? "imitation, then PPO" : "critic warm-up, then PPO");
    TrainConfig seq = c;
    seq.concurrent_critic = false;
    ASSERT_TRUE(c.concurrent_critic);
    ToyPointMassEnv env_a(SmallEnv()), env_b(SmallEnv()), env_c(SmallEnv());
    Trainer a(c, env_a), b(seq, env_b);
    const std::vector<float> initial_critic = Trainer(c, env_c).CriticParameters();
    for (int u = 0; u < 3; ++u) {
      SCOPED_TRACE(u);
      const UpdateStats sa = a.RunUpdate();
      const UpdateStats sb = b.RunUpdate();
      EXPECT_EQ(sa.critic_only, c.critic_warmup_updates > u);
      EXPECT_EQ(sa.imitation, c.imitation_updates > u);
      EXPECT_EQ(a.ActorParameters(), b.ActorParameters());
      EXPECT_EQ(a.CriticParameters(), b.CriticParameters());
      EXPECT_EQ(sa.value_loss, sb.value_loss);
      EXPECT_EQ(sa.policy_loss, sb.policy_loss);
      EXPECT_EQ(sa.entropy, sb.entropy);
      EXPECT_GT(sa.critic_seconds, 0.0);
    }
    EXPECT_NE(a.CriticParameters(), initial_critic);  // the critic did learn
  }
}

// Save after two updates, restore into a fresh trainer and env, run the third update: actor,
// critic and statistics match the uninterrupted run bit for bit.
TEST(Checkpoint, ResumeReproducesTheUninterruptedRun) {
  const std::string path = TempPath("ckpt");
  ToyPointMassEnv env_a(SmallEnv());
  Trainer a(SmallConfig(), env_a);
  a.RunUpdate();
  a.RunUpdate();
  a.SaveCheckpoint(path);
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
  const UpdateStats sa = a.RunUpdate();

  ToyPointMassEnv env_b(SmallEnv());
  Trainer b(SmallConfig(), env_b);
  EXPECT_NE(b.ActorParameters(), a.ActorParameters());
  b.LoadCheckpoint(path);
  EXPECT_EQ(b.num_updates(), 2);
  EXPECT_EQ(b.global_step(), 2 * 32 * 4);
  const UpdateStats sb = b.RunUpdate();
  EXPECT_EQ(b.ActorParameters(), a.ActorParameters());
  EXPECT_EQ(b.CriticParameters(), a.CriticParameters());
  EXPECT_EQ(sb.policy_loss, sa.policy_loss);
  EXPECT_EQ(sb.value_loss, sa.value_loss);
  EXPECT_EQ(sb.mean_reward, sa.mean_reward);
  EXPECT_EQ(sb.actor_lr, sa.actor_lr);
  EXPECT_EQ(b.global_step(), a.global_step());
  // And one more, to catch optimiser-state differences that only show up later.
  a.RunUpdate();
  b.RunUpdate();
  EXPECT_EQ(b.ActorParameters(), a.ActorParameters());

  // A trainer with a different network shape refuses the checkpoint, naming the field.
  TrainConfig other = SmallConfig();
  other.gru_hidden = 32;
  ToyPointMassEnv env_c(SmallEnv());
  Trainer c(other, env_c);
  try {
    c.LoadCheckpoint(path);
    FAIL() << "loaded a checkpoint of another shape";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("gru_hidden"), std::string::npos) << e.what();
  }
  std::filesystem::remove(path);
}

std::string ReadBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

void WriteBytes(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
}

std::string LoadError(Trainer& t, const std::string& path) {
  try {
    t.LoadCheckpoint(path);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

// A flipped byte anywhere after the container's magic is refused by its checksum (torch's zip
// reader alone resumed from such a file), and a bare torch archive, as written before the
// container, still loads and resumes the run.
TEST(Checkpoint, ACorruptedFileIsRefusedAndABareArchiveStillLoads) {
  const std::string path = TempPath("ckpt_seal"), other = TempPath("ckpt_seal_bad");
  ToyPointMassEnv env_a(SmallEnv());
  Trainer a(SmallConfig(), env_a);
  a.RunUpdate();
  a.SaveCheckpoint(path);
  const std::string good = ReadBytes(path);
  ASSERT_EQ(good.substr(0, 8), "DATRICKP");
  for (std::size_t i : {std::size_t{8}, std::size_t{12}, std::size_t{16}, std::size_t{200},
                        good.size() / 2, good.size() - 1}) {
    SCOPED_TRACE(i);
    std::string bad = good;
    bad[i] = static_cast<char>(bad[i] ^ 0x10);
    WriteBytes(other, bad);
    ToyPointMassEnv env(SmallEnv());
    Trainer t(SmallConfig(), env);
    const std::string err = LoadError(t, other);
    EXPECT_TRUE(err.find(i == 8 ? "unsupported container version" : "checksum mismatch") !=
                std::string::npos)
        << err;
  }
  WriteBytes(other, good.substr(0, good.size() - 100));
  ToyPointMassEnv env_t(SmallEnv());
  Trainer truncated(SmallConfig(), env_t);
  EXPECT_NE(LoadError(truncated, other).find("checksum mismatch"), std::string::npos);
  WriteBytes(other, "not a checkpoint at all");
  EXPECT_NE(LoadError(truncated, other).find("not a datri checkpoint"), std::string::npos);

  WriteBytes(other, good.substr(16));  // the bare zip inside
  ToyPointMassEnv env_b(SmallEnv());
  Trainer b(SmallConfig(), env_b);
  EXPECT_EQ(LoadError(b, other), "");
  EXPECT_EQ(b.ActorParameters(), a.ActorParameters());
  EXPECT_EQ(b.num_updates(), 1);
  std::filesystem::remove(path);
  std::filesystem::remove(other);
}

// Fine-tuning from a policy file (datri-train --init-policy): the critic warm-up keeps the file's
// observation statistics exactly (the actor's input scaling is part of its behaviour), and PPO
// afterwards moves them only slowly: the file's statistics weigh as a long run's, not as one
// sample that the first rollout would replace with the toy world's (mean about 0, std about 1).
TEST(Checkpoint, LoadedObservationStatisticsSurviveTheWarmup) {
  ToyPointMassEnv env_a(SmallEnv()), env_b(SmallEnv());
  agents::PolicyFile f = Trainer(SmallConfig(), env_a).MakePolicyFile();
  for (std::size_t i = 0; i < f.obs_mean.size(); ++i) {
    f.obs_mean[i] = 3.0f + static_cast<float>(i);
    f.obs_std[i] = 5.0f;
  }
  TrainConfig c = SmallConfig();
  c.critic_warmup_updates = 2;
  Trainer t(c, env_b);
  t.LoadActor(f);
  for (int u = 0; u < 2; ++u) {
    ASSERT_TRUE(t.RunUpdate().critic_only);
    const agents::PolicyFile g = t.MakePolicyFile();
    for (std::size_t i = 0; i < f.obs_mean.size(); ++i) {
      EXPECT_FLOAT_EQ(g.obs_mean[i], f.obs_mean[i]) << i;
      EXPECT_NEAR(g.obs_std[i], f.obs_std[i], 1e-5) << i;
    }
  }
  ASSERT_FALSE(t.RunUpdate().critic_only);
  const agents::PolicyFile g = t.MakePolicyFile();
  bool moved = false;
  for (std::size_t i = 0; i < f.obs_mean.size(); ++i) {
    moved = moved || g.obs_mean[i] != f.obs_mean[i];
    EXPECT_NEAR(g.obs_mean[i], f.obs_mean[i], 0.05) << i;
    EXPECT_NEAR(g.obs_std[i], f.obs_std[i], 0.05) << i;
  }
  EXPECT_TRUE(moved);
}

}  // namespace
}  // namespace datri::trainer
