// Scoring of the centralized estimator's view at one step (the paper's Table I metrics per step):
// the multi-source triangulation of the records it holds (one per agent, noisy path, through the
// agent -> estimator links), its validity, error against the truth, visibility, and the validity
// ceiling that the misses no action can change leave (occlusion, a recall draw above recall_max). The vectorized simulator and datri-estimator
// both call ScoreStep.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>

#include <Eigen/Core>

#include "agents/core/observation.h"
#include "agents/world/env_config.h"
#include "agents/world/step_rules.h"
#include "estimator/core/triangulation.h"

namespace datri::world {

// Per world, the step just taken (estimator's view; for datri-eval and traces).
struct StepMetrics {
  int step = 0;                     // steps since the episode start, after this step
  bool tri_valid = false;           // the estimator's triangulation is valid and not stale
  bool stale = false;               // the triangulation is valid but uses a record older than
                                    // estimator.max_record_age_s (so tri_valid is false)
  bool visible = false;             // >= 2 valid detections held by the estimator
  // >= 2 records held by the estimator whose detector miss draw did not fall: the step a policy
  // keeping the target in every view, big enough and in range could have made valid. visible
  // (and so tri_valid) implies it; the miss draws do not depend on the actions.
  bool valid_ceiling = false;
  double error_m = 0.0;             // |p_est - p_WT| when tri_valid
  double sqrt_trace_m = 0.0;        // sqrt(tr Sigma_X), multi-source, when tri_valid
  bool track_valid = false;         // the estimator's tracker holds a track (tracking.h)
  double track_error_m = 0.0;       // |p_track - p_WT| when track_valid
  double track_nees = 0.0;          // NEES of the track's position when track_valid
  int collisions = 0;               // agent pairs closer than d_min this step
  double mean_target_distance_m = 0.0;  // mean agent-target distance
  EndReason end = EndReason::kNone;     // why the episode ended at this step (kNone: it goes on)
};

struct EstimatorScore {
  estimator::TriangulationResult estimate;
  double max_aoi_s = 0.0;  // the oldest record with a detection among those held (0 if none)
  // Some record with a detection is above StaleBoundS and the records below it do not
  // triangulate without it: the estimate (of all records) does not stand.
  bool stale = false;
  // Records with a detection left out of the estimate as stale (only when at least two fresh
  // ones triangulate without them, so never with two agents).
  int stale_dropped = 0;
  // The estimate stands: a valid triangulation of records none of which is stale.
  bool Usable() const { return estimate.valid && !stale; }
  int detections = 0;  // held records with a valid detection (rays)
  int not_missed = 0;  // held records whose miss draw did not fall (simulator only)
};

// The mean interval between two records of one agent at the estimator (the inter-agent
// link's sampling interval, at least one step).
double MeanRecordIntervalS(const EnvConfig& c);
// The age above which a held record makes the estimate stale (estimator.max_record_age_s, or
// from the link when it is -1); +inf when the bound is off (0).
double StaleBoundS(const EnvConfig& c);

// `held` has C entries, indexed by agent id.
EstimatorScore ScoreHeld(const EnvConfig& c, const agents::HeldRecord* held);

// Fills the estimator's fields of `m` (tri_valid, visible, valid_ceiling, error, sqrt_trace).
void ScoreStep(const EstimatorScore& s, const Eigen::Vector3d& p_WT, StepMetrics& m);

// AoI as the estimator reports it (TargetEstimate.aoi_ns): nanoseconds, -1 without data.
inline std::int64_t AoiNs(const agents::HeldRecord& h) {
  return h.has_data ? static_cast<std::int64_t>(std::llround(h.aoi_s * 1e9)) : -1;
}

}  // namespace datri::world
