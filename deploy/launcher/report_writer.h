// The report of a datri-launch run, in its report folder: report.json (metrics, channel
// statistics, processes, figures), scenario.yaml (the scenario as run), trace.csv (the run's
// per-step trace, when one was collected), training_progress.jsonl (datri-trainer's updates, with
// online training), figures/ (datri_plot, when gnuplot is installed; a run never fails for want
// of it) and report.md, which links the figures. The report says which processes were restarted
// (when and in which episode) and which of the run's episodes have no metrics.
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "deploy/launcher/children.h"
#include "deploy/launcher/launcher.h"
#include "deploy/launcher/trace_collector.h"
#include "idl/runtime/scenario.h"

namespace datri::deploy {

// Episodes a run keeps in its trace for the report's figures when --trace does not ask for all:
// enough for per-timestep means of a short run, bounded memory for a long one.
inline constexpr int kReportTraceEpisodes = 20;

// A failure datri-launch recovered from by restarting the process (system.restart: on-failure).
struct RestartEvent {
  std::string name;
  std::string status;         // how the process ended (DescribeStatus)
  double at_s = 0.0;          // seconds after the launch
  std::int64_t episode = -1;  // the episode under way or last seen (-1: before the first)
  int restart = 0;            // 1 for the process's first restart
};

struct RunRecord {
  const LaunchOptions& options;
  const runtime::Scenario& scenario;
  std::filesystem::path output;  // system.output: metrics.json, channel.json, trainer/
  std::filesystem::path report;  // the report folder
  const std::vector<Child>& children;
  const std::vector<std::string>& failures;
  const std::vector<RestartEvent>& restarts;
  std::map<std::string, std::uint64_t> launcher_rejected;  // Episode messages it refused, by reason
  const TraceCollector* trace = nullptr;  // null: no trace collected
};

// Writes the report; returns true when the estimator's metrics were there.
bool WriteReport(const RunRecord& run);

}  // namespace datri::deploy
