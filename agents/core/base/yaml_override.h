// Command-line overrides of YAML configuration: `--set env.spawn.max_pointing_error_deg=90`
// changes one field of a config file without a copy of the file. The value is parsed as YAML,
// so numbers, booleans, strings, lists ([1, 2]) and mappings ({a: 1}) keep their types, and the
// loader that reads the result afterwards checks names and ranges as for any file: a misspelt
// key fails there with its full path, as it would in the file.
#pragma once

#include <yaml-cpp/yaml.h>

#include <initializer_list>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "agents/core/base/closest_name.h"
#include "agents/core/base/config_error.h"

namespace datri {

struct YamlAssignment {
  std::vector<std::string> keys;  // the dotted path, split: {"env", "spawn", "max_pointing_error_deg"}
  YAML::Node value;
};

// Appends the pieces into one string (instead of chains of operator+, on which GCC 12 at -O3
// reports a false -Wrestrict).
inline std::string JoinText(std::initializer_list<std::string_view> pieces) {
  std::string out;
  for (std::string_view p : pieces) out.append(p);
  return out;
}

// Parses "a.b.c=value". Throws ConfigError on a missing '=', an empty key or path element, or a
// value that is not YAML.
inline YamlAssignment ParseYamlAssignment(std::string_view text) {
  const std::string quoted = JoinText({"--set '", text, "'"});
  const std::size_t eq = text.find('=');
  if (eq == std::string_view::npos)
    throw ConfigError(quoted, "expected KEY=VALUE, e.g. env.spawn.max_pointing_error_deg=90");
  const std::string_view path = text.substr(0, eq);
  const std::string value = std::string(text.substr(eq + 1));
  YamlAssignment a;
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = path.find('.', start);
    const std::string_view key = path.substr(start, dot == std::string_view::npos ? dot : dot - start);
    if (key.empty())
      throw ConfigError(quoted, JoinText({"empty key in '", path, "'"}));
    a.keys.emplace_back(key);
    if (dot == std::string_view::npos) break;
    start = dot + 1;
  }
  if (value.empty()) throw ConfigError(path, JoinText({"no value after '=' in ", quoted}));
  try {
    a.value = YAML::Load(value);
  } catch (const YAML::Exception& e) {
    throw ConfigError(path, JoinText({"cannot parse the value '", value, "' as YAML: ", e.msg}));
  }
  return a;
}

