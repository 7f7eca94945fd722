// Per-timestep means (the paper's Fig. 6) and the delay / speed envelopes (Figs. 7–8).
#include <cmath>
#include <limits>

#include "channel/core/config.h"
#include "deploy/plot/csv_table.h"
#include "deploy/plot/figures.h"
#include "deploy/plot/panels.h"
#include "deploy/plot/trace_data.h"
#include "target/core/config.h"

namespace datri::plot {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr const char* kTimeseriesWhat = "a datri-eval --timeseries file or a trace";
constexpr const char* kSweepWhat = "a datri-eval --sweep-csv file";

// datri-eval --timeseries writes 0 m where no episode was valid at a step: no value, not 0.
StepMeans MeansOfTimeseries(const CsvTable& t) {
  StepMeans m;
  m.t_s = t.Column("t_s", kTimeseriesWhat);
  m.rmse_m = t.Column("rmse_m", kTimeseriesWhat);
  m.sqrt_trace_m = t.Column("sqrt_trace_m", kTimeseriesWhat);
  m.visibility_pct = t.Column("visibility_pct", kTimeseriesWhat);
  const std::vector<double> valid = t.Column("valid", kTimeseriesWhat);
  for (std::size_t k = 0; k < valid.size(); ++k)
    if (!(valid[k] > 0)) m.rmse_m[k] = m.sqrt_trace_m[k] = kNaN;
  return m;
}

}  // namespace

PanelFigure TimeseriesPanels(const std::vector<std::string>& inputs) {
  if (inputs.empty()) throw PlotError("timeseries: no file given");
  const std::string x = "time (s)";
  std::vector<Panel> panels = {{"(a) RMSE", x, "RMSE (m)", {}, {}, ""},
                               {"(b) estimation uncertainty", x, "√tr(Σ) (m)", {}, {}, ""},
                               {"(c) visibility", x, "visibility (%)", {}, {}, ""},
                               {"(d) agent–target distance", x, "distance (m)", {}, {}, ""}};
  bool any_distance = false;
  for (const auto& in : inputs) {
    const CsvTable t = CsvTable::Read(in);
    const bool trace = IsTrace(t);
    const StepMeans m = trace ? MeansOfTrace(ReadTrace(t)) : MeansOfTimeseries(t);
    const std::string label = LabelOf(in);
    panels[0].lines.push_back({label, m.t_s, m.rmse_m, {}});
    panels[1].lines.push_back({label, m.t_s, m.sqrt_trace_m, {}});
    panels[2].lines.push_back({label, m.t_s, m.visibility_pct, {}});
    panels[3].lines.push_back({label, m.t_s, m.distance_m, {}});
    any_distance = any_distance || trace;
  }
  // datri-eval --timeseries has no distance: three panels, as the file allows.
  if (!any_distance) panels.pop_back();
  return {"Per-timestep metrics (mean over episodes)", panels};
}

void PlotTimeseries(const std::vector<std::string>& inputs, const FigureOptions& o) {
  ValidateFigureOptions(o);
  const PanelFigure f = TimeseriesPanels(inputs);
  DrawPanels(f.panels, o, f.title);
}

PanelFigure SweepPanels(const std::vector<std::string>& inputs, std::optional<double> reference) {
  if (inputs.empty()) throw PlotError("sweep: no file given");
  std::string x_column;
  std::vector<Panel> panels(3);
  for (const auto& in : inputs) {
    const CsvTable t = CsvTable::Read(in);
    const std::string c = FirstPresent(t, {"latency_mean_ms", "target_speed_mps"});
    if (c.empty())
      throw PlotError(in + ": no column 'latency_mean_ms' or 'target_speed_mps' (is it " +
                      kSweepWhat + "?)");
    if (!x_column.empty() && c != x_column)
      throw PlotError(in + ": a sweep of " + c + " among sweeps of " + x_column);
    x_column = c;
    const std::vector<double> x = t.Column(c, kSweepWhat);
    const std::string label = LabelOf(in);
    panels[0].lines.push_back(
        {label, x, t.Column("rmse_m", kSweepWhat), t.Column("rmse_std_m", kSweepWhat)});
    // Sweeps written since the estimator has a tracker carry its RMSE too.
    if (t.Has("track_rmse_m"))
      panels[0].lines.push_back({label + " (track)", x, t.Column("track_rmse_m", kSweepWhat), {}});
    panels[1].lines.push_back({label, x, t.Column("sqrt_trace_m", kSweepWhat), {}});
    panels[2].lines.push_back({label, x, t.Column("visibility_pct", kSweepWhat), {}});
  }
  const bool delay = x_column == "latency_mean_ms";
  const std::string xlabel = delay ? "mean inter-agent latency (ms)" : "target speed (m/s)";
  // By default the dashed line is the configuration's default, as in the paper.
  const double ref = reference ? *reference
                               : (delay ? 1e3 * channel::ChannelConfig{}.inter_agent.latency.mean_s
                                        : target::TargetConfig{}.speed);
  const char* titles[3] = {"(a) RMSE (± 1 sd over episodes)", "(b) position uncertainty",
                           "(c) visibility"};
  const char* ylabels[3] = {"RMSE (m)", "√tr(Σ) (m)", "visibility (%)"};
  for (int i = 0; i < 3; ++i) {
    panels[i].title = titles[i];
    panels[i].xlabel = xlabel;
    panels[i].ylabel = ylabels[i];
    if (std::isfinite(ref)) panels[i].reference_x = ref;
  }
  return {delay ? "Performance envelope across communication delay"
                : "Performance envelope across target speed",
          panels};
}

void PlotSweep(const std::vector<std::string>& inputs, std::optional<double> reference,
               const FigureOptions& o) {
  ValidateFigureOptions(o);
  const PanelFigure f = SweepPanels(inputs, reference);
  DrawPanels(f.panels, o, f.title);
}

}  // namespace datri::plot
