// The world's configuration (world::EnvConfig and its episode and curriculum sections) and the
// scenario file of the distributed system: every struct survives the writer -> reader round trip
// with all fields changed, an out-of-range value names its full dotted path, unknown keys get a
// suggestion and duplicated keys are rejected. The shipped scenarios read back from their
// resolved form as the same scenario. A file without either section is no scenario, and a whole
// system runs no more agents than its nodes hold.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "agents/core/base/yaml_config.h"
#include "agents/world/env_config.h"
#include "idl/runtime/scenario.h"
#include "tests/unit/config_test_util.h"
#include "tests/unit/env/config_samples.h"

namespace datri::world {
namespace {

using testing::ErrorText;
using testing::ExpectRoundTrip;
using testing::LoadErrorField;

TEST(WorldConfig, EverySectionRoundTripsThroughTheWriter) {
  ExpectRoundTrip(samples::NonDefaultTermination());
  ExpectRoundTrip(samples::NonDefaultSpawn());
  ExpectRoundTrip(samples::NonDefaultCurriculum());
  const EnvConfig env = samples::NonDefaultEnv();
  EXPECT_NO_THROW(Validate(env));
  ExpectRoundTrip(env);
  // The defaults too: a resolved file of an untouched config is the untouched config.
  EXPECT_TRUE(testing::RoundTrip(EnvConfig{}) == EnvConfig{});
}

TEST(WorldConfig, OutOfRangeValuesNameTheirFullPath) {
  EXPECT_EQ(LoadErrorField<EnvConfig>("{termination: {max_altitude_m: 1}}", "env"),
            "env.termination.max_altitude_m");  // must be > min_altitude_m = 2
  EXPECT_EQ(LoadErrorField<EnvConfig>("{termination: {crash_distance_m: 0}}", "env"),
            "env.termination.crash_distance_m");
  EXPECT_EQ(LoadErrorField<EnvConfig>("{spawn: {max_range_m: 30}}", "env"),
            "env.spawn.max_range_m");  // below min_range_m = 40
  EXPECT_EQ(LoadErrorField<EnvConfig>("{spawn: {max_pointing_error_deg: 181}}", "env"),
            "env.spawn.max_pointing_error_deg");
  EXPECT_EQ(LoadErrorField<EnvConfig>("{curriculum: {comm_delay: {start_step: 10, end_step: 5}}}",
                                      "env"),
            "env.curriculum.comm_delay.end_step");
  EXPECT_EQ(LoadErrorField<EnvConfig>("{curriculum: {target_motion: {to: 1.5}}}", "env"),
            "env.curriculum.target_motion.to");
  EXPECT_EQ(LoadErrorField<EnvConfig>("{curriculum: {pinned_level: 1.5}}", "env"),
            "env.curriculum.pinned_level");
  EXPECT_EQ(LoadErrorField<EnvConfig>("{curriculum: {pinned_level: -3}}", "env"), "<no error>");
  EXPECT_EQ(LoadErrorField<EnvConfig>("{num_agents: 1}", "env"), "env.num_agents");
  EXPECT_EQ(LoadErrorField<EnvConfig>("{dt_s: 0.1, episode_s: 0.05}", "env"), "env.episode_s");
  EXPECT_EQ(LoadErrorField<EnvConfig>("{target: {speed: 101}}", "env"), "env.target.speed");
  EXPECT_EQ(ErrorText([] {
              LoadEnvConfig(YAML::Load("channel: {inter_agent: {latency: {std_s: -1}}}"), "env");
            }),
            "env.channel.inter_agent.latency.std_s: value -1 must be > 0 and <= 3600");
  EXPECT_EQ(ErrorText([] { LoadEnvConfig(YAML::Load("spawn: {min_range_m: 0}")); }),
            "spawn.min_range_m: value 0 must be > 0 and <= 1e+300");
}

TEST(WorldConfig, UnknownAndDuplicatedKeys) {
  EXPECT_EQ(ErrorText([] { LoadEnvConfig(YAML::Load("observaton: {use_aoi: false}")); }),
            "observaton: unknown field (did you mean 'observation'?)");
  EXPECT_EQ(ErrorText([] { LoadEnvConfig(YAML::Load("curriculum: {comm_delays: {}}"), "env"); }),
            "env.curriculum.comm_delays: unknown field (did you mean 'comm_delay'?)");
  EXPECT_EQ(ErrorText([] {
              LoadEnvConfig(YAML::Load("spawn:\n  min_range_m: 30\n  min_range_m: 50\n"), "env");
            }),
            "env.spawn.min_range_m: key given twice in one mapping (lines 2 and 3)");
  EXPECT_EQ(LoadErrorField<EnvConfig>("reward: {}\nreward: {s_tri: 1}\n", ""), "reward");
}

runtime::Scenario NonDefaultScenario() {
  runtime::Scenario s;
  s.env = samples::NonDefaultEnv();
  runtime::SystemConfig& y = s.system;
  y.network = runtime::Network::kDirect;
  y.dds = "cyclonedds";
  // The vendor of dds: security (on below) needs one vendor for all.
  y.dds_override = {{"channel", "cyclonedds"}, {"agent_1", "cyclonedds"}};
  y.domain_id = 42;
  y.policy = "policies/x.policy";
  y.episodes = 7;
  y.episode_s = s.env.episode_s;  // the scenario sets env.episode_s from it
  y.time_scale = 2.5;
  y.online_training = true;
  y.trainer_config = "trainer.yaml";
  y.output = "out/x";
  y.estimator_id = 120;
  y.deterministic = false;
  y.seed = 99;
  y.curriculum_level = s.env.curriculum.pinned_level;  // and the pinned level from this
  y.settle_s = 3.0;
  y.restart = runtime::Restart::kOnFailure;
  y.max_restarts = 5;
  y.channel_nice = 5;
  y.channel_realtime_priority = 0;
  y.security = {true, "certs"};
  return s;
}

// Lockstep needs the emulated network and no restarts, so no one valid scenario changes all
// three: one sample changes the network and the restart policy, the other lockstep.
TEST(ScenarioConfig, RoundTripsThroughTheWriter) {
  runtime::Scenario direct = NonDefaultScenario();
  runtime::Scenario lockstep = NonDefaultScenario();
  lockstep.system.network = runtime::Network::kEmulated;
  lockstep.system.lockstep = true;
  lockstep.system.restart = runtime::Restart::kNever;
  EXPECT_EQ(testing::FieldsLeftAsIn(direct.system), std::vector<std::string>{"lockstep"});
  EXPECT_EQ(testing::FieldsLeftAsIn(lockstep.system),
            (std::vector<std::string>{"network", "restart"}));
  for (const runtime::Scenario& s : {direct, lockstep}) {
    const runtime::Scenario back = runtime::ScenarioFromYaml(ToYaml(s), "");
    EXPECT_EQ(ToYamlText(back), ToYamlText(s));
    EXPECT_TRUE(back.system == s.system);
    EXPECT_TRUE(back.env == s.env);
  }
}

// The resolved form of every shipped scenario (what a run could record) is the same scenario.
TEST(ScenarioConfig, ShippedScenariosReadBackFromTheirResolvedForm) {
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator(DATRI_SOURCE_DIR "/deploy/scenarios")) {
    if (e.path().extension() != ".yaml") continue;
    SCOPED_TRACE(e.path().string());
    const runtime::Scenario s = runtime::LoadScenario(e.path().string());
    const runtime::Scenario back =
        runtime::ScenarioFromYaml(YAML::Load(ToYamlText(s)), e.path().string());
    EXPECT_TRUE(back.env == s.env);
    EXPECT_TRUE(back.system == s.system);
    ++n;
  }
  EXPECT_GE(n, 5);
}

std::string ScenarioError(const std::string& yaml) {
  return ErrorText([&] { runtime::ScenarioFromYaml(YAML::Load(yaml), ""); });
}

TEST(ScenarioConfig, ErrorsNameTheFullPath) {
  EXPECT_EQ(ScenarioError("system: {dds: inproc}"),
            "system.dds: inproc cannot cross processes; use fastdds or cyclonedds");
  EXPECT_EQ(ScenarioError("system: {dds_override: {agnt_1: cyclonedds}}"),
            "system.dds_override.agnt_1: unknown process (target, channel, estimator, launcher, "
            "trainer, agent_<i>)");
  EXPECT_EQ(ScenarioError("system: {dds_override: {channel: zenoh}}"),
            "system.dds_override.channel: expected fastdds or cyclonedds, got 'zenoh'");
  EXPECT_EQ(ScenarioError("system: {domain_id: 300}"),
            "system.domain_id: value 300 outside valid range [0, 232]");
  EXPECT_EQ(ScenarioError("system: {network: emulatd}"),
            "system.network: unknown value 'emulatd' (expected one of emulated, direct) (did you "
            "mean 'emulated'?)");
  EXPECT_EQ(ScenarioError("system: {episode_s: 0}"),
            "system.episode_s: value 0 outside valid range [0.001, 3600]");
  EXPECT_EQ(ScenarioError("system: {policy: ''}"), "system.policy: must be 'scripted' or a file");
  EXPECT_EQ(ScenarioError("system: {curriculum_level: 2}"),
            "system.curriculum_level: value 2 outside valid range [0, 1]");
  EXPECT_EQ(ScenarioError("env: {num_agents: 17}"),
            "env.num_agents: value 17 outside valid range [2, 16]");
  EXPECT_EQ(ScenarioError("system: {network: direct, lockstep: true}"),
            "system.lockstep: needs network: emulated (the channel paces the steps)");
  EXPECT_EQ(ScenarioError("system: {lockstep: true, restart: on-failure}"),
            "system.restart: on-failure needs the wall clock: a lockstep run cannot rejoin a step "
            "a process lost (use restart: never with lockstep)");
  EXPECT_EQ(ScenarioError("system: {restart: always}"),
            "system.restart: unknown value 'always' (expected one of never, on-failure)");
  EXPECT_EQ(ScenarioError("system: {restart: on-failure, max_restarts: 0}"),
            "system.max_restarts: value 0 outside valid range [1, 100]");
  EXPECT_EQ(ScenarioError("system: {channel_nice: -21}"),
            "system.channel_nice: value -21 outside valid range [-20, 19]");
  EXPECT_EQ(ScenarioError("system: {channel_realtime_priority: 100}"),
            "system.channel_realtime_priority: value 100 outside valid range [0, 99]");
  EXPECT_EQ(ScenarioError("system: {dds_override: {agent_1: cyclonedds}, security: {enabled: true}}"),
            "system.security.enabled: DDS Security needs one vendor for every process, but agent_1 "
            "uses cyclonedds and the others fastdds: secured Fast DDS 2.9 and Cyclone DDS 0.10 "
            "participants fail their handshake whenever Fast DDS begins it (deploy/README.md, "
            "\"DDS Security\")");
  EXPECT_EQ(ScenarioError("system: {dds_override: {agent_1: fastdds}, security: {enabled: true}}"),
            "<no error>");
  EXPECT_EQ(ScenarioError("system: {domain_id: 231, security: {enabled: true}}"),
            "system.security.enabled: DDS Security needs a domain id of at most 230, but "
            "system.domain_id is 231 (the governance of make-certs.sh covers 0..230)");
  EXPECT_EQ(ScenarioError("system: {domain_id: 231, security: {enabled: false}}"), "<no error>");
  EXPECT_EQ(ScenarioError("sytem: {}"), "sytem: unknown field (did you mean 'system'?)");
  EXPECT_EQ(ScenarioError("[1, 2]"), "<root>: scenario must be a mapping");
  // system.episode_s replaces env.episode_s before the one validation: 10 s of 0.5 s steps.
  EXPECT_EQ(ScenarioError("env: {episode_s: 0.1, dt_s: 0.5}\nsystem: {episode_s: 10}"),
            "<no error>");
}

// The scripted baseline has no log-probabilities, so online training of it is refused under the
// policy's field, in either order of the keys; a policy file, or no training, is fine.
TEST(ScenarioConfig, OnlineTrainingNeedsAPolicyFile) {
  const std::string refused =
      "system.policy: scripted cannot be trained online (system.online_training is true): give a "
      "policy file, e.g. trainer/policies/paper_noisy.policy, or a fresh one from datri-trainer "
      "--export-init";
  EXPECT_EQ(ScenarioError("system: {online_training: true, policy: scripted}"), refused);
  EXPECT_EQ(ScenarioError("system: {policy: scripted, online_training: true}"), refused);
  EXPECT_EQ(ScenarioError("system: {online_training: true}"), refused);  // the default policy
  EXPECT_EQ(ScenarioError("system: {online_training: true, policy: a.policy}"), "<no error>");
  EXPECT_EQ(ScenarioError("system: {online_training: false, policy: scripted}"), "<no error>");
}

// --set on a scenario (every node and datri-launch): a key without its section is the key under
// the one section that has that field; a field of both sections must say which.
TEST(ScenarioFile, SetKeysWithOrWithoutTheirSectionGiveTheSameScenario) {
  const std::string file = std::string(DATRI_SOURCE_DIR) + "/deploy/scenarios/smoke.yaml";
  const runtime::Scenario full = runtime::LoadScenario(
      file, {"system.episodes=4", "env.spawn.max_pointing_error_deg=40", "env.world=easy"});
  const runtime::Scenario short_keys =
      runtime::LoadScenario(file, {"episodes=4", "spawn.max_pointing_error_deg=40", "world=easy"});
  EXPECT_EQ(ToYamlText(short_keys), ToYamlText(full));
  EXPECT_EQ(full.system.episodes, 4);
  EXPECT_EQ(full.env.spawn.max_pointing_error_deg, 40);
  EXPECT_EQ(full.env.world, "easy");
  EXPECT_EQ(ErrorText([&] { runtime::LoadScenario(file, {"episode_s=5"}); }),
            "episode_s: is a field of several sections; write system.episode_s or env.episode_s");
  EXPECT_EQ(ErrorText([&] { runtime::LoadScenario(file, {"episods=5"}); }),
            "episods: unknown section or field (did you mean 'episodes'?)");
}

// The certificates' folder is found from the scenario file, as its policy is.
TEST(ScenarioFile, SecurityDirIsRelativeToTheScenarioFile) {
  const std::string dir = std::string(DATRI_SOURCE_DIR) + "/deploy/scenarios";
  const runtime::Scenario s = runtime::LoadScenario(
      dir + "/smoke.yaml", {"system.security.enabled=true", "system.security.dir=no_such_certs"});
  EXPECT_TRUE(s.system.security.enabled);
  EXPECT_EQ(s.SecurityDirPath(), dir + "/no_such_certs");
  EXPECT_EQ(runtime::LoadScenario(dir + "/smoke.yaml").SecurityDirPath(), "");
}

// A scenario file in a fresh folder (removed at the end of the test).
class ScenarioFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("datri-scenario-" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
            "-" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string Write(const std::string& name, const std::string& text) const {
    const std::string path = (dir_ / name).string();
    std::ofstream(path) << text;
    return path;
  }
  std::filesystem::path dir_;
};

// An empty or comments-only file used to run the whole default scenario.
TEST_F(ScenarioFileTest, AFileWithoutEnvOrSystemIsRefusedByName) {
  for (const char* text : {"", "# comments only\n# system: {episodes: 1}\n", "episodes: 3\n"}) {
    const std::string file = Write("not_a_scenario.yaml", text);
    SCOPED_TRACE(text);
    EXPECT_EQ(ErrorText([&] { runtime::LoadScenario(file); }),
              file + ": not a scenario: it has neither an `env:` nor a `system:` section");
    // --set cannot stand in for the file's sections.
    EXPECT_NE(ErrorText([&] { runtime::LoadScenario(file, {"system.episodes=1"}); }), "<no error>");
  }
  EXPECT_EQ(ErrorText([&] { runtime::LoadScenario(Write("env.yaml", "env: {world: easy}\n")); }),
            "<no error>");
  EXPECT_EQ(ErrorText([&] { runtime::LoadScenario(Write("sys.yaml", "system: {episodes: 1}\n")); }),
            "<no error>");
}

// A team of up to 16 agents is a scenario every runtime holds; 17 is refused at load, by name.
TEST_F(ScenarioFileTest, TeamsOfUpTo16AgentsLoadAndMoreAreRefusedByName) {
  EXPECT_EQ(runtime::LoadScenario(Write("a.yaml", "env: {num_agents: 16}\n")).env.num_agents, 16);
  EXPECT_EQ(ErrorText([&] { runtime::LoadScenario(Write("b.yaml", "env: {num_agents: 17}\n")); }),
            "env.num_agents: value 17 outside valid range [2, 16]");
}

}  // namespace
}  // namespace datri::world
