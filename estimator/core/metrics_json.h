// The one JSON schema of the Table I statistics (metrics.h), written by datri-eval --json (each
// row) and by datri-estimator (metrics.json, embedded in datri-launch's report.json): the same
// statistic has the same key in every file.
//
//   summary:   {"mean", "std", "n" (values given), "n_kept" (values inside [p5, p95]),
//               "p5", "p95" (the clipping bounds: 5th and 95th percentiles)}
//   aggregate: {"episodes", "rmse_m", "tri_valid_pct", "visibility_pct", "convergence_steps",
//               "collisions_pct", "track_loss"}, each metric a summary.
#pragma once

#include <nlohmann/json.hpp>

#include "estimator/core/metrics.h"

namespace datri::estimator {

// Percentiles of the bounds the keys p5 and p95 name; MetricsAggregator::Summarize's defaults.
inline constexpr double kSummaryLoPct = 5.0;
inline constexpr double kSummaryHiPct = 95.0;

nlohmann::json SummaryJson(const MetricSummary& s);
// Expects a summary made with the bounds above (MetricsAggregator::Summarize()).
nlohmann::json AggregateJson(const AggregateMetrics& a);

// One episode's metrics, every field (metrics.json's "episodes" entries, less the episode id).
nlohmann::json EpisodeJson(const EpisodeMetrics& m);
// The inverse of EpisodeJson, so that a restarted estimator continues the run's metrics.json
// (EpisodeFromJson(EpisodeJson(m)) == m). Throws std::runtime_error naming a missing or
// mistyped key.
EpisodeMetrics EpisodeFromJson(const nlohmann::json& j);

}  // namespace datri::estimator
