// A delay-compensating target tracker: an extended Kalman filter on the target's position and
// velocity (constant-velocity model, continuous white-noise acceleration) that fuses each
// camera's time-stamped detection as a pixel measurement and predicts the target to the query
// time. The paper's estimate is the instantaneous intersection of the held rays, each as old as
// its record; the track answers "where is the target now" with a covariance that grows with the
// age of what it last saw.
//
// Measurements. One camera observation (pose, gimbal, intrinsics and detected pixel of one
// record) at its generation time t. The model is the pinhole projection uv = pi(p_WT(t)) with
// the covariance of the triangulation's multi-source budget (ResidualCovariance: pixel, camera
// position and attitude, gimbal, intrinsics, linearised at the predicted position), so that the
// tracker and the triangulation use the same sigmas.
//
// Out-of-sequence measurements. Records of different agents reach the estimator with different
// delays, so generation times arrive out of order. The tracker keeps the last kHistory
// measurements sorted by (time, source) with the filter's posterior after each; a measurement
// older than the newest is inserted at its place and the later ones are re-applied from there,
// so the result equals in-order processing of the same measurements (exactly, in floating
// point, as long as they are all within the buffer). A measurement older than the oldest one
// buffered (or than the window) is refused as too late.
//
// Track life. Initialize starts a track (the caller uses the first valid triangulation); a
// measurement whose normalised innovation squared exceeds gate_chi2 is refused (gated); the
// track is dropped (Active() false) when max_consecutive_gated measurements in a row were gated,
// when its newest measurement is older than max_coast_s at a query, or when its position sigma
// exceeds max_position_sigma_m. A dropped track waits for the next Initialize.
//
// Allocation-free after construction; never throws; non-finite input is refused.
#pragma once

#include <array>
#include <cstdint>

#include <Eigen/Core>

#include "estimator/core/camera_observation.h"
#include "estimator/core/config.h"

namespace datri::estimator {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;

enum class MeasurementOutcome : std::uint8_t {
  kApplied,    // the measurement updated the track
  kNoTrack,    // no active track
  kTooLate,    // older than the buffer or the window
  kDuplicate,  // the same (time, source) is already buffered
  kGated,      // innovation outside the gate
  kInvalid,    // non-finite, focal length <= 0, or the predicted target behind the camera
};

const char* ToString(MeasurementOutcome outcome);

// The track at a query time.
struct TrackEstimate {
  bool valid = false;                             // an active track exists
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();  // m, position at the query time
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();  // m/s
  Matrix6d cov = Matrix6d::Zero();                // covariance of (p, v), m^2, m^2/s, m^2/s^2
  double newest_age_s = 0.0;  // s, query time - generation time of the newest measurement used
  std::int64_t applied = 0;   // measurements applied since the track started
};

// Constant-velocity transition over dt: x' = F x, P' = F P F^T + Q with
// F = [I dt I; 0 I], Q = q [dt^3/3 I, dt^2/2 I; dt^2/2 I, dt I] (exposed for tests).
void PredictConstantVelocity(double dt, double accel_psd, Vector6d& x, Matrix6d& P);

class TargetTracker {
 public:
  static constexpr int kHistory = 16;

  explicit TargetTracker(const TrackerConfig& config = TrackerConfig(),
                         const NoiseSigmas& sigma = NoiseSigmas());

  // Drops the track and the buffer.
  void Reset();
  // Starts a track at time t: position p with covariance cov_p, zero velocity with
  // init_velocity_sigma_mps; measurements at or before t are then refused as too late.
  void Initialize(const Eigen::Vector3d& p, const Eigen::Matrix3d& cov_p, double t_s);
  // Fuses one camera's detection generated at t_s; `source` (e.g. the agent id) orders
  // measurements of equal time and identifies duplicates.
  MeasurementOutcome Add(const CameraObservation& cam, double t_s, int source);
  // Drops the track when its newest measurement is older than max_coast_s at t_s or its
  // position sigma is above the bound; then the track predicted to t_s (valid = Active()).
  TrackEstimate Query(double t_s);

  bool Active() const { return active_; }
  int buffered() const { return count_; }
  const TrackerConfig& config() const { return config_; }

 private:
  struct Entry {
    CameraObservation cam;
    double t_s = 0.0;
    int source = 0;
    bool used = false;   // the update was applied
    bool gated = false;  // the update was refused by the gate
    // The filter after this entry, at t_state (the newest applied time so far: a refused
    // entry leaves the filter as it was), with the counters of the track life.
    Vector6d x = Vector6d::Zero();
    Matrix6d P = Matrix6d::Zero();
    double t_state = 0.0;
    int gated_run = 0;         // gated entries in a row ending here
    std::int64_t applied = 0;  // applied since the track started, this one included
  };

  Entry& At(int k) { return buffer_[(head_ + k) % kHistory]; }
  const Entry& At(int k) const { return buffer_[(head_ + k) % kHistory]; }
  // Re-applies entries k.. from the filter before k.
  void Replay(int k);
  // The filter after the newest entry (the anchor when the buffer is empty).
  const Entry& Newest() const { return count_ > 0 ? At(count_ - 1) : anchor_; }
  // Folds the oldest entry into the anchor.
  void PopOldest();
  void Drop();

  TrackerConfig config_;
  NoiseSigmas sigma_;
  bool active_ = false;
  // The filter before the oldest buffered entry (its t_s: measurements at or before it are
  // too late).
  Entry anchor_;
  std::array<Entry, kHistory> buffer_{};
  int head_ = 0;
  int count_ = 0;
};

}  // namespace datri::estimator
