#include "estimator/core/metrics_json.h"

#include <stdexcept>
#include <string>
#include <type_traits>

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

namespace {

// Every field of EpisodeMetrics under its own name, one list for both directions.
template <class M, class V>
void VisitEpisode(M& m, V&& v) {
  v("steps", m.steps);
  v("valid_steps", m.valid_steps);
  v("visible_steps", m.visible_steps);
  v("has_rmse", m.has_rmse);
  v("rmse_m", m.rmse_m);
  v("tri_valid_pct", m.tri_valid_pct);
  v("visibility_pct", m.visibility_pct);
  v("converged", m.converged);
  v("convergence_steps", m.convergence_steps);
  v("collision_events", m.collision_events);
  v("collisions_pct", m.collisions_pct);
  v("track_loss", m.track_loss);
  v("stale_steps", m.stale_steps);
  v("stale_pct", m.stale_pct);
  v("track_steps", m.track_steps);
  v("track_valid_pct", m.track_valid_pct);
  v("has_track_rmse", m.has_track_rmse);
  v("track_rmse_m", m.track_rmse_m);
  v("has_track_rmse_tri", m.has_track_rmse_tri);
  v("track_rmse_tri_m", m.track_rmse_tri_m);
  v("track_nees_mean", m.track_nees_mean);
  v("track_nees_in95_pct", m.track_nees_in95_pct);
}

}  // namespace

nlohmann::json EpisodeJson(const EpisodeMetrics& m) {
  nlohmann::json j = nlohmann::json::object();
  VisitEpisode(m, [&j](const char* key, const auto& value) { j[key] = value; });
  return j;
}

EpisodeMetrics EpisodeFromJson(const nlohmann::json& j) {
  EpisodeMetrics m;
  VisitEpisode(m, [&j](const char* key, auto& value) {
    using T = std::remove_reference_t<decltype(value)>;
    const auto it = j.find(key);
    const bool typed = it != j.end() && (std::is_same_v<T, bool> ? it->is_boolean()
                                                                 : it->is_number());
    if (!typed) throw std::runtime_error(std::string("episode metrics: key '") + key +
                                         (it == j.end() ? "' missing" : "' has the wrong type"));
    value = it->template get<T>();
  });
  return m;
}

}  // namespace datri::estimator