// Sets root[keys...] = value, creating the mappings on the way. Throws ConfigError naming the
// path when a step on the way exists and is not a mapping (e.g. setting a.b.c where a.b is 3).
inline void ApplyYamlAssignment(YAML::Node& root, const YamlAssignment& a) {
  if (!root || root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  YAML::Node cur = root;
  std::string path;
  for (std::size_t i = 0; i < a.keys.size(); ++i) {
    if (!cur.IsMap())
      throw ConfigError(path.empty() ? "(root)" : path,
                        JoinText({"is not a mapping, so it has no field '", a.keys[i], "'"}));
    path = JoinPath(path, a.keys[i]);
    if (i + 1 == a.keys.size()) {
      cur[a.keys[i]] = a.value;
      return;
    }
    const YAML::Node& const_cur = cur;
    const YAML::Node existing = const_cur[a.keys[i]];
    // A missing key and an empty one ("env:" with nothing under it) both become a mapping.
    if (!existing || existing.IsNull()) cur[a.keys[i]] = YAML::Node(YAML::NodeType::Map);
    // reset, not assignment: assigning one yaml-cpp node to another copies the value over it.
    cur.reset(cur[a.keys[i]]);
  }
}

// Applies each "KEY=VALUE" of `assignments` in order (a later one wins), keys from the root.
inline void ApplyYamlOverrides(YAML::Node& root, const std::vector<std::string>& assignments) {
  for (const std::string& s : assignments) ApplyYamlAssignment(root, ParseYamlAssignment(s));
}

// The sections of a tool's configuration file, each with its fields' names (SectionsOf in
// config_fields.h).
using ConfigSections = std::vector<std::pair<std::string, std::vector<std::string>>>;

// The one --set rule of every tool. A key whose first name is a section of the tool's file
// (datri-eval: env; datri-train: env, trainer, run; datri-launch and the nodes: system, env) is
// a path from the file's root. Any other key is a path inside the one section that has a field
// of its first name: "episodes=5" is "system.episodes=5" and "spawn.max_pointing_error_deg=90"
// is "env.spawn.max_pointing_error_deg=90". A first name that is a field of several sections
// must be written with its section; a key that names only a section, or whose first name is
// neither a section nor a field, is rejected (with the closest name suggested).
inline void QualifyAssignment(YamlAssignment& a, const ConfigSections& sections) {
  const std::string& first = a.keys.front();
  std::string key;
  for (const std::string& k : a.keys) key = JoinPath(key, k);
  std::vector<std::string_view> known;
  std::vector<std::string> owners;
  for (const auto& [section, fields] : sections) {
    known.push_back(section);
    if (section == first) {
      if (a.keys.size() == 1)
        throw ConfigError(key, JoinText({"is a section; set one of its fields, e.g. ", section,
                                         ".", fields.empty() ? "x" : fields.front(), "=..."}));
      return;
    }
    for (const std::string& f : fields) {
      known.push_back(f);
      if (f == first) owners.push_back(section);
    }
  }
  if (owners.size() == 1) {
    a.keys.insert(a.keys.begin(), owners.front());
    return;
  }
  if (owners.empty())
    throw ConfigError(key, JoinText({"unknown section or field", DidYouMean(first, known)}));
  std::string choices;
  for (const std::string& o : owners)
    choices.append(choices.empty() ? "" : " or ").append(o).append(".").append(key);
  throw ConfigError(key, JoinText({"is a field of several sections; write ", choices}));
}

// Applies each "KEY=VALUE" in order, each key qualified by QualifyAssignment.
inline void ApplyYamlOverrides(YAML::Node& root, const std::vector<std::string>& assignments,
                               const ConfigSections& sections) {
  for (const std::string& s : assignments) {
    YamlAssignment a = ParseYamlAssignment(s);
    QualifyAssignment(a, sections);
    ApplyYamlAssignment(root, a);
  }
}

namespace config_detail {
inline std::string LineText(const YAML::Mark& m) {
  return m.is_null() ? std::string("?") : std::to_string(m.line + 1);
}
}  // namespace config_detail

// Throws ConfigError "FILE:LINE: dotted.key: key given twice in one mapping (first at line N)"
// for the first key given twice in any mapping of `node`. yaml-cpp keeps both entries of a
// duplicated key in the node and answers a lookup with the first, so the second would otherwise
// be ignored without a word. Sequence items are named by index: "ramps[2].end_step".
inline void RejectDuplicateKeys(const YAML::Node& node, const std::string& file,
                                const std::string& path = "") {
  if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i)
      RejectDuplicateKeys(node[i], file, JoinText({path, "[", std::to_string(i), "]"}));
    return;
  }
  if (!node.IsMap()) return;
  std::vector<std::pair<std::string, YAML::Mark>> seen;
  for (const auto& kv : node) {
    const std::string key = kv.first.IsScalar() ? kv.first.Scalar() : std::string("?");
    const std::string dotted = JoinPath(path, key);
    for (const auto& [k, mark] : seen)
      if (k == key)
        throw ConfigError(JoinText({file, ":", config_detail::LineText(kv.first.Mark()), ": ",
                                    dotted}),
                          JoinText({"key given twice in one mapping (first at line ",
                                    config_detail::LineText(mark), ")"}));
    seen.emplace_back(key, kv.first.Mark());
    RejectDuplicateKeys(kv.second, file, dotted);
  }
}

// Reads a YAML file; a missing or malformed file, or a key given twice in one mapping, is a
// ConfigError naming the file.
inline YAML::Node ReadYamlFile(const std::string& file) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(file);
  } catch (const YAML::Exception& e) {
    throw ConfigError(file, JoinText({"cannot read YAML: ", e.what()}));
  }
  RejectDuplicateKeys(root, file);
  return root;
}

}  // namespace datri
