// datri-train's run file: every error names the full dotted field path, unknown keys are
// rejected at every level, and the shipped condition configs load and differ from noisy.yaml in
// exactly the setting their condition names.
#include "trainer/tools/train_run.h"

#include <gtest/gtest.h>

#include <filesystem>

#include <algorithm>
#include <sstream>
#include <string>
#include <vector>

#include "agents/core/base/config_error.h"
#include "agents/core/base/yaml_config.h"
#include "agents/core/base/yaml_override.h"
#include "agents/core/observation.h"
#include "tests/unit/config_test_util.h"
#include "tests/unit/env/config_samples.h"
#include "tests/unit/trainer/config_samples.h"

namespace datri::trainer {
namespace {

std::string FieldOf(const std::string& yaml) {
  try {
    LoadTrainFile(YAML::Load(yaml));
  } catch (const ConfigError& e) {
    return e.field();
  }
  return "<no error>";
}

TEST(TrainFile, ErrorsNameTheField) {
  EXPECT_EQ(FieldOf("bogus: 1"), "bogus");
  EXPECT_EQ(FieldOf("trainer: {rollout_length: 0}"), "trainer.rollout_length");
  EXPECT_EQ(FieldOf("trainer: {rollout_lenght: 64}"), "trainer.rollout_lenght");
  EXPECT_EQ(FieldOf("trainer: {rollout_length: 64, sequence_length: 30}"),
            "trainer.sequence_length");
  EXPECT_EQ(FieldOf("trainer: {architecture: lstm}"), "trainer.architecture");
  EXPECT_EQ(FieldOf("trainer: {actor_lr: fast}"), "trainer.actor_lr");
  EXPECT_EQ(FieldOf("env: {observation: {stack_k: 9}}"), "env.observation.stack_k");
  EXPECT_EQ(FieldOf("env: {observation: {stack_kk: 2}}"), "env.observation.stack_kk");
  EXPECT_EQ(FieldOf("env: {num_agents: 17}"), "env.num_agents");
  EXPECT_EQ(FieldOf("env: {estimator: {covariance_model: angular}}"),
            "env.estimator.covariance_model");
  EXPECT_EQ(FieldOf("env: {reward: {path: clean}}"), "env.reward.path");
  EXPECT_EQ(FieldOf("env: {curriculum: {step_scale: 0}}"), "env.curriculum.step_scale");
  EXPECT_EQ(FieldOf("run: {envs: 0}"), "run.envs");
  EXPECT_EQ(FieldOf("run: {wall_s: -1}"), "run.wall_s");
  EXPECT_EQ(FieldOf("run: {budget: 3}"), "run.budget");
  EXPECT_EQ(FieldOf("run: {steps: many}"), "run.steps");
  EXPECT_EQ(FieldOf("run: {steps: -1}"), "run.steps");
  EXPECT_EQ(FieldOf("run: {env_threads: 257}"), "run.env_threads");
  EXPECT_EQ(FieldOf("run: {checkpoint_every: -1}"), "run.checkpoint_every");
  EXPECT_EQ(testing::ErrorText([] { LoadTrainFile(YAML::Load("run: {env: 4}")); }),
            "run.env: unknown field (did you mean 'envs'?)");
  EXPECT_EQ(testing::ErrorText([] { LoadTrainFile(YAML::Load("trainr: {}")); }),
            "trainr: unknown field (did you mean 'trainer'?)");
  EXPECT_EQ(testing::ErrorText([] { LoadTrainFile(YAML::Load("env: {}\nrun: {}\nenv: {}\n")); }),
            "env: key given twice in one mapping (lines 1 and 3)");
  EXPECT_EQ(testing::ErrorText([] { LoadTrainFile(YAML::Load("env: {num_agents: 17}")); }),
            "env.num_agents: value 17 outside valid range [2, 16]");
}

// The resolved run file datri-train writes as train.yaml reads back to the same run.
TEST(TrainFile, EveryFieldRoundTripsThroughTheWriter) {
  TrainFile t;
  t.env = world::samples::NonDefaultEnv();
  t.trainer = samples::NonDefaultTrainConfig();
  t.run = {4096, 3, 123456, 60.5, 7};
  testing::ExpectRoundTrip(t);
  EXPECT_TRUE(LoadTrainFile(YAML::Load(TrainFileToYaml(t))) == t);
}

TEST(TrainFile, ReadsAllThreeSections) {
  const TrainFile t = LoadTrainFile(YAML::Load(
      "env: {observation: {use_aoi: false}, curriculum: {step_scale: 0.5}}\n"
      "trainer: {architecture: mlp, rollout_length: 32, sequence_length: 16}\n"
      "run: {envs: 4096, steps: 123, wall_s: 60, checkpoint_every: 3, env_threads: 2}\n"));
  EXPECT_FALSE(t.env.observation.use_aoi);
  EXPECT_EQ(t.env.curriculum.step_scale, 0.5);
  EXPECT_EQ(t.trainer.architecture, "mlp");
  EXPECT_EQ(t.trainer.rollout_length, 32);
  EXPECT_EQ(t.run.envs, 4096);
  EXPECT_EQ(t.run.steps, 123);
  EXPECT_EQ(t.run.wall_s, 60.0);
  EXPECT_EQ(t.run.checkpoint_every, 3);
  EXPECT_EQ(t.run.env_threads, 2);
  // An empty file is the defaults.
  const TrainFile d = LoadTrainFile(YAML::Load(""));
  EXPECT_EQ(d.run.envs, 1024);
  EXPECT_TRUE(d.env.observation.use_aoi);
}

// The five conditions: each differs from noisy.yaml in its own setting(s) only (compared
// through the canonical TrainConfig text and the env summary line).
TEST(TrainFile, ShippedConditionsDifferOnlyInTheirSetting) {
  const std::string dir = DATRI_SOURCE_DIR "/trainer/configs/";
  const TrainFile noisy = LoadTrainFileFromPath(dir + "noisy.yaml");
  EXPECT_EQ(noisy.env.reward.path, agents::RewardPath::kPerception);
  EXPECT_TRUE(noisy.env.observation.use_aoi);
  EXPECT_EQ(noisy.env.estimator.covariance_model, estimator::CovarianceModel::kMultiSource);
  EXPECT_EQ(noisy.trainer.architecture, "gru");
  EXPECT_EQ(noisy.env.observation.stack_k, 1);

  TrainFile t = LoadTrainFileFromPath(dir + "clean.yaml");
  EXPECT_EQ(t.env.reward.path, agents::RewardPath::kPrivileged);
  t.env.reward.path = noisy.env.reward.path;
  EXPECT_EQ(world::SummarizeEnvConfig(t.env), world::SummarizeEnvConfig(noisy.env));
  EXPECT_EQ(TrainConfigToYaml(t.trainer), TrainConfigToYaml(noisy.trainer));

  t = LoadTrainFileFromPath(dir + "no_aoi.yaml");
  EXPECT_FALSE(t.env.observation.use_aoi);
  t.env.observation.use_aoi = true;
  EXPECT_EQ(world::SummarizeEnvConfig(t.env), world::SummarizeEnvConfig(noisy.env));
  EXPECT_EQ(TrainConfigToYaml(t.trainer), TrainConfigToYaml(noisy.trainer));

  t = LoadTrainFileFromPath(dir + "angular_only.yaml");
  EXPECT_EQ(t.env.estimator.covariance_model, estimator::CovarianceModel::kAngularOnly);
  t.env.estimator.covariance_model = noisy.env.estimator.covariance_model;
  EXPECT_EQ(world::SummarizeEnvConfig(t.env), world::SummarizeEnvConfig(noisy.env));
  EXPECT_EQ(TrainConfigToYaml(t.trainer), TrainConfigToYaml(noisy.trainer));

  t = LoadTrainFileFromPath(dir + "mlp_stacked.yaml");
  EXPECT_EQ(t.trainer.architecture, "mlp");
  EXPECT_EQ(t.trainer.mlp_width, 256);
  EXPECT_EQ(t.trainer.mlp_layers, 3);
  EXPECT_EQ(t.env.observation.stack_k, 4);
  EXPECT_EQ(t.env.observation.stack_skip, 10);
  t.trainer.architecture = "gru";
  t.env.observation.stack_k = 1;
  EXPECT_EQ(world::SummarizeEnvConfig(t.env), world::SummarizeEnvConfig(noisy.env));
  EXPECT_EQ(TrainConfigToYaml(t.trainer), TrainConfigToYaml(noisy.trainer));
}

// Every run file in trainer/configs (the conditions and the shipped policy's warm-start stages)
// loads and validates; the stages train the paper's noisy condition (perception reward, AoI, GRU,
// multi-source covariance) and hand over at the updates their imitation_updates say.
TEST(TrainFile, EveryShippedConfigLoads) {
  const std::filesystem::path dir = DATRI_SOURCE_DIR "/trainer/configs";
  int n = 0;
  for (const auto& e : std::filesystem::recursive_directory_iterator(dir)) {
    if (e.path().extension() != ".yaml") continue;
    SCOPED_TRACE(e.path().string());
    EXPECT_NO_THROW(LoadTrainFileFromPath(e.path().string()));
    ++n;
  }
  EXPECT_GE(n, 8);
  const std::string ws = DATRI_SOURCE_DIR "/trainer/configs/warmstart/";
  const TrainFile s1 = LoadTrainFileFromPath(ws + "1_imitation.yaml");
  const TrainFile s2 = LoadTrainFileFromPath(ws + "2_dagger.yaml");
  const TrainFile s3 = LoadTrainFileFromPath(ws + "3_ppo.yaml");
  for (const TrainFile* t : {&s1, &s2, &s3}) {
    EXPECT_EQ(t->env.reward.path, agents::RewardPath::kPerception);
    EXPECT_TRUE(t->env.observation.use_aoi);
    EXPECT_EQ(t->trainer.architecture, "gru");
    EXPECT_EQ(t->env.estimator.covariance_model, estimator::CovarianceModel::kMultiSource);
  }
  EXPECT_EQ(s1.trainer.imitation_updates * s1.trainer.rollout_length, s1.run.steps);
  EXPECT_EQ(s2.trainer.imitation_updates * s2.trainer.rollout_length, s2.run.steps);
  EXPECT_EQ(s3.trainer.imitation_updates, s2.trainer.imitation_updates);  // PPO from there on
}

TEST(TrainFile, CurveCsvHasOneColumnPerValue) {
  std::ostringstream os;
  WriteCurveHeader(os);
  CurveRow r;
  r.update = 2;
  r.global_step = 128;
  r.env_steps = 128 * 64;
  r.levels[3] = 0.25;
  WriteCurveRow(os, r);
  std::istringstream is(os.str());
  std::string header, row;
  std::getline(is, header);
  std::getline(is, row);
  auto count = [](const std::string& s) { return std::count(s.begin(), s.end(), ',') + 1; };
  EXPECT_EQ(count(header), 20 + world::kNumCurriculumDims);
  EXPECT_EQ(count(header), count(row));
  EXPECT_EQ(row.substr(0, 12), "2,128,8192,0");
  EXPECT_NE(header.find("level_observation_noise"), std::string::npos);
}

// The fields of one CSV line, empty ones kept.
std::vector<std::string> Fields(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string f;
  while (std::getline(ss, f, ',')) out.push_back(f);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

// An update in which no episode ended must not log a return, a validity and a length of 0 (it
// plots as a drop to zero): those fields are empty, the others are written; with an episode they
// hold the values. Columns found by name in the header.
TEST(TrainFile, CurveRowWithoutEpisodesLeavesEpisodeFieldsEmpty) {
  std::ostringstream os;
  WriteCurveHeader(os);
  CurveRow none;
  none.mean_reward = 0.5;
  none.episode_return = 3.0;  // stale values that must not be written
  none.valid_rate = 0.7;
  none.episode_length = 9.0;
  WriteCurveRow(os, none);
  CurveRow some = none;
  some.episodes = 2;
  WriteCurveRow(os, some);
  std::istringstream is(os.str());
  std::string h, a, b;
  std::getline(is, h);
  std::getline(is, a);
  std::getline(is, b);
  const auto header = Fields(h), row_none = Fields(a), row_some = Fields(b);
  ASSERT_EQ(row_none.size(), header.size());
  ASSERT_EQ(row_some.size(), header.size());
  auto at = [&](const std::vector<std::string>& row, const std::string& name) {
    const auto it = std::find(header.begin(), header.end(), name);
    EXPECT_NE(it, header.end()) << name;
    return it == header.end() ? std::string("?") : row[it - header.begin()];
  };
  for (const char* name : {"episode_return", "valid_tri_rate", "episode_length"}) {
    EXPECT_EQ(at(row_none, name), "") << name;
    EXPECT_NE(at(row_some, name), "") << name;
  }
  EXPECT_EQ(at(row_none, "mean_reward"), "0.5");
  EXPECT_EQ(at(row_none, "episodes"), "0");
  EXPECT_EQ(at(row_some, "episode_return"), "3");
  EXPECT_EQ(at(row_some, "valid_tri_rate"), "0.7");
}

// --set on a run file (datri-train): the section (env, trainer, run) may be left out wherever
// only one section has the field.
TEST(TrainFile, SetKeysWithOrWithoutTheirSectionGiveTheSameRunFile) {
  auto load = [](const std::vector<std::string>& sets) {
    YAML::Node root = YAML::Load("trainer: {gamma: 0.95}");
    ApplyYamlOverrides(root, sets, SectionsOf<TrainFile>());
    return LoadTrainFile(root);
  };
  const TrainFile full =
      load({"env.spawn.max_pointing_error_deg=40", "trainer.rollout_length=64", "run.envs=8"});
  const TrainFile short_keys =
      load({"spawn.max_pointing_error_deg=40", "rollout_length=64", "envs=8"});
  EXPECT_EQ(short_keys, full);
  EXPECT_EQ(full.env.spawn.max_pointing_error_deg, 40);
  EXPECT_EQ(full.trainer.rollout_length, 64);
  EXPECT_EQ(full.run.envs, 8);
  EXPECT_EQ(full.trainer.gamma, 0.95);  // the file's other fields stay
  EXPECT_EQ(testing::ErrorText([&] { load({"rollout_lenght=64"}); }),
            "rollout_lenght: unknown section or field (did you mean 'rollout_length'?)");
}

}  // namespace
}  // namespace datri::trainer
