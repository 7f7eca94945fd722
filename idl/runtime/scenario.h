// A scenario file of the distributed system: the simulated world (`env:`, an EnvConfig loaded by
// world::LoadEnvConfig) and how the processes run it (`system:`).
//
//   env:    { ... EnvConfig fields, see agents/world/env_config.h ... }
//   system:
//     network: emulated        # emulated (datri-channel delays the links) | direct (raw topics)
//     dds: fastdds             # fastdds | cyclonedds (inproc cannot cross processes: rejected)
//     dds_override: {channel: cyclonedds, agent_1: cyclonedds}   # per process name
//     domain_id: 17            # DDS domain, [0, 232]
//     policy: scripted         # "scripted" or the path of a policy file (relative: to the file)
//     episodes: 3              # number of episodes, [1, 100000]
//     episode_s: 20            # optional override of env.episode_s [s], (0, 3600]
//     time_scale: 4            # simulated seconds per wall second, [0.05, 100]
//     online_training: false   # agents sample actions (and apply PolicyWeights) when true;
//                              # needs a policy file (the scripted baseline cannot be trained)
//     output: out/default      # folder for metrics and reports (relative: to the working dir)
//     estimator_id: 100        # node id of the estimator as a link receiver, [64, 2^31)
//     deterministic: true      # deterministic (mean) actions; false samples even offline
//     seed: 1                  # base seed: episode e uses EpisodeSeed(seed, e)
//     curriculum_level: 1.0    # pinned curriculum level of every dimension, [0, 1]
//     settle_s: 10             # wall seconds the episode master waits for readiness, (0, 600]
//     lockstep: false          # step-locked simulated clock (datri-launch --lockstep)
//     restart: never           # never: a failed process stops the run (exit 1) | on-failure:
//                              # datri-launch restarts it with --resume and the run goes on
//     max_restarts: 3          # on-failure: restarts allowed per process, [1, 100]
//     channel_nice: -10        # scheduling priority of datri-channel, [-20, 19]; 0 leaves it
//                              # (a negative value needs root or CAP_SYS_NICE; without them the
//                              # channel says so and runs at the default)
//     channel_realtime_priority: 10  # SCHED_FIFO priority of datri-channel's threads, [0, 99];
//                              # 0 leaves the time-sharing scheduler (and channel_nice) alone.
//                              # Needs root or CAP_SYS_NICE; without, the channel says so and
//                              # keeps channel_nice
//     security:                # DDS Security, builtin plugins (deploy/README.md, "DDS Security")
//       enabled: false         # authenticated, access-controlled, encrypted participants
//       dir: certs             # what deploy/security/make-certs.sh wrote (relative: to the file)
//     DATRI_DDS_SECURITY=on|off and DATRI_DDS_SECURITY_DIR override both. Each process uses the
//     certificate and permissions of its process name; the permissions let it publish only the
//     topics it writes and subscribe those it reads. Either vendor, but one for every process
//     (secured Fast DDS and Cyclone DDS do not interoperate) and a domain_id of at most 230.
//
// Process names (for dds_override, logs and the certificates of system.security): target,
// channel, estimator, agent_<i>, launcher, trainer.
//
// Clocks. Every process stamps gen_time_ns with the wall clock (system_clock, ns since the
// epoch). Simulated time of an episode is t_sim = (wall_ns - start_time_ns) * time_scale / 1e9
// seconds, so step k is due at wall time start_time_ns + k * dt / time_scale. Every configured
// delay (channel intervals and latencies) is in simulated seconds. AoI in simulated seconds is
// (receiver wall_ns - gen_time_ns) * time_scale / 1e9. Times in ChannelStats are simulated ns.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "agents/core/base/config_fields.h"
#include "agents/world/env_config.h"

namespace datri::runtime {

enum class Network { kEmulated, kDirect };
constexpr auto EnumNames(Network) {
  return std::to_array<EnumEntry<Network>>(
      {{Network::kEmulated, "emulated"}, {Network::kDirect, "direct"}});
}

// DDS Security of every process: see the top of this file.
struct SecurityConfig {
  bool enabled = false;
  std::string dir;

  bool operator==(const SecurityConfig&) const = default;
};

template <ConfigOf<SecurityConfig> C, class V>
void VisitFields(C& s, V& v) {
  v("enabled", s.enabled);
  v("dir", s.dir);
}

// Ranges and meanings: see the top of this file.
enum class Restart { kNever, kOnFailure };
constexpr auto EnumNames(Restart) {
  return std::to_array<EnumEntry<Restart>>(
      {{Restart::kNever, "never"}, {Restart::kOnFailure, "on-failure"}});
}

struct SystemConfig {
  Network network = Network::kEmulated;
  std::string dds = "fastdds";
  std::map<std::string, std::string> dds_override;
  int domain_id = 0;
  std::string policy = "scripted";
  int episodes = 3;
  double episode_s = -1.0;  // < 0: keep env.episode_s
  double time_scale = 1.0;
  bool online_training = false;
  std::string trainer_config;  // datri-trainer's TrainConfig YAML ("" = defaults); relative
                               // paths as for policy
  std::string output = "datri-out";
  int estimator_id = 100;
  bool deterministic = true;
  std::uint64_t seed = 1;
  double curriculum_level = 1.0;
  double settle_s = 10.0;
  // Step-locked simulated clock (datri-launch --lockstep): no wall-clock pacing, every step
  // completes when every process has published it, every topic reliable; the run reproduces
  // datri-eval's episodes exactly. Emulated network only.
  bool lockstep = false;
  // Supervision by datri-launch. A restarted process rejoins the running run (--resume): see
  // each node's header for what it continues and what it sits out.
  Restart restart = Restart::kNever;
  int max_restarts = 3;
  // The emulator's release times are the experiment's: on a host shared with the agents it is
  // scheduled ahead of them (at 16 agents on 2 cores it otherwise waits on the run queue).
  int channel_nice = -10;
  // Nice only weighs the channel's share of the CPU: a waking channel thread still waits for
  // the running agent's slice to end (milliseconds at 16 agents on 2 cores). A real-time
  // policy preempts at once; the channel sleeps between releases, so it takes little CPU.
  int channel_realtime_priority = 10;
  SecurityConfig security;

