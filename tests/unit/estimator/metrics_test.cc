// Table I metrics on hand-computed episodes, and the 5th-95th percentile clipping on a
// hand-made list.
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>
#include <vector>

#include "estimator/core/metrics.h"
#include "estimator/core/metrics_json.h"

namespace datri::estimator {
namespace {

TEST(EstimatorMetricsTest, HandComputedEpisode) {
  EpisodeAccumulator acc;
  const bool valid[8] = {false, false, true, true, false, true, true, false};
  const bool visible[8] = {false, true, true, true, true, true, true, false};
  const double err[8] = {99, 99, 1, 2, 99, 3, 4, 99};  // 99: ignored (invalid step)
  const int coll[8] = {0, 0, 1, 0, 0, 0, 2, 0};
  for (int k = 0; k < 8; ++k) acc.Add(valid[k], visible[k], err[k], coll[k]);
  const EpisodeMetrics m = acc.EndEpisode();
  EXPECT_EQ(m.steps, 8);
  EXPECT_TRUE(m.has_rmse);
  EXPECT_DOUBLE_EQ(m.rmse_m, std::sqrt((1.0 + 4.0 + 9.0 + 16.0) / 4.0));
  EXPECT_DOUBLE_EQ(m.tri_valid_pct, 50.0);
  EXPECT_DOUBLE_EQ(m.visibility_pct, 75.0);
  EXPECT_TRUE(m.converged);
  EXPECT_EQ(m.convergence_steps, 2);
  EXPECT_EQ(m.track_loss, 2);  // steps 3->4 and 6->7
  EXPECT_EQ(m.collision_events, 3);
  EXPECT_DOUBLE_EQ(m.collisions_pct, 37.5);
  // The accumulator starts over.
  EXPECT_EQ(acc.steps(), 0);
  acc.Add(true, true, 2.0, 0);
  const EpisodeMetrics m2 = acc.EndEpisode();
  EXPECT_EQ(m2.steps, 1);
  EXPECT_EQ(m2.convergence_steps, 0);
  EXPECT_DOUBLE_EQ(m2.rmse_m, 2.0);
  EXPECT_EQ(m2.track_loss, 0);  // ending valid is no loss
  EXPECT_DOUBLE_EQ(m2.collisions_pct, 0.0);
}

TEST(EstimatorMetricsTest, HandComputedTrackerEpisode) {
  EpisodeAccumulator acc;
  const bool tri[6] = {false, true, true, false, true, false};
  const bool track[6] = {false, true, true, true, true, false};
  const double err[6] = {99, 1, 2, 3, 4, 99};      // 99: no track
  const double nees[6] = {99, 1, 9, 2, 10, 99};   // bound 7.8: steps 1 and 3 inside
  for (int k = 0; k < 6; ++k) {
    acc.Add(tri[k], tri[k], 0.5, 0);
    acc.AddTrack(track[k], tri[k], err[k], nees[k], 7.8);
  }
  const EpisodeMetrics m = acc.EndEpisode();
  EXPECT_EQ(m.track_steps, 4);
  EXPECT_DOUBLE_EQ(m.track_valid_pct, 100.0 * 4 / 6);
  EXPECT_TRUE(m.has_track_rmse);
  EXPECT_DOUBLE_EQ(m.track_rmse_m, std::sqrt((1.0 + 4.0 + 9.0 + 16.0) / 4.0));
  EXPECT_TRUE(m.has_track_rmse_tri);
  EXPECT_DOUBLE_EQ(m.track_rmse_tri_m, std::sqrt((1.0 + 4.0 + 16.0) / 3.0));
  EXPECT_DOUBLE_EQ(m.track_nees_mean, (1.0 + 9.0 + 2.0 + 10.0) / 4.0);
  EXPECT_DOUBLE_EQ(m.track_nees_in95_pct, 50.0);
  EXPECT_DOUBLE_EQ(m.rmse_m, 0.5);  // the paper's metrics are untouched
  acc.Add(true, true, 1.0, 0);
  EXPECT_FALSE(acc.EndEpisode().has_track_rmse) << "the accumulator starts over";
}

TEST(EstimatorMetricsTest, AgeHistogramPercentilesByHand) {
  AgeHistogram h;
  EXPECT_EQ(h.PercentileMs(50), 0.0);
  for (int ms = 1; ms <= 100; ++ms) h.Add((ms - 0.5) * 1e-3);  // one age in each 1 ms bin
  h.Add(std::nan(""));                                           // ignored
  EXPECT_EQ(h.count(), 100);
  EXPECT_DOUBLE_EQ(h.PercentileMs(50), 50.0);
  EXPECT_DOUBLE_EQ(h.PercentileMs(95), 95.0);
  EXPECT_DOUBLE_EQ(h.PercentileMs(100), 99.5);  // capped at the exact maximum
  h.Add(3600.0);                                 // an hour-long outage: in the last bin
  EXPECT_DOUBLE_EQ(h.max_ms(), 3.6e6);
  EXPECT_DOUBLE_EQ(h.PercentileMs(100), AgeHistogram::kMaxMs + 1.0);
}

TEST(EstimatorMetricsTest, NeverValidEpisodeIsCensored) {
  EpisodeAccumulator acc;
  for (int k = 0; k < 5; ++k) acc.Add(false, k % 2 == 0, 0.0, 0);
  const EpisodeMetrics m = acc.EndEpisode();
  EXPECT_FALSE(m.has_rmse);
  EXPECT_FALSE(m.converged);
  EXPECT_EQ(m.convergence_steps, 5);
  EXPECT_DOUBLE_EQ(m.tri_valid_pct, 0.0);
  EXPECT_DOUBLE_EQ(m.visibility_pct, 60.0);
  EXPECT_EQ(m.track_loss, 0);
}

TEST(EstimatorMetricsTest, PercentileClipping) {
  // 1 .. 19 and an outlier 100 (n = 20). numpy-style percentiles: p5 at position 0.95 ->
  // 1.95, p95 at 18.05 -> 19 + 0.05 * 81 = 23.05. Winsorised: 1 -> 1.95 and 100 -> 23.05, the
  // 18 values 2 .. 19 inside; mean (189 + 1.95 + 23.05) / 20 = 10.7, population std 5.976224
  // (computed by hand from the 20 clipped values).
  std::vector<double> v;
  for (int i = 1; i <= 19; ++i) v.push_back(i);
  v.push_back(100);
  std::vector<double> sorted = v;
  EXPECT_NEAR(Percentile(sorted, 5), 1.95, 1e-12);
  EXPECT_NEAR(Percentile(sorted, 95), 23.05, 1e-12);
  EXPECT_DOUBLE_EQ(Percentile(sorted, 0), 1);
  EXPECT_DOUBLE_EQ(Percentile(sorted, 100), 100);
  // Order of the input does not matter.
  std::swap(v[0], v[19]);
  const MetricSummary s = ClippedSummary(v);
  EXPECT_EQ(s.n_total, 20);
  EXPECT_EQ(s.n_kept, 18);
  EXPECT_NEAR(s.p_lo, 1.95, 1e-12);
  EXPECT_NEAR(s.p_hi, 23.05, 1e-12);
  EXPECT_NEAR(s.mean, 10.7, 1e-12);
  EXPECT_NEAR(s.std, 5.97622372405853, 1e-9);
  // Degenerate lists.
  EXPECT_EQ(ClippedSummary({}).n_kept, 0);
  const MetricSummary one = ClippedSummary({4.0});
  EXPECT_DOUBLE_EQ(one.mean, 4.0);
  EXPECT_DOUBLE_EQ(one.std, 0.0);
  const MetricSummary same = ClippedSummary({3.0, 3.0, 3.0});
  EXPECT_EQ(same.n_kept, 3);
}

TEST(EstimatorMetricsTest, AggregatorSkipsEpisodesWithoutRmse) {
  MetricsAggregator agg;
  EpisodeAccumulator acc;
  acc.Add(true, true, 3.0, 0);
  acc.Add(true, true, 4.0, 1);
  agg.Add(acc.EndEpisode());  // rmse sqrt(12.5), valid 100, coll 50, conv 0
  acc.Add(false, false, 0.0, 0);
  acc.Add(false, true, 0.0, 0);
  agg.Add(acc.EndEpisode());  // no rmse, valid 0, vis 50, conv 2 (censored)
  const AggregateMetrics a = agg.Summarize();
  EXPECT_EQ(a.episodes, 2);
  EXPECT_EQ(a.rmse_m.n_total, 1);
  EXPECT_DOUBLE_EQ(a.rmse_m.mean, std::sqrt(12.5));
  EXPECT_EQ(a.tri_valid_pct.n_total, 2);
  // With two values (0 and 100), p5 = 5 and p95 = 95 lie strictly inside: both are clipped to
  // them (mean 50, std 45) and none counts as inside; with [0, 100] nothing is clipped.
  const AggregateMetrics all = agg.Summarize(0, 100);
  EXPECT_DOUBLE_EQ(all.tri_valid_pct.mean, 50.0);
  EXPECT_DOUBLE_EQ(all.tri_valid_pct.std, 50.0);
  EXPECT_DOUBLE_EQ(all.visibility_pct.mean, 75.0);
  EXPECT_DOUBLE_EQ(all.convergence_steps.mean, 1.0);
  EXPECT_DOUBLE_EQ(all.collisions_pct.mean, 25.0);
  EXPECT_EQ(a.tri_valid_pct.n_kept, 0);
  EXPECT_DOUBLE_EQ(a.tri_valid_pct.mean, 50.0);
  EXPECT_DOUBLE_EQ(a.tri_valid_pct.std, 45.0);
}

TEST(EstimatorMetricsTest, TimestepProfile) {
  TimestepProfile prof(3);
  // Episode A: valid at 0 (err 1, sqrt_tr 0.5), visible-only at 1, invalid at 2.
  prof.Add(0, true, true, 1.0, 0.5);
  prof.Add(1, false, true, 0.0, 0.0);
  prof.Add(2, false, false, 0.0, 0.0);
  // Episode B: valid at 0 (err 3, sqrt_tr 1.5), valid at 1 (err 2), ends after step 1.
  prof.Add(0, true, true, 3.0, 1.5);
  prof.Add(1, true, true, 2.0, 1.0);
  prof.Add(7, true, true, 2.0, 1.0);  // beyond the profile: ignored
  EXPECT_DOUBLE_EQ(prof.RmseAt(0), std::sqrt(5.0));
  EXPECT_DOUBLE_EQ(prof.SqrtTraceAt(0), 1.0);
  EXPECT_DOUBLE_EQ(prof.RmseAt(1), 2.0);
  EXPECT_DOUBLE_EQ(prof.VisibilityPctAt(1), 100.0);
  EXPECT_DOUBLE_EQ(prof.VisibilityPctAt(2), 0.0);
  EXPECT_EQ(prof.EpisodesAt(2), 1);
  EXPECT_DOUBLE_EQ(prof.RmseAt(2), 0.0);
}

// The one summary schema (metrics_json.h): a list 1..19, 100 has the bounds and counts worked
// out by hand above (p5 = 1.95, p95 = 23.05, 18 of 20 inside), under the keys p5, p95, n, n_kept.
TEST(EstimatorMetricsTest, SummaryJsonNamesTheStatisticsOnce) {
  std::vector<double> v;
  for (int i = 1; i <= 19; ++i) v.push_back(i);
  v.push_back(100);
  const nlohmann::json j = SummaryJson(ClippedSummary(v, kSummaryLoPct, kSummaryHiPct));
  std::set<std::string> keys;
  for (const auto& [k, value] : j.items()) keys.insert(k);
  EXPECT_EQ(keys, (std::set<std::string>{"mean", "std", "n", "n_kept", "p5", "p95"}));
  EXPECT_EQ(j["n"], 20);
  EXPECT_EQ(j["n_kept"], 18);
  EXPECT_NEAR(j["p5"].get<double>(), 1.95, 1e-12);
  EXPECT_NEAR(j["p95"].get<double>(), 23.05, 1e-12);
  EXPECT_NEAR(j["mean"].get<double>(), 10.7, 1e-12);

  MetricsAggregator agg;
  EpisodeAccumulator acc;
  acc.Add(true, true, 3.0, 0);
  agg.Add(acc.EndEpisode());
  const nlohmann::json a = AggregateJson(agg.Summarize());
  std::set<std::string> metrics;
  for (const auto& [k, value] : a.items()) metrics.insert(k);
  EXPECT_EQ(metrics, (std::set<std::string>{"episodes", "rmse_m", "tri_valid_pct", "visibility_pct",
                                            "convergence_steps", "collisions_pct", "track_loss",
                                            "stale_pct", "track_valid_pct", "track_rmse_m", "track_rmse_tri_m",
                                            "track_nees_mean", "track_nees_in95_pct"}));
  EXPECT_EQ(a["episodes"], 1);
  EXPECT_DOUBLE_EQ(a["rmse_m"]["mean"].get<double>(), 3.0);
  EXPECT_EQ(a["rmse_m"]["n"], 1);
}


// A restarted estimator reads its finished episodes back from metrics.json: every field must
// survive the round trip exactly, and a damaged entry must be named, not read as zero.
TEST(EstimatorMetricsTest, EpisodeJsonRoundTripsEveryField) {
  EpisodeAccumulator acc;
  acc.Add(true, true, 1.25, 0);
  acc.AddTrack(true, true, 0.5, 2.0, 7.81);
  acc.Add(false, true, 0.0, 2);
  acc.AddStale();
  acc.AddTrack(true, false, 0.75, 9.0, 7.81);
  acc.Add(true, false, 3.0, 0);
  acc.AddTrack(false, true, 0.0, 0.0, 7.81);
  const EpisodeMetrics m = acc.EndEpisode();
  ASSERT_TRUE(m.has_rmse && m.has_track_rmse && m.stale_steps == 1 && m.collision_events == 2);
  // Through text, as the file is: doubles print with enough digits to read back the same.
  const nlohmann::json j = nlohmann::json::parse(EpisodeJson(m).dump());
  EXPECT_EQ(EpisodeFromJson(j), m);
  EXPECT_EQ(j.size(), 22u) << "a field of EpisodeMetrics is not in the file";

  nlohmann::json missing = j;
  missing.erase("stale_steps");
  try {
    EpisodeFromJson(missing);
    FAIL() << "a missing key was read";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("stale_steps"), std::string::npos) << e.what();
  }
  nlohmann::json mistyped = j;
  mistyped["has_rmse"] = 1;
  EXPECT_THROW(EpisodeFromJson(mistyped), std::runtime_error);
}

}  // namespace
}  // namespace datri::estimator
