// datri-launch: starts every process of a scenario on this host, shows progress, stops them
// cleanly, writes a report.
//
// Topics (read only, for the progress display)
//   reads   datri/episode, datri/target_estimate, datri/target_state, datri/channel_stats;
//           with --lockstep or --trace also what the trace needs (trace_collector.h)
//
// --lockstep runs every process on the step-locked simulated clock (system.lockstep): the run
// then reproduces datri-eval's episodes exactly, and --trace writes the same file as
// `datri-eval --trace` for the same seed and world. --dds inproc runs the estimator, channel,
// agents and target as threads of this process over the in-process bus (no DDS; online training
// needs the datri-trainer process and is refused), with the same node code.
#pragma once

#include <string>
#include <vector>

#include "idl/runtime/scenario.h"

namespace datri::deploy {

struct LaunchOptions {
  std::string scenario;
  std::vector<std::string> overrides;  // --set key=value, passed to every process
  std::string bin_dir;                 // "" = the folder of datri-launch, then the build tree
  std::string dds;                     // "" = the scenario's per-process vendors; "inproc" =
                                       // every node a thread of datri-launch, no DDS
  std::string report_dir;              // "" = <system.output>/report
  std::string log_level = "info";
  bool lockstep = false;   // --lockstep: step-locked simulated clock (system.lockstep)
  std::string trace_csv;   // --trace FILE: the per-step trace (agents/world/trace.h)
  bool print_config = false;  // --print-config: print the scenario as run, start nothing
  bool no_figures = false;    // --no-figures: the report without figures (report_writer.h)
};

// Runs the scenario; returns the exit code (0 when every process exited 0).
int Launch(const LaunchOptions& options, const std::string& self_path);

}  // namespace datri::deploy