  bool operator==(const SystemConfig&) const = default;
};

// A DDS vendor a process can use.
void CheckVendor(std::string_view field, const std::string& vendor);
// Keys name processes (target, channel, estimator, launcher, trainer, agent_<i>), values vendors.
void CheckDdsOverrides(std::string_view field, const std::map<std::string, std::string>& o);
// Online training needs the acting policy's log-probabilities, which the scripted baseline has
// not: refused under the policy's field (a sibling of `field`).
void CheckOnlineTraining(std::string_view field, bool on, const std::string& policy);

// Highest DDS domain id a secured participant may join (Cyclone's access control refuses more).
inline constexpr int kMaxSecuredDomainId = 230;
// DDS Security (`secured`) needs one vendor for every process and a domain id of at most
// kMaxSecuredDomainId: refused under `field` (the switch that turned security on) otherwise.
void CheckSecuredSystem(std::string_view field, bool secured, const SystemConfig& s);

// Field visitor (agents/core/base/config_fields.h).
template <ConfigOf<SystemConfig> C, class V>
void VisitFields(C& s, V& v) {
  v("network", s.network);
  v("dds", s.dds, CheckVendor);
  v("dds_override", s.dds_override, CheckDdsOverrides);
  v("domain_id", s.domain_id, Range(0, 232));
  v("policy", s.policy, NotEmpty{"must be 'scripted' or a file"});
  v("episodes", s.episodes, Range(1, 100000));
  v("episode_s", s.episode_s, UnlessNegative(Range(1e-3, 3600.0)));
  v("time_scale", s.time_scale, Range(0.05, 100.0));
  v("online_training", s.online_training,
    [&s](std::string_view field, bool on) { CheckOnlineTraining(field, on, s.policy); });
  v("trainer_config", s.trainer_config);
  v("output", s.output, NotEmpty{"must not be empty"});
  v("estimator_id", s.estimator_id, Range(64, 2147483647));
  v("deterministic", s.deterministic);
  v("seed", s.seed);
  v("curriculum_level", s.curriculum_level, Range(0.0, 1.0));
  v("settle_s", s.settle_s, Range(0.01, 600.0));
  v("lockstep", s.lockstep, [&s](std::string_view field, bool on) {
    if (on && s.network != Network::kEmulated)
      throw ConfigError(field, "needs network: emulated (the channel paces the steps)");
  });
  v("restart", s.restart, [&s](std::string_view field, Restart r) {
    // Every step of a lockstep run waits for every process: a lost step cannot be made up.
    if (r == Restart::kOnFailure && s.lockstep)
      throw ConfigError(field, "on-failure needs the wall clock: a lockstep run cannot rejoin "
                               "a step a process lost (use restart: never with lockstep)");
  });
  v("max_restarts", s.max_restarts, Range(1, 100));
  v("channel_nice", s.channel_nice, Range(-20, 19));
  v("channel_realtime_priority", s.channel_realtime_priority, Range(0, 99));
  v("security", s.security, [&s](std::string_view field, const SecurityConfig& security) {
    CheckSecuredSystem(std::string(field) + ".enabled", security.enabled, s);
  });
}

struct Scenario {
  std::string file;  // source path ("" when built in memory)
  world::EnvConfig env;
  SystemConfig system;
  // Policy path resolved against the scenario file's folder ("scripted" kept as is).
  std::string PolicyPath() const;
  std::string TrainerConfigPath() const;  // "" when system.trainer_config is empty
  std::string SecurityDirPath() const;    // "" when system.security.dir is empty
  // A path from the scenario file: as given when absolute or existing from the working
  // directory, else relative to the scenario file's folder.
  std::string FilePath(const std::string& path) const;
  bool Scripted() const { return system.policy == "scripted"; }
  // DDS vendor of a process (override, else system.dds).
  std::string DdsFor(const std::string& process) const;
  double StepWallS() const { return env.dt_s / system.time_scale; }
};

// The file's two sections (Scenario::file is not part of it). `system` first: its episode_s and
// curriculum_level are copied into the env before the one validation, so a bad value there must
// be reported under system.
template <ConfigOf<Scenario> C, class V>
void VisitFields(C& s, V& v) {
  v("system", s.system);
  v("env", s.env);
}

void Validate(const SystemConfig& s, std::string_view path = "system");
// Loads, applies "a.b.c=value" overrides (agents/core/base/yaml_override.h), validates. Throws
// ConfigError naming the field, or the file when it has neither an `env:` nor a `system:`
// section (an empty or comments-only file is no scenario, not the default one).
Scenario LoadScenario(const std::string& file, const std::vector<std::string>& overrides = {});
Scenario ScenarioFromYaml(YAML::Node root, const std::string& file);

// Seed of episode `e` of a run with system.seed `base`: the e-th episode of world 0 of
// datri-eval --seed base (world::EpisodeSeed(world::WorldSeed(base, 0), e)).
std::uint64_t EpisodeSeed(std::uint64_t base, std::uint64_t e);

}  // namespace datri::runtime
