#include "agents/world/tracking.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Cholesky>

#include "agents/core/record.h"
#include "agents/world/perception.h"

namespace datri::world {

namespace {

// Two records of one agent closer in time than this are the same record (generation times
// are recovered as step time minus AoI, which rounds).
constexpr double kSameRecordS = 1e-9;

struct NewRecord {
  double t_s;
  int agent;
};

}  // namespace

estimator::NoiseSigmas TrackerSigmas(const EnvConfig& c) {
  estimator::NoiseSigmas s = c.estimator.sigma;
  const double interval = MeanRecordIntervalS(c);
  const double memory = c.estimator.tracker.bias_memory_s;
  auto inflate = [&](double& sigma, double tau_s) {
    sigma *= std::sqrt(std::max(1.0, std::min(tau_s, memory) / interval));
  };
  inflate(s.position, c.pose_noise_correlation.position_s);
  inflate(s.attitude, c.pose_noise_correlation.attitude_s);
  inflate(s.gimbal, c.pose_noise_correlation.gimbal_s);
  return s;
}

TrackState::TrackState(const EnvConfig& c) : tracker(c.estimator.tracker, TrackerSigmas(c)) {
  Reset();
}

void TrackState::Reset() {
  tracker.Reset();
  last_gen_s.fill(-std::numeric_limits<double>::infinity());
  estimate = {};
  counts = {};
}

void TrackHeld(const EnvConfig& c, const agents::HeldRecord* held, double t_s,
               const EstimatorScore& score, TrackState& s) {
  std::array<NewRecord, agents::kMaxAgents> fresh;
  int n = 0;
  double oldest_used = std::numeric_limits<double>::infinity();
  double newest_used = -std::numeric_limits<double>::infinity();
  for (int i = 0; i < c.num_agents; ++i) {
    const agents::HeldRecord& h = held[i];
    if (!h.has_data || !agents::HasDetection(h.record)) continue;
    const double t_gen = t_s - h.aoi_s;
    oldest_used = std::min(oldest_used, t_gen);
    newest_used = std::max(newest_used, t_gen);
    if (t_gen > s.last_gen_s[i] + kSameRecordS) {
      s.last_gen_s[i] = t_gen;
      fresh[n++] = {t_gen, i};
    }
  }
  // (time, agent) order; insertion, since there are at most kMaxAgents.
  for (int k = 1; k < n; ++k)
    for (int j = k; j > 0 && fresh[j].t_s < fresh[j - 1].t_s; --j)
      std::swap(fresh[j], fresh[j - 1]);

  if (!s.tracker.Active() && score.Usable()) {
    // The rays met somewhere along the target's path over the records' age spread: widen the
    // position covariance by the distance an init_velocity_sigma target covers in it.
    const double spread = newest_used - oldest_used;
    const double sv = c.estimator.tracker.init_velocity_sigma_mps * spread;
    const Eigen::Matrix3d cov = score.estimate.cov + sv * sv * Eigen::Matrix3d::Identity();
    s.tracker.Initialize(score.estimate.p_WT, cov, newest_used);
    ++s.counts.initialised;
    s.counts.at_start += n;
    n = 0;  // the records of this step are in the initial estimate
  }
  if (!s.tracker.Active()) {
    s.counts.no_track += n;
    n = 0;
  }
  for (int k = 0; k < n; ++k) {
    const agents::AgentRecord& r = held[fresh[k].agent].record;
    const estimator::CameraObservation cam = agents::CameraObservationFromRecord(r, c.agent.camera);
    switch (s.tracker.Add(cam, fresh[k].t_s, fresh[k].agent)) {
      case estimator::MeasurementOutcome::kApplied:
        ++s.counts.applied;
        break;
      case estimator::MeasurementOutcome::kTooLate:
        ++s.counts.too_late;
        break;
      case estimator::MeasurementOutcome::kGated:
        ++s.counts.gated;
        break;
      case estimator::MeasurementOutcome::kNoTrack:
        ++s.counts.no_track;
        break;
      case estimator::MeasurementOutcome::kInvalid:
      case estimator::MeasurementOutcome::kDuplicate:
        ++s.counts.invalid;
        break;
    }
  }
  s.estimate = s.tracker.Query(t_s);
}

TrackScore ScoreTrack(const estimator::TrackEstimate& t, const Eigen::Vector3d& p_WT) {
  TrackScore out;
  if (!t.valid) return out;
  out.valid = true;
  const Eigen::Vector3d e = t.p_W - p_WT;
  out.error_m = e.norm();
  const Eigen::LDLT<Eigen::Matrix3d> ldlt(t.cov.topLeftCorner<3, 3>());
  if (ldlt.info() == Eigen::Success && ldlt.isPositive()) {
    const double nees = e.dot(ldlt.solve(e));
    out.nees = std::isfinite(nees) ? nees : 0.0;
  }
  return out;
}

agents::TrackView TrackForView(const EnvConfig& c, const estimator::TrackEstimate& t,
                               int track_step, int step) {
  agents::TrackView v;
  if (!t.valid || track_step >= step) return v;
  const double dt = StepTimeS(c, step) - StepTimeS(c, track_step);
  estimator::Vector6d x;
  x << t.p_W, t.v_W;
  estimator::Matrix6d P = t.cov;
  estimator::PredictConstantVelocity(dt, c.estimator.tracker.accel_psd, x, P);
  v.valid = true;
  v.p_W = x.head<3>();
  v.v_W = x.tail<3>();
  v.sigma_m = std::sqrt(std::max(0.0, P.topLeftCorner<3, 3>().trace()));
  v.age_s = TrackAgeFromWireNs(TrackAgeToWireNs(t.newest_age_s)) + dt;
  return v;
}

}  // namespace datri::world
