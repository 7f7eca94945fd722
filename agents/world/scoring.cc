#include "agents/world/scoring.h"

#include <algorithm>
#include <span>

#include "agents/core/record.h"

namespace datri::world {

EstimatorScore ScoreHeld(const EnvConfig& c, const agents::HeldRecord* held) {
  std::array<estimator::CameraObservation, agents::kMaxAgents> cams;
  EstimatorScore s;
  int k = 0;
  for (int i = 0; i < c.num_agents; ++i) {
    const agents::HeldRecord& h = held[i];
    if (!h.has_data) continue;
    if (h.record.miss_drawn < 0.5) ++s.not_missed;
    if (agents::HasDetection(h.record)) {
      cams[k++] = agents::CameraObservationFromRecord(h.record, c.agent.camera);
      s.max_aoi_s = std::max(s.max_aoi_s, h.aoi_s);
    }
  }
  s.stale = c.estimator.max_record_age_s > 0.0 && s.max_aoi_s > c.estimator.max_record_age_s;
  s.detections = k;
  s.estimate = estimator::Triangulate(std::span<const estimator::CameraObservation>(cams.data(), k),
                                      c.estimator, estimator::CovarianceModel::kMultiSource);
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
