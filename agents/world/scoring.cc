#include "agents/world/scoring.h"

#include <algorithm>
#include <limits>
#include <span>

#include "agents/core/base/inline_vector.h"
#include "agents/core/record.h"
#include "channel/core/models.h"

namespace datri::world {

namespace {
// The smallest bound the automatic rule gives.
constexpr double kMinAutoStaleS = 0.5;
}  // namespace

double MeanRecordIntervalS(const EnvConfig& c) {
  const channel::IntervalModel& m = c.channel.inter_agent.interval;
  double mean = m.value_s;
  if (m.model == channel::IntervalKind::kUniform) mean = 0.5 * (m.min_s + m.max_s);
  if (m.model == channel::IntervalKind::kExponential) mean = m.mean_s;
  return std::max({mean, m.min_interval_s, c.dt_s});
}

double StaleBoundS(const EnvConfig& c) {
  const double b = c.estimator.max_record_age_s;
  if (b > 0.0) return b;
  if (b == 0.0) return std::numeric_limits<double>::infinity();
  return std::max(kMinAutoStaleS,
                  3.0 * (channel::MeanLatency(c.channel.inter_agent.latency) + MeanRecordIntervalS(c)));
}

EstimatorScore ScoreHeld(const EnvConfig& c, const agents::HeldRecord* held) {
  InlineVector<estimator::CameraObservation, agents::kMaxAgents> cams;
  std::array<double, agents::kMaxAgents> aoi;
  EstimatorScore s;
  int k = 0;
  for (int i = 0; i < c.num_agents; ++i) {
    const agents::HeldRecord& h = held[i];
    if (!h.has_data) continue;
    if (h.record.miss_drawn < 0.5) ++s.not_missed;
    if (agents::HasDetection(h.record)) {
      aoi[k++] = h.aoi_s;
      cams.push_back(agents::CameraObservationFromRecord(h.record, c.agent.camera));
      s.max_aoi_s = std::max(s.max_aoi_s, h.aoi_s);
    }
  }
  // The automatic bound is never below kMinAutoStaleS, so younger records need no computing it.
  const double b = c.estimator.max_record_age_s;
  s.stale = (b > 0.0 || (b < 0.0 && s.max_aoi_s > kMinAutoStaleS)) && s.max_aoi_s > StaleBoundS(c);
  s.detections = k;
  const auto triangulate = [&](int count) {
    return estimator::Triangulate(std::span<const estimator::CameraObservation>(cams.data(), count),
                                  c.estimator, estimator::CovarianceModel::kMultiSource);
  };
  s.estimate = triangulate(k);
  if (!s.stale) return s;
  // In a larger team one late record should not void the others: the fresh ones are
  // triangulated without the stale ones when two or more remain (with two agents one stale
  // record leaves a single ray, so the paper's rule, the step is stale, is unchanged).
  const double bound = StaleBoundS(c);
  int fresh = 0;
  for (int j = 0; j < k; ++j)
    if (!(aoi[j] > bound)) cams[fresh++] = cams[j];
  if (fresh < 2) return s;
  cams.truncate(static_cast<std::size_t>(fresh));
  const estimator::TriangulationResult without_stale = triangulate(fresh);
  if (!without_stale.valid) return s;
  s.estimate = without_stale;
  s.stale = false;
  s.stale_dropped = k - fresh;
  return s;
}

void ScoreStep(const EstimatorScore& s, const Eigen::Vector3d& p_WT, StepMetrics& m) {
  m.tri_valid = s.Usable();
  m.stale = s.estimate.valid && s.stale;
  m.visible = s.detections >= 2;
  m.valid_ceiling = s.not_missed >= 2;
  m.error_m = m.tri_valid ? (s.estimate.p_WT - p_WT).norm() : 0.0;
  m.sqrt_trace_m = m.tri_valid ? s.estimate.sqrt_trace : 0.0;
}

}  // namespace datri::world
