#include "estimator/core/tracker.h"

#include <cmath>

#include "estimator/core/triangulation.h"

namespace datri::estimator {

const char* ToString(MeasurementOutcome outcome) {
  switch (outcome) {
    case MeasurementOutcome::kApplied:
      return "applied";
    case MeasurementOutcome::kNoTrack:
      return "no_track";
    case MeasurementOutcome::kTooLate:
      return "too_late";
    case MeasurementOutcome::kDuplicate:
      return "duplicate";
    case MeasurementOutcome::kGated:
      return "gated";
    case MeasurementOutcome::kInvalid:
      return "invalid";
  }
  return "unknown";
}

void PredictConstantVelocity(double dt, double q, Vector6d& x, Matrix6d& P) {
  if (!(dt > 0.0)) return;
  x.head<3>() += dt * x.tail<3>();
  // F P F^T block by block, F = [I dt I; 0 I].
  const Eigen::Matrix3d ppp = P.topLeftCorner<3, 3>();
  const Eigen::Matrix3d ppv = P.topRightCorner<3, 3>();
  const Eigen::Matrix3d pvv = P.bottomRightCorner<3, 3>();
  const Eigen::Matrix3d new_pv = ppv + dt * pvv;
  P.topLeftCorner<3, 3>() = ppp + dt * (ppv + ppv.transpose()) + dt * dt * pvv;
  P.topRightCorner<3, 3>() = new_pv;
  P.bottomLeftCorner<3, 3>() = new_pv.transpose();
  const double q_pp = q * dt * dt * dt / 3.0;
  const double q_pv = q * dt * dt / 2.0;
  const double q_vv = q * dt;
  for (int a = 0; a < 3; ++a) {
    P(a, a) += q_pp;
    P(a, a + 3) += q_pv;
    P(a + 3, a) += q_pv;
    P(a + 3, a + 3) += q_vv;
  }
}

namespace {

bool FiniteCamera(const CameraObservation& c) {
  return c.p_WC.allFinite() && c.R_WC.allFinite() && std::isfinite(c.fx) && std::isfinite(c.fy) &&
         std::isfinite(c.cx) && std::isfinite(c.cy) && c.uv.allFinite() && c.fx > 0.0 && c.fy > 0.0;
}

enum class UpdateResult { kApplied, kGated, kInvalid };

// One EKF update of (x, P) with the pixel measurement of `cam`; (x, P) unchanged unless applied.
UpdateResult Update(const CameraObservation& cam, const NoiseSigmas& sigma, double gate_chi2,
                    Vector6d& x, Matrix6d& P) {
  const Eigen::Vector3d p = x.head<3>();
  if (!(PointInCamera(cam, p).z() > 0.0)) return UpdateResult::kInvalid;
  const ProjectionJacobians j = ComputeJacobians(cam, p);
  const Eigen::Matrix2d r = ResidualCovariance(cam, j, sigma);
  // H = [J_X 0]: only the position block of P enters the innovation covariance.
  const Eigen::Matrix<double, 6, 2> pht = P.leftCols<3>() * j.J_X.transpose();
  Eigen::Matrix2d s = j.J_X * pht.topRows<3>() + r;
  s = 0.5 * (s + s.transpose());
  const double det = s(0, 0) * s(1, 1) - s(0, 1) * s(1, 0);
  if (!(det > 0.0) || !std::isfinite(det)) return UpdateResult::kInvalid;
  Eigen::Matrix2d s_inv;
  s_inv << s(1, 1), -s(0, 1), -s(1, 0), s(0, 0);
  s_inv /= det;
  const Eigen::Vector2d y = cam.uv - j.uv;
  const double nis = y.dot(s_inv * y);
  if (!std::isfinite(nis)) return UpdateResult::kInvalid;
  if (nis > gate_chi2) return UpdateResult::kGated;
  const Eigen::Matrix<double, 6, 2> k = pht * s_inv;
  x.noalias() += k * y;
  // With the optimal gain, (I - K H) P = P - K S K^T; symmetrised against rounding.
  const Matrix6d p_new = P - k * s * k.transpose();
  P = 0.5 * (p_new + p_new.transpose());
  return UpdateResult::kApplied;
}

}  // namespace

TargetTracker::TargetTracker(const TrackerConfig& config, const NoiseSigmas& sigma)
    : config_(config), sigma_(sigma) {}

void TargetTracker::Reset() { Drop(); }

void TargetTracker::Drop() {
  active_ = false;
  head_ = 0;
  count_ = 0;
  anchor_ = Entry{};
}

void TargetTracker::Initialize(const Eigen::Vector3d& p, const Eigen::Matrix3d& cov_p, double t_s) {
  Drop();
  if (!p.allFinite() || !cov_p.allFinite() || !std::isfinite(t_s)) return;
  anchor_.t_s = t_s;
  anchor_.t_state = t_s;
  anchor_.x.head<3>() = p;
  anchor_.P.topLeftCorner<3, 3>() = 0.5 * (cov_p + cov_p.transpose());
  const double v2 = config_.init_velocity_sigma_mps * config_.init_velocity_sigma_mps;
  anchor_.P.bottomRightCorner<3, 3>() = v2 * Eigen::Matrix3d::Identity();
  active_ = true;
}

void TargetTracker::Replay(int k) {
  for (int i = k; i < count_; ++i) {
    const Entry& before = i > 0 ? At(i - 1) : anchor_;
    Entry& e = At(i);
    Vector6d x = before.x;
    Matrix6d P = before.P;
    PredictConstantVelocity(e.t_s - before.t_state, config_.accel_psd, x, P);
    const UpdateResult r = Update(e.cam, sigma_, config_.gate_chi2, x, P);
    e.used = r == UpdateResult::kApplied;
    e.gated = r == UpdateResult::kGated;
    // A refused measurement leaves the filter and its counters as they were before it.
    e.x = e.used ? x : before.x;
    e.P = e.used ? P : before.P;
    e.t_state = e.used ? e.t_s : before.t_state;
    e.applied = before.applied + (e.used ? 1 : 0);
    e.gated_run = e.used ? 0 : before.gated_run + (e.gated ? 1 : 0);
  }
}

void TargetTracker::PopOldest() {
  anchor_ = At(0);
  head_ = (head_ + 1) % kHistory;
  --count_;
}

MeasurementOutcome TargetTracker::Add(const CameraObservation& cam, double t_s, int source) {
  if (!active_) return MeasurementOutcome::kNoTrack;
  if (!FiniteCamera(cam) || !std::isfinite(t_s)) return MeasurementOutcome::kInvalid;
  const double newest = count_ > 0 ? At(count_ - 1).t_s : anchor_.t_s;
  if (t_s <= anchor_.t_s || t_s < newest - config_.window_s) return MeasurementOutcome::kTooLate;
  // Place by (time, source): after every entry that sorts before it.
  int k = count_;
  while (k > 0 && (At(k - 1).t_s > t_s || (At(k - 1).t_s == t_s && At(k - 1).source > source))) --k;
  if (k > 0 && At(k - 1).t_s == t_s && At(k - 1).source == source)
    return MeasurementOutcome::kDuplicate;
  if (count_ == kHistory) {
    if (k == 0) return MeasurementOutcome::kTooLate;
    PopOldest();
    --k;
  }
  for (int i = count_; i > k; --i) At(i) = At(i - 1);
  ++count_;
  Entry& e = At(k);
  e.cam = cam;
  e.t_s = t_s;
  e.source = source;
  Replay(k);
  // The window is measured back from the newest time; what falls out is folded in for good.
  const double front = At(count_ - 1).t_s - config_.window_s;
  // The new entry is not older than the front (refused above), so k stays >= 0.
  while (count_ > 1 && At(0).t_s < front) {
    PopOldest();
    --k;
  }
  const Entry& mine = At(k);
  if (mine.gated) {
    if (Newest().gated_run >= config_.max_consecutive_gated) Drop();
    return MeasurementOutcome::kGated;
  }
  return mine.used ? MeasurementOutcome::kApplied : MeasurementOutcome::kInvalid;
}

TrackEstimate TargetTracker::Query(double t_s) {
  TrackEstimate out;
  if (!active_) return out;
  const Entry& last = Newest();
  Vector6d x = last.x;
  Matrix6d P = last.P;
  PredictConstantVelocity(t_s - last.t_state, config_.accel_psd, x, P);
  const double age = t_s - last.t_state;
  const double sigma_p = std::sqrt(std::max(0.0, P.topLeftCorner<3, 3>().trace()));
  if (age > config_.max_coast_s || !(sigma_p <= config_.max_position_sigma_m) || !x.allFinite()) {
    Drop();
    return out;
  }
  out.valid = true;
  out.p_W = x.head<3>();
  out.v_W = x.tail<3>();
  out.cov = P;
  out.newest_age_s = std::max(0.0, age);
  out.applied = last.applied;
  return out;
}

}  // namespace datri::estimator
