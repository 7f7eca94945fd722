#include <gtest/gtest.h>

#include "agents/core/base/config_error.h"
#include "trainer/core/env/curriculum.h"

namespace datri::trainer {
namespace {

TEST(Curriculum, RampsFollowThePaperPhases) {
  const CurriculumConfig c;
  auto at = [&](double step, CurriculumDim d) { return Level(LevelsAt(c, step), d); };
  // Phase 1: pointing ramps over 0..60k.
  EXPECT_DOUBLE_EQ(at(0, CurriculumDim::kInitialPointing), 0.0);
  EXPECT_DOUBLE_EQ(at(30'000, CurriculumDim::kInitialPointing), 0.5);
  EXPECT_DOUBLE_EQ(at(60'000, CurriculumDim::kInitialPointing), 1.0);
  // Phase 2: target motion and triangulation reward over 20k..100k.
  EXPECT_DOUBLE_EQ(at(20'000, CurriculumDim::kTargetMotion), 0.0);
  EXPECT_DOUBLE_EQ(at(60'000, CurriculumDim::kTriangulationReward), 0.5);
  // Phase 3: noise, delay, dropout, randomisation over 80k..200k; nothing before.
  for (auto d : {CurriculumDim::kObservationNoise, CurriculumDim::kCommDelay,
                 CurriculumDim::kCommDropout, CurriculumDim::kDetectionDropout,
                 CurriculumDim::kDynamicsRandomization}) {
    EXPECT_DOUBLE_EQ(at(79'999, d), 0.0);
    EXPECT_DOUBLE_EQ(at(140'000, d), 0.5);
    EXPECT_DOUBLE_EQ(at(1e9, d), 1.0);
  }
}

TEST(Curriculum, StepScaleAndPinning) {
  CurriculumConfig c;
  c.step_scale = 0.01;  // 200k -> 2k
  EXPECT_DOUBLE_EQ(Level(LevelsAt(c, 1'400), CurriculumDim::kCommDelay), 0.5);
  c.pinned_level = 0.75;
  for (double l : LevelsAt(c, 0)) EXPECT_DOUBLE_EQ(l, 0.75);
}

TEST(Curriculum, YamlErrorsNameTheField) {
  try {
    LoadCurriculumConfig(YAML::Load("comm_delay: {start_step: 10, end_step: 5}"), "curriculum");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), "curriculum.comm_delay.end_step");
  }
  try {
    LoadCurriculumConfig(YAML::Load("comm_delays: {}"), "curriculum");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), "curriculum.comm_delays");
  }
  const auto c = LoadCurriculumConfig(YAML::Load("target_motion: {start_step: 0, end_step: 10}"),
                                      "curriculum");
  EXPECT_DOUBLE_EQ(Level(LevelsAt(c, 5), CurriculumDim::kTargetMotion), 0.5);
}

}  // namespace
}  // namespace datri::trainer
