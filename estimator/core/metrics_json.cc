#include "estimator/core/metrics_json.h"

namespace datri::estimator {

nlohmann::json SummaryJson(const MetricSummary& s) {
  return {{"mean", s.mean}, {"std", s.std}, {"n", s.n_total}, {"n_kept", s.n_kept},
          {"p5", s.p_lo},   {"p95", s.p_hi}};
}

nlohmann::json AggregateJson(const AggregateMetrics& a) {
  return {{"episodes", a.episodes},
          {"rmse_m", SummaryJson(a.rmse_m)},
          {"tri_valid_pct", SummaryJson(a.tri_valid_pct)},
          {"visibility_pct", SummaryJson(a.visibility_pct)},
          {"convergence_steps", SummaryJson(a.convergence_steps)},
          {"collisions_pct", SummaryJson(a.collisions_pct)},
          {"track_loss", SummaryJson(a.track_loss)},
          {"stale_pct", SummaryJson(a.stale_pct)},
          {"track_valid_pct", SummaryJson(a.track_valid_pct)},
          {"track_rmse_m", SummaryJson(a.track_rmse_m)},
          {"track_rmse_tri_m", SummaryJson(a.track_rmse_tri_m)},
          {"track_nees_mean", SummaryJson(a.track_nees_mean)},
          {"track_nees_in95_pct", SummaryJson(a.track_nees_in95_pct)}};
}

}  // namespace datri::estimator
