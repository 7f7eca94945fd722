// The per-step trace (agents/world/trace.h: datri-eval --trace, datri-launch --trace) as columns,
// and the per-timestep means a trace gives (the paper's Fig. 6, with the agent–target distance
// that datri-eval --timeseries does not have).
#pragma once

#include <string>
#include <vector>

#include "deploy/plot/csv_table.h"

namespace datri::plot {

struct TraceColumns {
  int num_agents = 0;
  std::vector<double> episode, step, t_s;
  std::vector<double> target[3];
  std::vector<std::vector<double>> agent[3];   // [axis][agent][row]
  std::vector<std::vector<double>> det_valid;  // [agent][row]
  std::vector<double> est_valid, est[3], est_sqrt_trace_m, est_error_m;
};

// True when the table has the trace's columns (told apart from datri-eval --timeseries).
bool IsTrace(const CsvTable& t);
// Throws PlotError naming the file and the first missing column.
TraceColumns ReadTrace(const CsvTable& t);

struct StepMeans {
  std::vector<double> t_s, rmse_m, sqrt_trace_m, visibility_pct, distance_m;  // NaN: no data
};

// Per step over the trace's episodes, with estimator::TimestepProfile's definitions: RMSE over
// the episodes whose step is valid, mean √tr Σ over the same, visibility the percentage of
// episodes with at least two detections; distance the mean over episodes and agents.
StepMeans MeansOfTrace(const TraceColumns& c);

}  // namespace datri::plot
