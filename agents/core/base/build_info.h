// What build wrote a file: the project version and the git commit the build was configured from
// ("unknown" outside a git checkout; "-dirty" when the work tree had uncommitted changes). Every
// report and JSON file records both, so a result can be traced back to the code that made it.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "datri_version.h"

namespace datri {

inline constexpr const char* kDatriVersion = DATRI_VERSION;
inline constexpr const char* kGitCommit = DATRI_COMMIT;

// Adds "datri_version" and "git_commit" to a JSON object.
inline void AddBuildInfo(nlohmann::json& j) {
  j["datri_version"] = kDatriVersion;
  j["git_commit"] = kGitCommit;
}

// The same for text files (a Markdown line, a YAML comment): "datri_version 0.1.0, git_commit
// 1fbf87e2ab34".
inline std::string BuildInfoText() {
  return std::string("datri_version ") + kDatriVersion + ", git_commit " + kGitCommit;
}

}  // namespace datri
