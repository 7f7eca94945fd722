#include "idl/runtime/scenario.h"

#include "agents/world/seeds.h"

#include <filesystem>
#include <sstream>

#include "agents/core/base/config_error.h"
#include "agents/core/base/rng.h"
#include "agents/core/base/yaml_config.h"
#include "agents/core/base/yaml_override.h"
#include "agents/core/observation.h"

namespace datri::runtime {

std::string Scenario::FilePath(const std::string& path) const {
  std::filesystem::path p(path);
  if (p.is_absolute() || file.empty() || std::filesystem::exists(p)) return p.string();
  return (std::filesystem::path(file).parent_path() / p).string();
}

std::string Scenario::PolicyPath() const {
  return Scripted() ? system.policy : FilePath(system.policy);
}

std::string Scenario::TrainerConfigPath() const {
  return system.trainer_config.empty() ? "" : FilePath(system.trainer_config);
}

std::string Scenario::SecurityDirPath() const {
  return system.security.dir.empty() ? "" : FilePath(system.security.dir);
}

std::string Scenario::DdsFor(const std::string& process) const {
  auto it = system.dds_override.find(process);
  return it != system.dds_override.end() ? it->second : system.dds;
}

void CheckVendor(std::string_view field, const std::string& v) {
  if (v != "fastdds" && v != "cyclonedds") {
    if (v == "inproc")
      throw ConfigError(field, "inproc cannot cross processes; use fastdds or cyclonedds");
    throw ConfigError(field, "expected fastdds or cyclonedds, got '" + v + "'");
  }
}

void CheckDdsOverrides(std::string_view field, const std::map<std::string, std::string>& o) {
  for (const auto& [k, v] : o) {
    const std::string f = JoinPath(field, k);
    const bool known = k == "target" || k == "channel" || k == "estimator" || k == "launcher" ||
                       k == "trainer" || (k.rfind("agent_", 0) == 0 && k.size() > 6);
    if (!known)
      throw ConfigError(f, "unknown process (target, channel, estimator, launcher, trainer, "
                           "agent_<i>)");
    CheckVendor(f, v);
  }
}

void CheckOnlineTraining(std::string_view field, bool on, const std::string& policy) {
  if (!on || policy != "scripted") return;
  const std::size_t dot = field.rfind('.');
  const std::string section(dot == std::string_view::npos ? "" : field.substr(0, dot));
  throw ConfigError(JoinPath(section, "policy"),
                    "scripted cannot be trained online (" + std::string(field) +
                        " is true): give a policy file, e.g. trainer/policies/paper_noisy.policy, "
                        "or a fresh one from datri-trainer --export-init");
}

void CheckSecuredSystem(std::string_view field, bool secured, const SystemConfig& s) {
  if (!secured) return;
  for (const auto& [process, vendor] : s.dds_override) {
    if (vendor == s.dds) continue;
    throw ConfigError(field, "DDS Security needs one vendor for every process, but " + process +
                                 " uses " + vendor + " and the others " + s.dds +
                                 ": secured Fast DDS 2.9 and Cyclone DDS 0.10 participants fail "
                                 "their handshake whenever Fast DDS begins it (deploy/README.md, "
                                 "\"DDS Security\")");
  }
  if (s.domain_id > kMaxSecuredDomainId)
    throw ConfigError(field, "DDS Security needs a domain id of at most " +
                                 std::to_string(kMaxSecuredDomainId) + ", but system.domain_id is " +
                                 std::to_string(s.domain_id) +
                                 " (the governance of make-certs.sh covers 0.." +
                                 std::to_string(kMaxSecuredDomainId) + ")");
}

void Validate(const SystemConfig& s, std::string_view path) { ValidateFields(s, path); }

Scenario ScenarioFromYaml(YAML::Node root, const std::string& file) {
  if (!root || !root.IsMap()) throw ConfigError("<root>", "scenario must be a mapping");
  Scenario s;
  s.file = file;
  ReadYaml(root, "", s);
  if (s.system.episode_s >= 0.0) s.env.episode_s = s.system.episode_s;
  // The processes run every episode at system.curriculum_level (EpisodeStart carries it), never
  // on the training ramps: the env says so too, so summaries and reports show the level used.
  s.env.curriculum.pinned_level = s.system.curriculum_level;
  ValidateFields(s, "");
  return s;
}

Scenario LoadScenario(const std::string& file, const std::vector<std::string>& overrides) {
  YAML::Node root = ReadYamlFile(file);
  const YAML::Node& sections = root;  // const: a lookup must not add the key
  if (!sections.IsMap() || (!sections["env"] && !sections["system"]))
    throw ConfigError(file, "not a scenario: it has neither an `env:` nor a `system:` section");
  ApplyYamlOverrides(root, overrides, SectionsOf<Scenario>());
  return ScenarioFromYaml(root, file);
}

std::uint64_t EpisodeSeed(std::uint64_t base, std::uint64_t e) {
  return world::EpisodeSeed(world::WorldSeed(base, 0), e);
}

}  // namespace datri::runtime
