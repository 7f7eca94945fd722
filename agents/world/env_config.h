// The one configuration of the simulated world, shared by the vectorized simulator, datri-eval,
// datri-train and the scenario files of the distributed system. Every field has a default (the
// project's documented defaults) and is validated with its dotted path.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "agents/core/base/config_fields.h"
#include "agents/core/config.h"
#include "agents/core/task_config.h"
#include "channel/core/config.h"
#include "estimator/core/config.h"
#include "target/core/config.h"
#include "agents/world/curriculum.h"
#include "agents/world/episode_config.h"
#include "agents/world/sensor_processes.h"

namespace datri::world {

// Most agents a scenario may name: every runtime holds that many (agents::kMaxAgents).
inline constexpr int kMaxScenarioAgents = 16;

// The named worlds (agents/world/worlds/*.yaml, built into the binaries): "paper" (the default,
// every parameter with its source or reason) and "easy" (the target in view from the start,
// i.i.d. misses, white noise: the world before the paper's difficulty was modelled).
std::vector<std::string_view> WorldNames();
// Throws datri::ConfigError at `field` unless `name` is one of WorldNames().
void CheckWorldName(std::string_view field, std::string_view name);

struct EnvConfig {
  // The named world this configuration starts from. In YAML, `world: NAME` first resets every
  // field to that world, then the file's other fields apply over it. The struct's defaults are
  // the "paper" world.
  std::string world = "paper";
  int num_agents = 2;           // C, [2, kMaxScenarioAgents]
  double dt_s = 1.0 / 30.0;     // step duration [s], (0, 1]
  double episode_s = 20.0;      // episode length before truncation [s], (0, 3600]
  double velocity_noise_mps = 0.2;  // 1 sigma velocity noise of the noisy path [m/s], [0, 10]
  PoseNoiseCorrelation pose_noise_correlation;  // correlation times of the camera pose error
  agents::AgentConfig agent;
  target::TargetConfig target;
  channel::ChannelConfig channel;
  estimator::EstimatorConfig estimator;  // noise budget, validity rules, covariance model
  agents::ObservationConfig observation;
  agents::RewardConfig reward;
  TerminationConfig termination;
  SpawnConfig spawn;
  CurriculumConfig curriculum;

  int EpisodeSteps() const;
  bool operator==(const EnvConfig&) const = default;
};

// Field visitor (agents/core/base/config_fields.h).
template <ConfigOf<EnvConfig> C, class V>
void VisitFields(C& c, V& v) {
  v("world", c.world, [](std::string_view field, const std::string& name) {
    CheckWorldName(field, name);
  });
  v("num_agents", c.num_agents, Range(2, kMaxScenarioAgents));
  v("dt_s", c.dt_s, Range(1e-4, 1.0));
  v("episode_s", c.episode_s, Range(c.dt_s, 3600.0));
  v("velocity_noise_mps", c.velocity_noise_mps, Range(0.0, 10.0));
  v("pose_noise_correlation", c.pose_noise_correlation);
  v("agent", c.agent);
  v("target", c.target);
  v("channel", c.channel);
  v("estimator", c.estimator);
  v("observation", c.observation);
  v("reward", c.reward);
  v("termination", c.termination);
  v("spawn", c.spawn);
  v("curriculum", c.curriculum);
}

// The configuration of the named world; throws datri::ConfigError (at `path`.world) for an
// unknown name.
EnvConfig WorldPreset(std::string_view name, std::string_view path = "");
// Reads `node` over `config` (the field visitor's reader, agents/core/base/yaml_config.h); a
// `world` key first resets `config` to WorldPreset(world). Found by argument-dependent lookup
// wherever an EnvConfig is read from YAML (LoadConfig, and the files that nest an `env:`).
void ReadYaml(const YAML::Node& node, std::string_view path, EnvConfig& config);

// Throws datri::ConfigError naming the field's dotted path under `path`.
void Validate(const EnvConfig& c, std::string_view path = "");
// Reads an EnvConfig from a mapping (missing fields keep defaults; unknown keys rejected) and
// validates it.
EnvConfig LoadEnvConfig(const YAML::Node& node, std::string_view path = "");
EnvConfig LoadEnvConfigFile(const std::string& file);
// One line naming the settings that distinguish the paper's conditions (for logs and reports).
std::string SummarizeEnvConfig(const EnvConfig& c);

}  // namespace datri::world
