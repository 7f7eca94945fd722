// One function per figure kind, each from the project's own outputs (columns read by name):
//   PlotCurves      training curves of one or more runs overlaid (the paper's Fig. 4): from
//                   datri-train's curves.csv or datri-trainer's progress.jsonl
//   PlotTimeseries  per-timestep means over episodes (Fig. 6): RMSE, √tr Σ, visibility and, from
//                   a trace, the agent–target distance; from datri-eval --timeseries or a trace
//   PlotSweep       delay or speed envelope with error bars (Figs. 7–8): datri-eval --sweep-csv
//   PlotTrace       trajectories of one episode of a trace, 3D and top view (Fig. 5):
//                   datri-eval --trace or datri-launch --trace
//   PlotTable       Table II as bars (ours beside the paper's): datri-eval --json rows or the
//                   --table --json comparison
// The *Panels functions give the data a figure draws (gaps as NaN), without drawing it.
// Every function throws PlotError naming the file and the field on a wrong input, and
// GnuplotMissing when gnuplot is not installed.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "deploy/plot/gnuplot.h"
#include "deploy/plot/panels.h"

namespace datri::plot {

// Each input: a run folder (holding curves.csv, progress.jsonl or training_progress.jsonl) or one
// of those files. All inputs must be of the same kind (their x axes differ).
void PlotCurves(const std::vector<std::string>& inputs, const FigureOptions& o);
PanelFigure CurvesPanels(const std::vector<std::string>& inputs);

void PlotTimeseries(const std::vector<std::string>& inputs, const FigureOptions& o);
PanelFigure TimeseriesPanels(const std::vector<std::string>& inputs);

// `reference`: the dashed line; unset = the project default of the swept quantity (100 ms mean
// inter-agent latency, 5 m/s target speed); NaN = none.
void PlotSweep(const std::vector<std::string>& inputs, std::optional<double> reference,
               const FigureOptions& o);
PanelFigure SweepPanels(const std::vector<std::string>& inputs, std::optional<double> reference);

// `episode` < 0: the first episode in the file.
void PlotTrace(const std::string& input, int episode, const FigureOptions& o);

void PlotTable(const std::vector<std::string>& inputs, const FigureOptions& o);

}  // namespace datri::plot
