#include "trainer/tools/eval_report.h"

#include <cstdio>
#include <numeric>

#include "estimator/core/metrics_json.h"

namespace datri::trainer {

TableRow MakeRow(const std::string& method, const EvalResult& r) {
  TableRow row;
  row.method = method;
  row.metrics = r.episodes.Summarize();
  row.n = row.metrics.episodes;
  row.mean_sqrt_trace_m = estimator::ClippedSummary(r.mean_sqrt_trace).mean;
  row.valid_ceiling_pct = estimator::ClippedSummary(r.valid_ceiling_pct);
  return row;
}

namespace {
std::string Fmt(const char* f, double a) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), f, a);
  return buf;
}
std::string MeanStd(const estimator::MetricSummary& s, const char* f) {
  return Fmt(f, s.mean) + " ± " + Fmt(f, s.std);
}
}  // namespace

std::string RmseCell(double mean_m, double std_m, int episodes_with_estimate) {
  if (episodes_with_estimate <= 0) return "–";
  return Fmt("%.3f", mean_m) + " ± " + Fmt("%.3f", std_m);
}

std::string MarkdownTable(const std::vector<TableRow>& rows) {
  std::string s =
      "| Method | N | RMSE (m) | Tri Valid (%) | Visibility (%) | Conv. (steps) | Coll. (%) | "
      "Track Loss | sqrt tr Σ (m) |\n|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& r : rows) {
    const auto& m = r.metrics;
    s += "| " + r.method + " | " + std::to_string(r.n) + " | " + RmseCell(m.rmse_m.mean, m.rmse_m.std, m.rmse_m.n_total) +
         " | " + MeanStd(m.tri_valid_pct, "%.1f") + " | " + MeanStd(m.visibility_pct, "%.1f") +
         " | " + Fmt("%.1f", m.convergence_steps.mean) + " | " +
         Fmt("%.3f", m.collisions_pct.mean) + " | " + Fmt("%.1f", m.track_loss.mean) + " | " +
         Fmt("%.3f", r.mean_sqrt_trace_m) + " |\n";
  }
  return s;
}

std::string TrackerLine(const TableRow& r) {
  const auto& m = r.metrics;
  if (m.track_rmse_m.n_total == 0) return "tracker: no track in any episode\n";
  std::string s = "tracker: track RMSE " + MeanStd(m.track_rmse_m, "%.3f") + " m over " +
                  Fmt("%.1f", m.track_valid_pct.mean) + " % of steps";
  if (m.track_rmse_tri_m.n_total > 0)
    s += " (" + Fmt("%.3f", m.track_rmse_tri_m.mean) + " m on the triangulation's valid steps)";
  s += "; position NEES mean " + Fmt("%.2f", m.track_nees_mean.mean) + " (3 when consistent), " +
       Fmt("%.1f", m.track_nees_in95_pct.mean) + " % of steps inside the 95 % bound\n";
  return s;
}

nlohmann::json RowJson(const TableRow& r) {
  nlohmann::json j = estimator::AggregateJson(r.metrics);
  j["method"] = r.method;
  j["mean_sqrt_trace_m"] = r.mean_sqrt_trace_m;
  j["tri_valid_ceiling_pct"] = estimator::SummaryJson(r.valid_ceiling_pct);
  return j;
}

}  // namespace datri::trainer
