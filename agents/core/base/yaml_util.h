// Reading configuration structs from YAML with errors that name the full field path
// ("channel.inter_agent.latency.mean_s: expected a number, got 'fast'"). Keys not in a struct
// are rejected too: a typo in a scenario must not silently fall back to a default.
#pragma once

#include <yaml-cpp/yaml.h>

#include <initializer_list>
#include <string>
#include <string_view>
#include <vector>

#include "agents/core/base/config_error.h"

namespace datri {

inline std::string JoinPath(std::string_view path, std::string_view key) {
  if (path.empty()) return std::string(key);
  return std::string(path) + "." + std::string(key);
}

template <typename T>
const char* YamlTypeName() {
  if constexpr (std::is_same_v<T, bool>) return "a boolean";
  else if constexpr (std::is_integral_v<T>) return "an integer";
  else if constexpr (std::is_floating_point_v<T>) return "a number";
  else if constexpr (std::is_same_v<T, std::string>) return "a string";
  else return "a value";
}

// Overwrites `out` with node[key] if the key is present; leaves the default otherwise.
template <typename T>
void ReadField(const YAML::Node& node, std::string_view key, std::string_view path, T& out) {
  const YAML::Node child = node[std::string(key)];
  if (!child) return;
  try {
    out = child.as<T>();
  } catch (const YAML::Exception&) {
    std::string got = child.IsScalar() ? "'" + child.Scalar() + "'" : "a non-scalar";
    throw ConfigError(JoinPath(path, key), std::string("expected ") + YamlTypeName<T>() +
                                              ", got " + got);
  }
}

// Fixed-size numeric arrays, e.g. Eigen vectors written as [x, y, z].
template <typename Vec>
void ReadVector(const YAML::Node& node, std::string_view key, std::string_view path, Vec& out) {
  const YAML::Node child = node[std::string(key)];
  if (!child) return;
  const std::string field = JoinPath(path, key);
  if (!child.IsSequence() || static_cast<long>(child.size()) != static_cast<long>(out.size()))
    throw ConfigError(field, "expected a list of " + std::to_string(out.size()) + " numbers");
  for (std::size_t i = 0; i < child.size(); ++i) {
    try {
      out[static_cast<long>(i)] = child[i].as<double>();
    } catch (const YAML::Exception&) {
      throw ConfigError(field, "element " + std::to_string(i) + " is not a number");
    }
  }
}

inline void RejectUnknownKeys(const YAML::Node& node, std::string_view path,
                              std::initializer_list<std::string_view> known) {
  if (!node) return;
  if (!node.IsMap()) throw ConfigError(path.empty() ? "<root>" : path, "expected a mapping");
  for (const auto& kv : node) {
    const std::string key = kv.first.as<std::string>();
    bool found = false;
    for (auto k : known) found = found || (k == key);
    if (!found) throw ConfigError(JoinPath(path, key), "unknown field");
  }
}

}  // namespace datri
