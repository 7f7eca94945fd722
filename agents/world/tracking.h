// The estimator's target track at one step, from the records it holds: the same call in the
// vectorized simulator and in datri-estimator, so that both runtimes hold the same track.
//
// Per step: each held record with a detection that is newer than the last one taken from its
// agent is a measurement at its generation time (the step's time minus the record's AoI),
// given to the tracker in (time, agent) order; without an active track, the step's valid
// triangulation starts one at the newest generation time of the records it used, with its
// covariance widened by the target's possible motion over the records' age spread. Then the
// track is queried at the step's time, and scored against the truth.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>

#include <Eigen/Core>

#include "agents/core/observation.h"
#include "agents/world/env_config.h"
#include "agents/world/scoring.h"
#include "estimator/core/tracker.h"

namespace datri::world {

// 95 % quantile of the chi-square distribution with 3 degrees of freedom: the NEES bound of a
// consistent position covariance.
inline constexpr double kNees95Dof3 = 7.814727903251178;

// Measurement outcomes counted over a track's life (for reports and tests).
struct TrackCounts {
  std::int64_t applied = 0;
  std::int64_t too_late = 0;
  std::int64_t gated = 0;
  std::int64_t invalid = 0;      // behind the camera, non-finite, a duplicate
  std::int64_t no_track = 0;     // detections while no track was active
  std::int64_t initialised = 0;  // tracks started
  std::int64_t at_start = 0;     // new records that went into a starting triangulation
};

struct TrackState {
  estimator::TargetTracker tracker;
  // Generation time of the newest record taken from each agent (-inf: none yet).
  std::array<double, agents::kMaxAgents> last_gen_s{};
  estimator::TrackEstimate estimate;  // at the last step
  TrackCounts counts;

  explicit TrackState(const EnvConfig& c = EnvConfig());
  void Reset();
};

// The tracker's measurement noise: the estimator's budget, with the variance of each camera
// pose source multiplied by the number of records over which its error stays the same,
// max(1, min(correlation time, tracker.bias_memory_s) / MeanRecordIntervalS). Such an error does
// not average out over the records the track fuses; counted as independent it would make the
// track's covariance far too small. (A bias state per camera would also estimate it; this only
// keeps the covariance honest.)
estimator::NoiseSigmas TrackerSigmas(const EnvConfig& c);

// Feeds the step's new records to the tracker (or starts a track from `score`'s valid
// triangulation) and queries it at t_s. `held` has C entries, indexed by agent id.
void TrackHeld(const EnvConfig& c, const agents::HeldRecord* held, double t_s,
               const EstimatorScore& score, TrackState& s);

// The track's scores at one step against the truth.
struct TrackScore {
  bool valid = false;
  double error_m = 0.0;  // |p_track - p_WT| when valid
  double nees = 0.0;     // e^T P_pos^-1 e when valid (0 if P_pos is singular)
};
TrackScore ScoreTrack(const estimator::TrackEstimate& t, const Eigen::Vector3d& p_WT);

// The newest record's age as TargetTrack carries it (whole nanoseconds), and back: the simulator
// rounds what its agents see of the track as the wire does, so both runtimes observe the same.
inline std::int64_t TrackAgeToWireNs(double age_s) { return std::llround(age_s * 1e9); }
inline double TrackAgeFromWireNs(std::int64_t age_ns) { return static_cast<double>(age_ns) * 1e-9; }

// What an agent observes of the estimator's track (observation.use_track): the track `t` as
// received (its age through the wire's rounding), published at step `track_step`, predicted to
// `step` by the tracker's constant-velocity model; invalid when `t` is invalid or not older.
// The simulator gives the agents of step k the track of step k - 1; datri-agent, the newest it
// holds (in lockstep: that of step k - 1, which it waits for).
agents::TrackView TrackForView(const EnvConfig& c, const estimator::TrackEstimate& t,
                               int track_step, int step);

}  // namespace datri::world
