// datri-plot: figures (PNG, or SVG) in the paper's style from the project's CSV and JSON outputs,
// drawn by gnuplot (apt-get install gnuplot-nox). Exit codes: 0 written, 1 bad input data
// (the message names the file and the field), 2 usage error, 3 gnuplot not installed.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "agents/core/base/cli.h"
#include "deploy/plot/csv_table.h"
#include "deploy/plot/figures.h"
#include "deploy/plot/report_figures.h"

namespace {

using datri::plot::FigureOptions;

struct Args {
  FigureOptions fig;
  std::vector<std::string> inputs;
  std::string input;
  int episode = -1;
  std::optional<double> reference;
  bool no_reference = false;
};

void AddFigureOptions(CLI::App* sub, Args& a, bool output) {
  if (output)
    sub->add_option("-o,--output", a.fig.output, "image file (.png, or .svg)")->required();
  sub->add_option("--width", a.fig.width, "width in pixels")
      ->capture_default_str()
      ->check(CLI::Range(100, 10000));
  sub->add_option("--height", a.fig.height, "height in pixels")
      ->capture_default_str()
      ->check(CLI::Range(100, 10000));
  sub->add_flag("--svg", a.fig.svg, "SVG instead of PNG (also chosen by an output ending in .svg)");
}

int Run(const CLI::App& app, Args& a) {
  namespace p = datri::plot;
  if (app.got_subcommand("curves"))
    p::PlotCurves(a.inputs, a.fig);
  else if (app.got_subcommand("timeseries"))
    p::PlotTimeseries(a.inputs, a.fig);
  else if (app.got_subcommand("sweep"))
    p::PlotSweep(a.inputs,
                 a.no_reference ? std::optional<double>(std::numeric_limits<double>::quiet_NaN())
                                : a.reference,
                 a.fig);
  else if (app.got_subcommand("trace"))
    p::PlotTrace(a.input, a.episode, a.fig);
  else if (app.got_subcommand("table"))
    p::PlotTable(a.inputs, a.fig);
  else if (app.got_subcommand("report")) {
    for (const auto& f : p::PlotReport(a.input, a.fig))
      std::printf("%s/%s\n", a.input.c_str(), f.path.c_str());
    return 0;
  }
  std::printf("%s\n", a.fig.output.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app(
      "datri-plot: figures in the paper's style from datri's CSV and JSON outputs "
      "(needs gnuplot: apt-get install gnuplot-nox). Exit codes: 0 written, 1 bad input, "
      "2 usage error, 3 gnuplot missing.",
      "datri-plot");
  app.require_subcommand(1);
  Args a;
  auto* curves =
      app.add_subcommand("curves",
                         "training curves of one or more runs overlaid (Fig. 4): run folders or "
                         "curves.csv (datri-train), progress.jsonl (datri-trainer)");
  curves->add_option("runs", a.inputs, "run folders or curves files")->required();
  AddFigureOptions(curves, a, true);
  auto* series = app.add_subcommand(
      "timeseries",
      "per-timestep RMSE, √tr(Σ), visibility (and distance, from a trace) (Fig. 6): "
      "datri-eval --timeseries files or traces, overlaid");
  series->add_option("files", a.inputs, "CSV files")->required();
  AddFigureOptions(series, a, true);
  auto* sweep = app.add_subcommand(
      "sweep", "delay or speed envelope with error bars (Figs. 7-8): datri-eval --sweep-csv files");
  sweep->add_option("files", a.inputs, "CSV files of the same sweep")->required();
  sweep->add_option(
      "--reference", a.reference,
      "dashed line at this x (default: the configuration's default, 100 ms or 5 m/s)");
  sweep->add_flag("--no-reference", a.no_reference, "no dashed line");
  AddFigureOptions(sweep, a, true);
  auto* trace = app.add_subcommand(
      "trace",
      "trajectories of one episode in 3D and top view (Fig. 5): datri-eval --trace or "
      "datri-launch --trace");
  trace->add_option("file", a.input, "trace CSV")->required();
  trace->add_option("--episode", a.episode, "episode id (default: the first in the file)")
      ->check(CLI::NonNegativeNumber);
  AddFigureOptions(trace, a, true);
  auto* table = app.add_subcommand(
      "table",
      "Table II as bars, beside the paper's figures: datri-eval --json rows or a "
      "datri-eval --table --json file");
  table->add_option("files", a.inputs, "JSON files")->required();
  AddFigureOptions(table, a, true);
  auto* report = app.add_subcommand(
      "report",
      "every figure a datri-launch report folder allows, into REPORT_DIR/figures/; "
      "prints their paths");
  report->add_option("report_dir", a.input, "report folder (trace.csv, training_progress.jsonl)")
      ->required();
  AddFigureOptions(report, a, false);
  DATRI_PARSE_COMMAND_LINE(app, argc, argv);
  try {
    if (!app.got_subcommand("report")) datri::plot::ValidateFigureOptions(a.fig);
    return Run(app, a);
  } catch (const datri::plot::GnuplotMissing& e) {
    std::cerr << "datri-plot: error: " << e.what() << "\n";
    return datri::plot::kGnuplotMissingExit;
  } catch (const std::exception& e) {
    std::cerr << "datri-plot: error: " << e.what() << "\n";
    return 1;
  }
}
