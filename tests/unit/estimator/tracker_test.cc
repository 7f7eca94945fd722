// The target tracker against independent references: the closed-form constant-velocity
// transition written out as full matrices, the chi-square law of the NEES of a filter whose
// model is the truth (Monte Carlo over simulated targets and perturbed cameras), in-order
// processing for out-of-order arrival, and the track-life rules by hand.
#include "estimator/core/tracker.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/LU>

#include "estimator/core/triangulation.h"
#include "test_scenes.h"

namespace datri::estimator {
namespace {

using test::LookAt;
using test::Perturb;
using test::RefProject;

Matrix6d RandomCovariance(std::mt19937_64& rng) {
  std::normal_distribution<double> n;
  Matrix6d a;
  for (int i = 0; i < 36; ++i) a(i) = n(rng);
  return a * a.transpose() + 0.1 * Matrix6d::Identity();
}

TEST(TrackerPredict, MatchesTheClosedFormTransition) {
  std::mt19937_64 rng(1);
  std::normal_distribution<double> n;
  for (double dt : {0.001, 0.0333, 0.5, 2.0}) {
    Vector6d x;
    for (int i = 0; i < 6; ++i) x(i) = n(rng);
    const Matrix6d P = RandomCovariance(rng);
    const double q = 0.7;
    Matrix6d F = Matrix6d::Identity();
    F.topRightCorner<3, 3>() = dt * Eigen::Matrix3d::Identity();
    Matrix6d Q;
    Q << Eigen::Matrix3d::Identity() * dt * dt * dt / 3, Eigen::Matrix3d::Identity() * dt * dt / 2,
        Eigen::Matrix3d::Identity() * dt * dt / 2, Eigen::Matrix3d::Identity() * dt;
    Q *= q;
    Vector6d x_got = x;
    Matrix6d P_got = P;
    PredictConstantVelocity(dt, q, x_got, P_got);
    EXPECT_LT((x_got - F * x).norm(), 1e-12);
    EXPECT_LT((P_got - (F * P * F.transpose() + Q)).norm(), 1e-10 * (1 + P.norm()));
  }
}

TEST(TrackerPredict, TwoStepsEqualOneOfTheirSum) {
  // The white-noise-acceleration model is consistent under composition: Q(a) then Q(b) through
  // F(b) is Q(a + b).
  std::mt19937_64 rng(2);
  Vector6d x = Vector6d::LinSpaced(-1.0, 2.0);
  const Matrix6d P = RandomCovariance(rng);
  Vector6d x1 = x, x2 = x;
  Matrix6d P1 = P, P2 = P;
  PredictConstantVelocity(0.3, 2.0, x1, P1);
  PredictConstantVelocity(0.45, 2.0, x1, P1);
  PredictConstantVelocity(0.75, 2.0, x2, P2);
  EXPECT_LT((x1 - x2).norm(), 1e-12);
  EXPECT_LT((P1 - P2).norm(), 1e-10 * P2.norm());
}

// A simulated target and three cameras around it; measurements from perturbed cameras (the
// multi-source budget) and the nominal cameras given to the tracker.
struct Scene {
  std::vector<CameraObservation> cams;
  NoiseSigmas sigma;
  TrackerConfig config;
};

Scene MakeScene() {
  Scene s;
  const Eigen::Vector3d aim(0, 0, 30);
  s.cams = {LookAt({-70, -20, 25}, aim), LookAt({60, -50, 35}, aim, 2.0 * test::kF0),
            LookAt({10, 80, 20}, aim)};
  s.sigma.pixel = 2.0;
  s.sigma.position = 0.3;
  s.sigma.attitude = 0.3 * M_PI / 180;
  s.sigma.gimbal = 0.2 * M_PI / 180;
  s.sigma.focal_fraction = 0.005;
  s.sigma.principal = 1.0;
  s.config.accel_psd = 0.5;
  s.config.init_velocity_sigma_mps = 3.0;
  s.config.gate_chi2 = 1e6;  // a consistency test keeps every measurement
  return s;
}

// One detection of the true target by a camera whose true parameters are the nominal ones
// perturbed by a draw of the budget.
CameraObservation Measure(const CameraObservation& nominal, const NoiseSigmas& s,
                          const Eigen::Vector3d& p_true, std::mt19937_64& rng) {
  std::normal_distribution<double> n;
  Eigen::Matrix<double, 12, 1> t;
  for (int k = 0; k < 3; ++k) t(k) = s.position * n(rng);
  for (int k = 3; k < 6; ++k) t(k) = s.attitude * n(rng);
  t(6) = s.gimbal * n(rng);
  t(7) = s.gimbal * n(rng);
  const double df = s.focal_fraction * nominal.fx * n(rng);
  t(8) = df;
  t(9) = df * nominal.fy / nominal.fx;
  t(10) = s.principal * n(rng);
  t(11) = s.principal * n(rng);
  CameraObservation seen = nominal;
  seen.uv =
      RefProject(Perturb(nominal, t), p_true) + Eigen::Vector2d(s.pixel * n(rng), s.pixel * n(rng));
  return seen;
}

// The truth: constant velocity driven by white acceleration of density q, sampled exactly.
struct Truth {
  Vector6d x;
  void Step(double dt, double q, std::mt19937_64& rng) {
    std::normal_distribution<double> n;
    Eigen::Matrix2d qb;
    qb << dt * dt * dt / 3, dt * dt / 2, dt * dt / 2, dt;
    const Eigen::Matrix2d l = (q * qb).llt().matrixL();
    for (int a = 0; a < 3; ++a) {
      const Eigen::Vector2d w = l * Eigen::Vector2d(n(rng), n(rng));
      x(a) += dt * x(a + 3) + w(0);
      x(a + 3) += w(1);
    }
  }
};

TEST(TrackerConsistency, NeesFollowsChiSquareOverMonteCarloRuns) {
  const Scene s = MakeScene();
  constexpr int kRuns = 300;
  constexpr int kSteps = 90;  // 3 s at 30 Hz; each camera reports every third step
  constexpr double kDt = 1.0 / 30.0;
  std::vector<double> nees_sum(kSteps, 0.0);
  std::vector<int> nees_n(kSteps, 0);
  std::mt19937_64 rng(7);
  std::normal_distribution<double> n;
  for (int run = 0; run < kRuns; ++run) {
    Truth truth;
    truth.x << 5 * n(rng), 5 * n(rng), 30 + 3 * n(rng), 3 * n(rng), 3 * n(rng), 3 * n(rng);
    // A consistent start: the initial position error drawn from the covariance given.
    const Eigen::Matrix3d p0 = Eigen::Vector3d(1.0, 0.8, 1.5).asDiagonal();
    const Eigen::Vector3d e0 = p0.llt().matrixL() * Eigen::Vector3d(n(rng), n(rng), n(rng));
    TargetTracker tracker(s.config, s.sigma);
    // The initial velocity prior is zero with sigma 3 m/s, as the truth's velocity is drawn.
    tracker.Initialize(truth.x.head<3>() + e0, p0, 0.0);
    for (int k = 1; k < kSteps; ++k) {
      truth.Step(kDt, s.config.accel_psd, rng);
      const double t = k * kDt;
      const int c = k % 3;
      ASSERT_EQ(tracker.Add(Measure(s.cams[c], s.sigma, truth.x.head<3>(), rng), t, c),
                MeasurementOutcome::kApplied);
      const TrackEstimate e = tracker.Query(t);
      ASSERT_TRUE(e.valid);
      const Eigen::Vector3d d = e.p_W - truth.x.head<3>();
      nees_sum[k] += d.dot(e.cov.topLeftCorner<3, 3>().inverse() * d);
      ++nees_n[k];
    }
  }
  // Mean NEES over the runs at a step is chi-square(3 R) / R: mean 3, sd sqrt(6 / R) = 0.141;
  // over the whole horizon the per-step means average 3 with sd ~0.141 / sqrt(steps / corr).
  double total = 0.0;
  int outside = 0;
  for (int k = 1; k < kSteps; ++k) {
    const double m = nees_sum[k] / nees_n[k];
    total += m;
    if (std::abs(m - 3.0) > 3.29 * std::sqrt(6.0 / kRuns)) ++outside;  // 99.9 % two-sided
  }
  const double mean = total / (kSteps - 1);
  EXPECT_NEAR(mean, 3.0, 0.25) << "mean NEES over the horizon";
  // Linearisation and the per-camera correlation of u and v leave a few steps outside.
  EXPECT_LE(outside, 5) << "steps whose mean NEES is outside the 99.9 % band";
}

TEST(TrackerConsistency, TrackBeatsTheIntersectionOfHeldRays) {
  // The paper's estimator intersects the newest ray of each camera, as old as it is; the track
  // fuses them at their times and predicts to now. Cameras report in turn (one per step), so
  // the held rays are 0, 1 and 2 steps old.
  const Scene s = MakeScene();
  std::mt19937_64 rng(11);
  Truth truth;
  truth.x << 0, 0, 30, 4, -2, 0.5;
  TargetTracker tracker(s.config, s.sigma);
  tracker.Initialize(truth.x.head<3>() + Eigen::Vector3d(2, -1, 1),
                     4.0 * Eigen::Matrix3d::Identity(), 0.0);
  EstimatorConfig tri_config;
  tri_config.sigma = s.sigma;
  std::vector<CameraObservation> held = s.cams;
  double track_sq = 0, tri_sq = 0;
  int n = 0;
  for (int k = 1; k <= 300; ++k) {  // 10 s: the target stays in front of every camera
    truth.Step(1.0 / 30, s.config.accel_psd, rng);
    const int c = k % 3;
    held[c] = Measure(s.cams[c], s.sigma, truth.x.head<3>(), rng);
    tracker.Add(held[c], k / 30.0, c);
    const TrackEstimate e = tracker.Query(k / 30.0);
    const TriangulationResult tri = Triangulate(held, tri_config);
    if (k < 60 || !tri.valid) continue;  // after the track has settled
    ASSERT_TRUE(e.valid);
    track_sq += (e.p_W - truth.x.head<3>()).squaredNorm();
    tri_sq += (tri.p_WT - truth.x.head<3>()).squaredNorm();
    ++n;
  }
  ASSERT_EQ(n, 241);
  const double track_rmse = std::sqrt(track_sq / n), tri_rmse = std::sqrt(tri_sq / n);
  EXPECT_LT(track_rmse, 0.6 * tri_rmse) << "track " << track_rmse << " m, rays " << tri_rmse;
}

TEST(TrackerOutOfOrder, DelayedArrivalGivesTheInOrderEstimate) {
  const Scene s = MakeScene();
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> lag(0.0, 0.15);
  struct M {
    CameraObservation cam;
    double t;
    int source;
    double arrival;
  };
  std::vector<M> ms;
  Truth truth;
  truth.x << 0, 0, 30, 5, 1, 0;
  for (int k = 1; k <= 240; ++k) {
    truth.Step(1.0 / 30, 0.5, rng);
    for (int c = 0; c < 3; ++c)
      if ((k + c) % 2 == 0)
        ms.push_back({Measure(s.cams[c], s.sigma, truth.x.head<3>(), rng), k / 30.0, c,
                      k / 30.0 + lag(rng)});
  }
  TargetTracker in_order(s.config, s.sigma), delayed(s.config, s.sigma);
  const Eigen::Vector3d p0(1, -1, 31);
  in_order.Initialize(p0, Eigen::Matrix3d::Identity(), 0.0);
  delayed.Initialize(p0, Eigen::Matrix3d::Identity(), 0.0);
  for (const M& m : ms) ASSERT_EQ(in_order.Add(m.cam, m.t, m.source), MeasurementOutcome::kApplied);
  std::vector<M> arrivals = ms;
  std::stable_sort(arrivals.begin(), arrivals.end(),
                   [](const M& a, const M& b) { return a.arrival < b.arrival; });
  int reordered = 0;
  for (std::size_t i = 0; i + 1 < arrivals.size(); ++i)
    if (arrivals[i + 1].t < arrivals[i].t) ++reordered;
  ASSERT_GT(reordered, 50) << "the lag must reorder the measurements";
  for (const M& m : arrivals)
    ASSERT_EQ(delayed.Add(m.cam, m.t, m.source), MeasurementOutcome::kApplied);
  const TrackEstimate a = in_order.Query(8.2);
  const TrackEstimate b = delayed.Query(8.2);
  ASSERT_TRUE(a.valid && b.valid);
  // The same operations in the same order from the same state: equal to the last bit.
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(a.p_W[k], b.p_W[k]);
    EXPECT_EQ(a.v_W[k], b.v_W[k]);
  }
  EXPECT_EQ(a.cov, b.cov);
  EXPECT_EQ(a.applied, b.applied);
  EXPECT_EQ(a.applied, static_cast<std::int64_t>(ms.size()));
}

TEST(TrackerLife, RefusesLateDuplicateAndBadInput) {
  const Scene s = MakeScene();
  std::mt19937_64 rng(5);
  const Eigen::Vector3d p(0, 0, 30);
  TargetTracker tr(s.config, s.sigma);
  EXPECT_EQ(tr.Add(Measure(s.cams[0], s.sigma, p, rng), 0.1, 0), MeasurementOutcome::kNoTrack);
  tr.Initialize(p, Eigen::Matrix3d::Identity(), 1.0);
  EXPECT_EQ(tr.Add(Measure(s.cams[0], s.sigma, p, rng), 1.0, 0), MeasurementOutcome::kTooLate);
  EXPECT_EQ(tr.Add(Measure(s.cams[0], s.sigma, p, rng), 1.1, 0), MeasurementOutcome::kApplied);
  EXPECT_EQ(tr.Add(Measure(s.cams[1], s.sigma, p, rng), 1.1, 0), MeasurementOutcome::kDuplicate);
  EXPECT_EQ(tr.Add(Measure(s.cams[1], s.sigma, p, rng), 1.1, 1), MeasurementOutcome::kApplied);
  CameraObservation bad = Measure(s.cams[2], s.sigma, p, rng);
  bad.uv.x() = std::nan("");
  EXPECT_EQ(tr.Add(bad, 1.2, 2), MeasurementOutcome::kInvalid);
  // Beyond the window behind the newest measurement.
  EXPECT_EQ(tr.Add(Measure(s.cams[2], s.sigma, p, rng), 3.0, 2), MeasurementOutcome::kApplied);
  EXPECT_EQ(tr.Add(Measure(s.cams[0], s.sigma, p, rng), 3.0 - s.config.window_s - 0.01, 0),
            MeasurementOutcome::kTooLate);
  // A camera that sees the target behind it.
  CameraObservation behind = s.cams[0];
  behind.R_WC = -behind.R_WC;
  EXPECT_EQ(tr.Add(behind, 3.1, 0), MeasurementOutcome::kInvalid);
  // 1.1 (two sources) fell out of the window when 3.0 came; the camera that cannot see the
  // target stays buffered (a later replay may apply it), the non-finite one was never kept.
  EXPECT_EQ(tr.buffered(), 2);
}

TEST(TrackerLife, CoastsThenDropsAndRestarts) {
  const Scene s = MakeScene();
  std::mt19937_64 rng(6);
  const Eigen::Vector3d p(0, 0, 30);
  TargetTracker tr(s.config, s.sigma);
  tr.Initialize(p, Eigen::Matrix3d::Identity(), 0.0);
  ASSERT_EQ(tr.Add(Measure(s.cams[0], s.sigma, p, rng), 0.5, 0), MeasurementOutcome::kApplied);
  const TrackEstimate coast = tr.Query(0.5 + s.config.max_coast_s - 0.01);
  EXPECT_TRUE(coast.valid);
  EXPECT_NEAR(coast.newest_age_s, s.config.max_coast_s - 0.01, 1e-12);
  EXPECT_FALSE(tr.Query(0.5 + s.config.max_coast_s + 0.01).valid);
  EXPECT_FALSE(tr.Active());
  tr.Initialize(p, Eigen::Matrix3d::Identity(), 5.0);
  EXPECT_TRUE(tr.Query(5.0).valid);
  EXPECT_EQ(tr.Query(5.0).applied, 0);
}

TEST(TrackerLife, GateRefusesOutliersAndDropsAfterARun) {
  Scene s = MakeScene();
  s.config.gate_chi2 = 18.42;
  s.config.max_consecutive_gated = 3;
  std::mt19937_64 rng(8);
  const Eigen::Vector3d p(0, 0, 30);
  TargetTracker tr(s.config, s.sigma);
  tr.Initialize(p, 0.25 * Eigen::Matrix3d::Identity(), 0.0);
  auto outlier = [&](double t) {
    CameraObservation c = Measure(s.cams[0], s.sigma, p, rng);
    c.uv.x() += 300.0;  // a false detection 300 px off
    return tr.Add(c, t, 0);
  };
  EXPECT_EQ(outlier(0.1), MeasurementOutcome::kGated);
  EXPECT_EQ(tr.Add(Measure(s.cams[1], s.sigma, p, rng), 0.2, 1), MeasurementOutcome::kApplied);
  EXPECT_EQ(outlier(0.3), MeasurementOutcome::kGated);
  EXPECT_EQ(outlier(0.4), MeasurementOutcome::kGated);
  EXPECT_TRUE(tr.Active());
  EXPECT_EQ(outlier(0.5), MeasurementOutcome::kGated);
  EXPECT_FALSE(tr.Active()) << "three gated in a row drop the track";
}

TEST(TrackerLife, FullBufferFoldsTheOldestAndStillTracks) {
  const Scene s = MakeScene();
  std::mt19937_64 rng(9);
  const Eigen::Vector3d p(0, 0, 30);
  TargetTracker tr(s.config, s.sigma);
  tr.Initialize(p, Eigen::Matrix3d::Identity(), 0.0);
  for (int k = 1; k <= 3 * TargetTracker::kHistory; ++k)
    ASSERT_EQ(tr.Add(Measure(s.cams[k % 3], s.sigma, p, rng), k * 0.01, k % 3),
              MeasurementOutcome::kApplied);
  EXPECT_EQ(tr.buffered(), TargetTracker::kHistory);
  // Older than everything buffered: too late, since what was folded cannot be replayed.
  EXPECT_EQ(tr.Add(Measure(s.cams[0], s.sigma, p, rng), 0.015, 0), MeasurementOutcome::kTooLate);
  const TrackEstimate e = tr.Query(0.5);
  ASSERT_TRUE(e.valid);
  EXPECT_LT((e.p_W - p).norm(), 1.0);
  EXPECT_EQ(e.applied, 3 * TargetTracker::kHistory);
}

}  // namespace
}  // namespace datri::estimator
