// Formatting of evaluation results: the paper's Table II row (Markdown and JSON).
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "trainer/core/env/evaluate.h"

namespace datri::trainer {

struct TableRow {
  std::string method;
  int n = 0;
  estimator::AggregateMetrics metrics;
  double mean_sqrt_trace_m = 0.0;
  // EvalResult::valid_ceiling_pct over episodes, clipped as tri_valid_pct is, so they compare.
  estimator::MetricSummary valid_ceiling_pct;
};

// The RMSE cell: mean ± std over the episodes with a valid triangulation, or "–" when no
// episode had one (a policy that never triangulates must not read as 0 m).
std::string RmseCell(double mean_m, double std_m, int episodes_with_estimate);

TableRow MakeRow(const std::string& method, const EvalResult& r);
std::string MarkdownTable(const std::vector<TableRow>& rows);
nlohmann::json RowJson(const TableRow& row);
// One line on the estimator's tracker (beside the table: not a paper metric).
std::string TrackerLine(const TableRow& row);

}  // namespace datri::trainer
