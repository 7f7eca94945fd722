// The report of a datri-launch run, in its report folder: report.json (metrics, channel
// statistics, processes, figures), scenario.yaml (the scenario as run), trace.csv (the run's
// per-step trace, when one was collected), training_progress.jsonl (datri-trainer's updates, with
// online training), figures/ (datri_plot, when gnuplot is installed; a run never fails for want
// of it) and report.md, which links the figures.
#pragma once

#include <filesystem>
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

struct RunRecord {
  const LaunchOptions& options;
  const runtime::Scenario& scenario;
  std::filesystem::path output;  // system.output: metrics.json, channel.json, trainer/
  std::filesystem::path report;  // the report folder
  const std::vector<Child>& children;
  const std::vector<std::string>& failures;
  const TraceCollector* trace = nullptr;  // null: no trace collected
};

// Writes the report; returns true when the estimator's metrics were there.
bool WriteReport(const RunRecord& run);

}  // namespace datri::deploy
