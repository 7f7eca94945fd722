// The estimator's track in the single-world step (world::TrackHeld through World): every new
// record the estimator holds reaches the tracker exactly once, a track starts at the
// triangulation that started it, and a save/load round trip continues the track bit for bit.
#include "agents/world/tracking.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "agents/core/record.h"
#include "agents/world/world.h"
#include "estimator/core/triangulation.h"

namespace datri::world {
namespace {

EnvConfig EasyFull() {
  EnvConfig c = WorldPreset("easy");
  c.curriculum.pinned_level = 1.0;
  return c;
}

// Actions that keep the cameras still: the easy world's cameras see the target from the start.
std::vector<float> Still(const EnvConfig& c) {
  return std::vector<float>(static_cast<std::size_t>(c.num_agents) * agents::kActionDim, 0.0f);
}

TEST(TrackHeld, EveryNewRecordReachesTheTrackerOnce) {
  const EnvConfig c = EasyFull();
  World w(c);
  std::vector<float> rewards(c.num_agents);
  const std::vector<float> actions = Still(c);
  std::int64_t expected = 0;
  for (std::uint64_t seed : {3u, 4u}) {
    w.Reset(seed, {});
    // Distinct (agent, generation step) of the held records with a detection, counted from the
    // estimator's held records alone.
    std::set<std::pair<int, long>> seen;
    const TrackCounts before = w.track().counts;  // Reset clears them
    EXPECT_EQ(before.applied, 0);
    for (int k = 0; k < 200 && w.last_step().end == EndReason::kNone; ++k) {
      w.Step(actions.data(), rewards.data());
      for (int i = 0; i < c.num_agents; ++i) {
        const agents::HeldRecord& h = w.estimator_held(i);
        if (!h.has_data || h.record.det_valid < 0.5) continue;
        seen.insert({i, std::lround((w.time_s() - h.aoi_s) / c.dt_s)});
      }
    }
    const TrackCounts& n = w.track().counts;
    const std::int64_t taken =
        n.applied + n.too_late + n.gated + n.invalid + n.no_track + n.at_start;
    EXPECT_EQ(taken, static_cast<std::int64_t>(seen.size())) << "seed " << seed;
    EXPECT_GE(n.initialised, 1);
    EXPECT_GT(n.applied, static_cast<std::int64_t>(seen.size()) / 2);
    expected += static_cast<std::int64_t>(seen.size());
  }
  EXPECT_GT(expected, 100);
}

TEST(TrackHeld, ATrackStartsAtItsTriangulation) {
  const EnvConfig c = EasyFull();
  World w(c);
  std::vector<float> rewards(c.num_agents);
  const std::vector<float> actions = Still(c);
  w.Reset(5, {});
  for (int k = 0; k < 100; ++k) {
    w.Step(actions.data(), rewards.data());
    if (!w.track().estimate.valid) {
      EXPECT_EQ(w.track().counts.initialised, 0);
      continue;
    }
    // Zero initial velocity: the prediction to the step's time leaves the position where the
    // rays met, and the position covariance holds at least the triangulation's.
    ASSERT_TRUE(w.estimator_score().estimate.valid);
    const estimator::TrackEstimate& t = w.track().estimate;
    EXPECT_EQ(t.p_W, w.estimator_score().estimate.p_WT);
    EXPECT_EQ(t.v_W, Eigen::Vector3d::Zero());
    const double track_var = t.cov.topLeftCorner<3, 3>().trace();
    EXPECT_GE(track_var, w.estimator_score().estimate.cov.trace());
    EXPECT_EQ(t.applied, 0);
    return;
  }
  FAIL() << "no track in 100 steps of the easy world";
}

TEST(TrackHeld, SaveAndLoadContinueTheTrackBitForBit) {
  const EnvConfig c = EasyFull();
  World a(c), b(c);
  std::vector<float> rewards(c.num_agents);
  const std::vector<float> actions = Still(c);
  a.Reset(6, {});
  for (int k = 0; k < 60; ++k) a.Step(actions.data(), rewards.data());
  std::string snapshot;
  StateWriter out(&snapshot);
  a.Save(out);
  StateReader in(snapshot);
  ASSERT_TRUE(b.Load(in));
  for (int k = 0; k < 60; ++k) {
    a.Step(actions.data(), rewards.data());
    b.Step(actions.data(), rewards.data());
  }
  ASSERT_TRUE(a.track().estimate.valid);
  EXPECT_EQ(a.track().estimate.p_W, b.track().estimate.p_W);
  EXPECT_EQ(a.track().estimate.cov, b.track().estimate.cov);
  EXPECT_EQ(a.track().counts.applied, b.track().counts.applied);
}

TEST(TrackForView, PredictsByTheConstantVelocityModelByHand) {
  EnvConfig c = EasyFull();
  c.estimator.tracker.accel_psd = 2.0;
  estimator::TrackEstimate t;
  t.valid = true;
  t.p_W = {10, 20, 30};
  t.v_W = {1, -2, 0.5};
  t.cov = estimator::Matrix6d::Zero();
  t.cov.diagonal() << 4, 4, 1, 0.25, 0.25, 0.01;
  t.newest_age_s = 0.1234567891234;  // whole nanoseconds on the wire
  const int from = 40, to = 43;
  const double dt = to * c.dt_s - from * c.dt_s;
  const agents::TrackView v = TrackForView(c, t, from, to);
  ASSERT_TRUE(v.valid);
  EXPECT_NEAR((v.p_W - (t.p_W + dt * t.v_W)).norm(), 0.0, 1e-12);
  EXPECT_EQ(v.v_W, t.v_W);
  // tr(P_pp + dt^2 P_vv) + 3 q dt^3 / 3 with the diagonal P above.
  const double trace = (4 + 4 + 1) + dt * dt * (0.25 + 0.25 + 0.01) + 2.0 * dt * dt * dt;
  EXPECT_NEAR(v.sigma_m, std::sqrt(trace), 1e-12);
  EXPECT_NEAR(v.age_s, 0.123456789 + dt, 1e-15);
  // Nothing to observe from an invalid track or one not older than the view.
  EXPECT_FALSE(TrackForView(c, t, to, to).valid);
  t.valid = false;
  EXPECT_FALSE(TrackForView(c, t, from, to).valid);
}

TEST(TrackForView, TheWorldsAgentsObserveTheTrackOfTheStepBefore) {
  EnvConfig c = EasyFull();
  c.observation.use_track = true;
  World w(c);
  std::vector<float> rewards(c.num_agents);
  const std::vector<float> actions = Still(c);
  w.Reset(8, {});
  for (int i = 0; i < c.num_agents; ++i) EXPECT_FALSE(w.view(i).track.valid);
  int observed = 0;
  for (int k = 1; k <= 80; ++k) {
    const estimator::TrackEstimate before = w.track().estimate;
    w.Step(actions.data(), rewards.data());
    const agents::TrackView want = TrackForView(c, before, k - 1, k);
    for (int i = 0; i < c.num_agents; ++i) {
      const agents::TrackView& got = w.view(i).track;
      ASSERT_EQ(got.valid, want.valid) << "step " << k;
      EXPECT_EQ(got.p_W, want.p_W);
      EXPECT_EQ(got.sigma_m, want.sigma_m);
      EXPECT_EQ(got.age_s, want.age_s);
      observed += got.valid;
    }
  }
  EXPECT_GT(observed, 100);  // the easy world's cameras see the target: a track soon exists
  // Off by default: the view carries no track.
  World off(EasyFull());
  off.Reset(8, {});
  for (int k = 0; k < 20; ++k) off.Step(actions.data(), rewards.data());
  EXPECT_FALSE(off.view(0).track.valid);
}

TEST(ScoreTrack, NeesIsTheMahalanobisDistanceByHand) {
  estimator::TrackEstimate t;
  t.valid = true;
  t.p_W = {1.0, 2.0, 3.0};
  t.cov.topLeftCorner<3, 3>() = Eigen::Vector3d(4.0, 1.0, 0.25).asDiagonal();
  const TrackScore s = ScoreTrack(t, Eigen::Vector3d(0.0, 0.0, 3.5));
  // e = (1, 2, -0.5): 1/4 + 4/1 + 0.25/0.25 = 5.25.
  EXPECT_NEAR(s.nees, 5.25, 1e-12);
  EXPECT_NEAR(s.error_m, std::sqrt(1 + 4 + 0.25), 1e-12);
  t.valid = false;
  EXPECT_FALSE(ScoreTrack(t, Eigen::Vector3d::Zero()).valid);
}

TEST(TrackerSigmas, CorrelatedPoseErrorsCountOncePerRecordTheyRepeatIn) {
  EnvConfig c = WorldPreset("paper");
  c.channel.inter_agent.interval.model = channel::IntervalKind::kUniform;
  c.channel.inter_agent.interval.min_s = 0.05;
  c.channel.inter_agent.interval.max_s = 0.15;  // records every 0.1 s on average
  c.estimator.tracker.bias_memory_s = 0.5;
  c.pose_noise_correlation = {60.0, 0.2, 0.0};
  const estimator::NoiseSigmas s = TrackerSigmas(c);
  EXPECT_DOUBLE_EQ(MeanRecordIntervalS(c), 0.1);
  // position: min(60, 0.5) / 0.1 = 5 records; attitude: 0.2 / 0.1 = 2; gimbal: white.
  EXPECT_NEAR(s.position, c.estimator.sigma.position * std::sqrt(5.0), 1e-12);
  EXPECT_NEAR(s.attitude, c.estimator.sigma.attitude * std::sqrt(2.0), 1e-12);
  EXPECT_EQ(s.gimbal, c.estimator.sigma.gimbal);
  EXPECT_EQ(s.pixel, c.estimator.sigma.pixel);
  c.estimator.tracker.bias_memory_s = 0.0;  // every record's error independent
  EXPECT_EQ(TrackerSigmas(c), c.estimator.sigma);
  c.channel.inter_agent.interval.min_interval_s = 0.0;
  c.channel.inter_agent.interval.min_s = c.channel.inter_agent.interval.max_s = 0.001;
  EXPECT_DOUBLE_EQ(MeanRecordIntervalS(c), c.dt_s) << "never more than one record per step";
}

// Staleness (estimator.max_record_age_s) on the records a world step left the estimator: the
// same records with one AoI raised past the bound.
TEST(ScoreHeld, ARecordOlderThanTheBoundMakesTheEstimateStale) {
  EnvConfig c = EasyFull();
  World w(c);
  std::vector<float> rewards(c.num_agents);
  const std::vector<float> actions = Still(c);
  w.Reset(7, {});
  std::array<agents::HeldRecord, agents::kMaxAgents> held{};
  for (int k = 0; k < 100; ++k) {
    w.Step(actions.data(), rewards.data());
    if (w.estimator_score().estimate.valid) break;
  }
  ASSERT_TRUE(w.estimator_score().estimate.valid);
  double oldest = 0.0;
  for (int i = 0; i < c.num_agents; ++i) {
    held[i] = w.estimator_held(i);
    if (held[i].has_data && held[i].record.det_valid > 0.5) oldest = std::max(oldest, held[i].aoi_s);
  }
  const EstimatorScore fresh = ScoreHeld(c, held.data());
  EXPECT_EQ(fresh.max_aoi_s, oldest);
  EXPECT_LT(oldest, StaleBoundS(c));
  EXPECT_TRUE(fresh.Usable());

  held[1].aoi_s = StaleBoundS(c) + 0.01;
  const EstimatorScore old = ScoreHeld(c, held.data());
  EXPECT_TRUE(old.estimate.valid) << "the geometry does not look at ages";
  EXPECT_TRUE(old.stale);
  StepMetrics m;
  ScoreStep(old, w.target().p_W, m);
  EXPECT_FALSE(m.tri_valid);
  EXPECT_TRUE(m.stale);
  EXPECT_EQ(m.error_m, 0.0);

  c.estimator.max_record_age_s = 0.0;  // the bound off: the paper's rule
  EXPECT_FALSE(ScoreHeld(c, held.data()).stale);
}

// In a team of three one stale record is left out and the two fresh ones triangulate as they
// would alone (estimator::Triangulate of their observations); two stale leave one ray: stale.
TEST(ScoreHeld, InALargerTeamAStaleRecordIsLeftOutNotTheStep) {
  EnvConfig c = EasyFull();
  c.num_agents = 3;
  World w(c);
  std::vector<float> rewards(c.num_agents);
  const std::vector<float> actions = Still(c);
  w.Reset(11, {});
  std::array<agents::HeldRecord, agents::kMaxAgents> held{};
  const auto all_detect = [&] {
    for (int i = 0; i < 3; ++i)
      if (!w.estimator_held(i).has_data || w.estimator_held(i).record.det_valid < 0.5) return false;
    return true;
  };
  for (int k = 0; k < 200 && !(w.estimator_score().Usable() && all_detect()); ++k)
    w.Step(actions.data(), rewards.data());
  ASSERT_TRUE(w.estimator_score().Usable() && all_detect());
  for (int i = 0; i < 3; ++i) held[i] = w.estimator_held(i);
  const EstimatorScore all = ScoreHeld(c, held.data());
  EXPECT_EQ(all.stale_dropped, 0);

  held[0].aoi_s = StaleBoundS(c) + 0.01;
  const EstimatorScore one = ScoreHeld(c, held.data());
  std::array<estimator::CameraObservation, 2> fresh = {
      agents::CameraObservationFromRecord(held[1].record, c.agent.camera),
      agents::CameraObservationFromRecord(held[2].record, c.agent.camera)};
  const estimator::TriangulationResult alone =
      estimator::Triangulate(fresh, c.estimator, estimator::CovarianceModel::kMultiSource);
  ASSERT_TRUE(alone.valid);
  EXPECT_TRUE(one.Usable());
  EXPECT_FALSE(one.stale);
  EXPECT_EQ(one.stale_dropped, 1);
  EXPECT_EQ(one.detections, 3);
  EXPECT_EQ(one.max_aoi_s, held[0].aoi_s);
  EXPECT_EQ(one.estimate.p_WT, alone.p_WT);
  EXPECT_NE(one.estimate.p_WT, all.estimate.p_WT);

  held[1].aoi_s = StaleBoundS(c) + 0.02;
  const EstimatorScore two = ScoreHeld(c, held.data());
  EXPECT_TRUE(two.stale);
  EXPECT_FALSE(two.Usable());
  EXPECT_EQ(two.estimate.p_WT, all.estimate.p_WT) << "the estimate of all records, not standing";
}

TEST(StaleBound, FromTheLinkOrAsGiven) {
  EnvConfig c = WorldPreset("paper");
  ASSERT_EQ(c.estimator.max_record_age_s, -1.0);
  // Default link: lognormal latency of mean 0.1 s, intervals U[0.033, 0.1] s (mean 0.0665):
  // 3 (0.1 + 0.0665) = 0.4995, raised to the 0.5 s floor.
  EXPECT_DOUBLE_EQ(StaleBoundS(c), 0.5);
  c.channel.inter_agent.latency.model = channel::LatencyKind::kFixed;
  c.channel.inter_agent.latency.value_s = 0.5;
  EXPECT_NEAR(StaleBoundS(c), 3.0 * (0.5 + 0.0665), 1e-12);
  c.estimator.max_record_age_s = 0.2;
  EXPECT_EQ(StaleBoundS(c), 0.2);
  c.estimator.max_record_age_s = 0.0;
  EXPECT_TRUE(std::isinf(StaleBoundS(c)));
}

}  // namespace
}  // namespace datri::world
