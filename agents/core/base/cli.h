// Command-line conventions shared by every datri binary: `--version` prints the name, the
// project version and the commit it was configured from; a usage error (unknown option, bad or
// missing value) prints CLI11's message and exits 2, as the project's scripts do; `--help` and
// `--version` exit 0.
//
//   CLI::App app("datri-x: what it does", "datri-x");
//   ...options...
//   DATRI_PARSE_COMMAND_LINE(app, argc, argv);  // in main: returns from it when it must exit
#pragma once

#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "agents/core/base/build_info.h"

namespace datri {

inline constexpr int kUsageErrorExit = 2;

inline std::string VersionText(const std::string& name) {
  return (name.empty() ? std::string("datri") : name) + " " + kDatriVersion + " (commit " +
         kGitCommit + ")";
}

// The log levels every binary's --log-level accepts.
inline std::vector<std::string> LogLevelNames() {
  return {"trace", "debug", "info", "warn", "error", "critical", "off"};
}

// Adds --version and parses. Returns -1 when the program goes on, else its exit code.
inline int ParseCommandLine(CLI::App& app, int argc, char** argv) {
  if (app.get_name().empty() && argc > 0) {
    const std::string path = argv[0];
    app.name(path.substr(path.find_last_of('/') + 1));
  }
  app.set_version_flag("--version", VersionText(app.get_name()));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : kUsageErrorExit;
  }
  return -1;
}

}  // namespace datri

#define DATRI_PARSE_COMMAND_LINE(app, argc, argv)                        \
  do {                                                                   \
    const int datri_parse_rc = ::datri::ParseCommandLine(app, argc, argv); \
    if (datri_parse_rc >= 0) return datri_parse_rc;                      \
  } while (0)
