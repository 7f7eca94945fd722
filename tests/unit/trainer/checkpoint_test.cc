#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <string>

#include "trainer/core/toy_env.h"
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

  EXPECT_EQ(TrainConfigHash(Trainer::ReadCheckpointConfig(path)), TrainConfigHash(SmallConfig()));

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

}  // namespace
}  // namespace datri::trainer
