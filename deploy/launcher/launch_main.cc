// datri-launch <scenario>: runs a whole scenario on this host (see launcher.h).
#include "agents/core/base/cli.h"
#include <filesystem>
#include <iostream>

#include <CLI/CLI.hpp>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include "deploy/launcher/launcher.h"
#include "idl/runtime/node_support.h"

int main(int argc, char** argv) {
  CLI::App app("datri-launch: start every process of a scenario, show progress, write a report",
               "datri-launch");
  datri::deploy::LaunchOptions o;
  app.add_option("-c,--config", o.scenario, "scenario YAML file")->check(CLI::ExistingFile);
  // The scenario as a positional argument was the only spelling before --config: kept, hidden,
  // so that commands typed from older notes still run, with a warning.
  std::string positional;
  app.add_option("scenario", positional)->group("")->check(CLI::ExistingFile)->excludes("--config");
  app.add_option("--set", o.overrides, "override a scenario field: key.path=value (repeatable)");
  app.add_option("--bin-dir", o.bin_dir, "folder of the datri-* binaries");
  app.add_option("--dds", o.dds, "DDS vendor of every process: fastdds | cyclonedds; inproc: every node a "
                 "thread of this process, no DDS")
      ->check(CLI::IsMember({"fastdds", "cyclonedds", "inproc"}));
  app.add_option("-o,--out", o.report_dir, "report folder (default: <system.output>/report)");
  app.add_option("--log-level", o.log_level, "log level of the processes")
      ->check(CLI::IsMember(datri::LogLevelNames()));
  app.add_flag("--lockstep", o.lockstep,
               "step-locked simulated clock: no wall-clock pacing, reproduces datri-eval exactly");
  app.add_option("--trace", o.trace_csv, "write the per-step trace CSV (as datri-eval --trace)");
  app.add_flag("--no-figures", o.no_figures,
               "write the report without figures (they need gnuplot; without it the report has "
               "none either, with a warning)");
  app.add_flag("--print-config", o.print_config,
               "print the whole scenario (defaults, world and --set applied) as YAML that "
               "datri-launch reads back, and exit");
  DATRI_PARSE_COMMAND_LINE(app, argc, argv);
  if (!positional.empty()) {
    std::cerr << "datri-launch: warning: the scenario as a positional argument is deprecated; "
                 "use --config " << positional << "\n";
    o.scenario = positional;
  }
  if (o.scenario.empty()) {
    std::cerr << "datri-launch: --config is required\nRun with --help for more information.\n";
    return datri::kUsageErrorExit;
  }
  try {
    spdlog::set_default_logger(spdlog::stderr_color_mt("datri-launch"));
    datri::runtime::InstallStopHandler();
    return datri::deploy::Launch(o, std::filesystem::read_symlink("/proc/self/exe").string());
  } catch (const std::exception& e) {
    std::cerr << "datri-launch: error: " << e.what() << "\n";
    return 1;
  }
}
