#include "deploy/plot/report_figures.h"

#include <filesystem>

#include "deploy/plot/csv_table.h"
#include "deploy/plot/figures.h"

namespace datri::plot {

namespace fs = std::filesystem;

std::vector<ReportFigure> PlotReport(const std::string& dir, const FigureOptions& size) {
  if (!fs::is_directory(dir)) throw PlotError(dir + ": not a folder");
  const fs::path trace = fs::path(dir) / kReportTrace;
  const fs::path training = fs::path(dir) / kReportTraining;
  if (!fs::exists(trace) && !fs::exists(training))
    throw PlotError(dir + ": nothing to plot (no " + kReportTrace + " or " + kReportTraining + ")");
  const std::string ext = IsSvg(size) ? ".svg" : ".png";
  std::vector<ReportFigure> out;
  auto figure = [&](const std::string& name) {
    FigureOptions o = size;
    o.output = (fs::path(dir) / "figures" / (name + ext)).string();
    return o;
  };
  if (fs::exists(trace)) {
    PlotTimeseries({trace.string()}, figure("timeseries"));
    out.push_back({"figures/timeseries" + ext,
                   "Per-timestep RMSE, √tr(Σ), visibility and agent–target distance, mean over "
                   "the traced episodes"});
    PlotTrace(trace.string(), -1, figure("trajectories"));
    out.push_back({"figures/trajectories" + ext, "Trajectories of the first traced episode"});
  }
  if (fs::exists(training)) {
    PlotCurves({training.string()}, figure("training"));
    out.push_back(
        {"figures/training" + ext, "Online training: return, reward and value loss per update"});
  }
  return out;
}

}  // namespace datri::plot
