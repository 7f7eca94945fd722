// --set KEY=VALUE overrides: the tree they produce equals the same YAML written by hand, values
// keep their YAML types, and malformed assignments fail with the key named.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <string>

#include "agents/core/base/config_error.h"
#include "agents/core/base/yaml_override.h"

namespace datri {
namespace {

std::string Text(const YAML::Node& n) { return YAML::Dump(n); }

std::string FieldOfError(YAML::Node root, const std::string& assignment) {
  try {
    ApplyYamlOverrides(root, {assignment});
  } catch (const ConfigError& e) {
    return e.field();
  }
  return "(no error)";
}

TEST(YamlOverride, SetsAnExistingFieldAndKeepsTheRest) {
  YAML::Node root = YAML::Load("env: {spawn: {max_pointing_error_deg: 25, min_range_m: 40}}\n"
                               "trainer: {actor_lr: 5.0e-4}");
  ApplyYamlOverrides(root, {"env.spawn.max_pointing_error_deg=90"});
  EXPECT_EQ(Text(root), Text(YAML::Load("env: {spawn: {max_pointing_error_deg: 90, min_range_m: 40}}\n"
                                        "trainer: {actor_lr: 5.0e-4}")));
}

TEST(YamlOverride, CreatesMissingMappingsOnTheWay) {
  YAML::Node root = YAML::Load("trainer: {actor_lr: 5.0e-4}");
  ApplyYamlOverrides(root, {"env.reward.s_tri=2", "run.envs=64"});
  // Created mappings are block style; compare with the same tree written that way.
  EXPECT_EQ(Text(root), Text(YAML::Load("trainer: {actor_lr: 5.0e-4}\n"
                                        "env:\n  reward:\n    s_tri: 2\nrun:\n  envs: 64\n")));
  YAML::Node empty;
  ApplyYamlOverrides(empty, {"a.b=1"});
  EXPECT_EQ(empty["a"]["b"].as<int>(), 1);
}

TEST(YamlOverride, AnEmptyMappingIsFilledIn) {
  YAML::Node root = YAML::Load("env:\nsystem: {dds: cyclonedds}");
  ApplyYamlOverrides(root, {"env.spawn.max_pointing_error_deg=90"});
  EXPECT_EQ(root["env"]["spawn"]["max_pointing_error_deg"].as<int>(), 90);
  EXPECT_EQ(root["system"]["dds"].as<std::string>(), "cyclonedds");
}

TEST(YamlOverride, ValuesAreParsedAsYaml) {
  YAML::Node root;
  ApplyYamlOverrides(root, {"n=1e-4", "flag=false", "name=perception", "v=[1, 2.5, 3]",
                            "m={x: 1}", "s='90'"});
  EXPECT_DOUBLE_EQ(root["n"].as<double>(), 1e-4);
  EXPECT_FALSE(root["flag"].as<bool>());
  EXPECT_EQ(root["name"].as<std::string>(), "perception");
  ASSERT_TRUE(root["v"].IsSequence());
  EXPECT_DOUBLE_EQ(root["v"][1].as<double>(), 2.5);
  EXPECT_EQ(root["m"]["x"].as<int>(), 1);
  EXPECT_EQ(root["s"].as<std::string>(), "90");
}

TEST(YamlOverride, LaterAssignmentsWinAndEqualsSignsInTheValueSurvive) {
  YAML::Node root;
  ApplyYamlOverrides(root, {"a=1", "a=2", "b=x=y"});
  EXPECT_EQ(root["a"].as<int>(), 2);
  EXPECT_EQ(root["b"].as<std::string>(), "x=y");
}

TEST(YamlOverride, MalformedAssignmentsNameTheKey) {
  EXPECT_EQ(FieldOfError(YAML::Node(), "no_equals_sign"), "--set 'no_equals_sign'");
  EXPECT_EQ(FieldOfError(YAML::Node(), "env..spawn=1"), "--set 'env..spawn=1'");
  EXPECT_EQ(FieldOfError(YAML::Node(), "=1"), "--set '=1'");
  EXPECT_EQ(FieldOfError(YAML::Node(), "env.x="), "env.x");
  EXPECT_EQ(FieldOfError(YAML::Node(), "env.x=[1, 2"), "env.x");
}

TEST(YamlOverride, ThroughAScalarFailsAtThatField) {
  const YAML::Node root = YAML::Load("env: {episode_s: 30}");
  EXPECT_EQ(FieldOfError(YAML::Clone(root), "env.episode_s.x=1"), "env.episode_s");
  YAML::Node unchanged = YAML::Clone(root);
  EXPECT_THROW(ApplyYamlOverrides(unchanged, {"env.episode_s.x=1"}), ConfigError);
  EXPECT_EQ(unchanged["env"]["episode_s"].as<int>(), 30);
}

}  // namespace
}  // namespace datri
