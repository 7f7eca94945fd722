// --set KEY=VALUE overrides: the tree they produce equals the same YAML written by hand, values
// keep their YAML types, and malformed assignments fail with the key named.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cstdio>
#include <string>
#include <utility>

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

// --set with or without the leading section (QualifyAssignment), on sections shaped like a
// scenario's: the short key builds the same tree as the full one.
const ConfigSections kSections = {{"env", {"num_agents", "spawn", "seed"}},
                                  {"system", {"episodes", "seed", "policy"}},
                                  {"run", {"envs"}}};

std::string SetError(const std::string& assignment) {
  try {
    YAML::Node root;
    ApplyYamlOverrides(root, {assignment}, kSections);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(SetSections, KeyWithoutItsSectionIsTheSameAssignment) {
  const std::pair<const char*, const char*> pairs[] = {
      {"spawn.max_pointing_error_deg=90", "env.spawn.max_pointing_error_deg=90"},
      {"episodes=5", "system.episodes=5"},
      {"envs=8", "run.envs=8"},
      {"spawn={min_range_m: 3}", "env.spawn={min_range_m: 3}"}};
  for (const auto& [short_key, full_key] : pairs) {
    YAML::Node a, b, by_root;
    ApplyYamlOverrides(a, {short_key}, kSections);
    ApplyYamlOverrides(b, {full_key}, kSections);
    ApplyYamlOverrides(by_root, {full_key});  // a full key is a path from the root, as before
    EXPECT_EQ(Text(a), Text(b)) << short_key;
    EXPECT_EQ(Text(b), Text(by_root)) << full_key;
  }
}

TEST(SetSections, FieldOfSeveralSectionsNeedsItsSection) {
  EXPECT_EQ(SetError("seed=3"), "seed: is a field of several sections; write env.seed or system.seed");
  EXPECT_EQ(SetError("system.seed=3"), "");
}

TEST(SetSections, UnknownNameSuggestsTheClosestSectionOrField) {
  EXPECT_EQ(SetError("epsiodes=5"),
            "epsiodes: unknown section or field (did you mean 'episodes'?)");
  EXPECT_EQ(SetError("sytem.episodes=5"),
            "sytem.episodes: unknown section or field (did you mean 'system'?)");
  EXPECT_EQ(SetError("throughput=5"), "throughput: unknown section or field");
}

TEST(SetSections, ASectionAloneIsNotAField) {
  EXPECT_EQ(SetError("env=3"), "env: is a section; set one of its fields, e.g. env.num_agents=...");
}

// ReadYamlFile rejects a key given twice in any mapping of the file, naming the file, the line
// of the second key and the dotted path (yaml-cpp itself keeps both and answers with the first).
std::string FileError(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "/" + name;
  {
    std::FILE* f = std::fopen(path.c_str(), "w");
    EXPECT_NE(f, nullptr);
    std::fputs(text.c_str(), f);
    std::fclose(f);
  }
  std::string error;
  try {
    ReadYamlFile(path);
  } catch (const ConfigError& e) {
    error = e.what();
  }
  std::remove(path.c_str());
  return error.empty() ? error : error.substr(::testing::TempDir().size() + 1);
}

TEST(YamlFile, DuplicateKeyNamesFileLineAndPath) {
  EXPECT_EQ(FileError("dup_nested.yaml",
                      "env:\n  spawn:\n    min_range_m: 5\n    max_range_m: 60\n"
                      "    min_range_m: 8\nsystem: {episodes: 3}\n"),
            "dup_nested.yaml:5: env.spawn.min_range_m: key given twice in one mapping (first at "
            "line 3)");
  EXPECT_EQ(FileError("dup_top.yaml", "system: {episodes: 3}\nenv: {}\nsystem: {}\n"),
            "dup_top.yaml:3: system: key given twice in one mapping (first at line 1)");
  EXPECT_EQ(FileError("dup_list.yaml",
                      "curriculum:\n  ramps:\n    - {name: a, end_step: 1}\n"
                      "    - {name: b, end_step: 2, name: c}\n"),
            "dup_list.yaml:4: curriculum.ramps[1].name: key given twice in one mapping (first at "
            "line 4)");
  // The same key in two different mappings is no duplicate.
  EXPECT_EQ(FileError("no_dup.yaml", "a: {x: 1}\nb: {x: 2}\n"), "");
}

}  // namespace
}  // namespace datri
