// The figures of a datri-launch report folder (datri-plot report DIR; datri-launch calls it after
// writing the report): from trace.csv the per-timestep means and the first episode's
// trajectories, from training_progress.jsonl (online training) the training curves. Written to
// DIR/figures/.
#pragma once

#include <string>
#include <vector>

#include "deploy/plot/gnuplot.h"

namespace datri::plot {

struct ReportFigure {
  std::string path;  // relative to the report folder, e.g. figures/timeseries.png
  std::string caption;
};

// The names of the inputs the report folder may hold.
inline constexpr const char* kReportTrace = "trace.csv";
inline constexpr const char* kReportTraining = "training_progress.jsonl";

// `size` gives width, height and svg (its output is ignored). Throws PlotError when the folder
// holds none of the inputs, GnuplotMissing when gnuplot is not installed.
std::vector<ReportFigure> PlotReport(const std::string& dir, const FigureOptions& size);

}  // namespace datri::plot
