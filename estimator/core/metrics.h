// The evaluation metrics of the paper's Table I, per episode and aggregated over episodes with
// 5th-95th percentile clipping.
//
// Per-episode definitions (an episode has `steps` steps, k = 0 .. steps-1):
//   rmse_m          sqrt(mean of error_m^2 over the steps with a valid triangulation); an
//                   episode without a valid step has no RMSE (has_rmse = false) and is left out
//                   of the RMSE aggregate.
//   tri_valid_pct   100 * (valid steps) / steps.
//   visibility_pct  100 * (steps with >= 2 valid detections) / steps.
//   convergence_steps  number of steps before the first valid triangulation (0 when the first
//                   step is valid). An episode that never becomes valid is censored at its
//                   length (convergence_steps = steps) and flagged converged = false; it is
//                   kept in the aggregate, so failing to converge counts as slow convergence.
//   collisions_pct  100 * (sum of collision events) / steps.
//   track_loss      number of valid -> invalid transitions between consecutive steps.
//   stale_pct       100 * (steps whose triangulation was valid but used a record older than
//                   estimator.max_record_age_s, so counted as not valid) / steps (AddStale).
// The target tracker's (tracker.h; not part of the paper's table), over the steps it was given
// (AddTrack):
//   track_valid_pct  100 * (steps with an active track) / steps.
//   track_rmse_m     sqrt(mean squared track error over the steps with a track); has_track_rmse.
//   track_rmse_tri_m the same over the steps whose triangulation is also valid (the steps both
//                    estimates answer); has_track_rmse_tri.
//   track_nees_mean  mean NEES of the track's position, e^T P_pos^-1 e (3 dof: 3 when the
//                    covariance is consistent), over the steps with a track.
//   track_nees_in95_pct  100 * (those steps with NEES <= the chi-square 3-dof 95 % quantile)
//                    / (steps with a track).
//
// Aggregation (per metric, independently): with p5 and p95 the 5th and 95th percentiles of the
// episode values (linear interpolation between order statistics, as numpy's default), values
// outside [p5, p95] are clipped to the nearer bound (winsorised: every episode still counts, and
// a run of a few episodes never empties the summary), then summarised by mean and population
// standard deviation (divisor n); n_total and n_kept (values that needed no clipping) are
// reported.
#pragma once

#include <cstdint>
#include <vector>

namespace datri::estimator {

struct EpisodeMetrics {
  int steps = 0;
  int valid_steps = 0;
  int visible_steps = 0;
  bool has_rmse = false;
  double rmse_m = 0.0;
  double tri_valid_pct = 0.0;
  double visibility_pct = 0.0;
  bool converged = false;
  int convergence_steps = 0;
  std::int64_t collision_events = 0;
  double collisions_pct = 0.0;
  int track_loss = 0;
  int stale_steps = 0;
  double stale_pct = 0.0;
  int track_steps = 0;
  double track_valid_pct = 0.0;
  bool has_track_rmse = false;
  double track_rmse_m = 0.0;
  bool has_track_rmse_tri = false;
  double track_rmse_tri_m = 0.0;
  double track_nees_mean = 0.0;
  double track_nees_in95_pct = 0.0;

  bool operator==(const EpisodeMetrics&) const = default;
};

// Accumulates one episode at a time; Add is allocation-free.
class EpisodeAccumulator {
 public:
  // valid_tri: the triangulation of this step is valid; visible: >= 2 valid detections;
  // error_m: |p_WT estimate - truth| (read only when valid_tri); collision_count: collision
  // events in this step (>= 0).
  void Add(bool valid_tri, bool visible, double error_m, int collision_count);
  // The tracker at the same step (call after Add): valid_track: a track exists; error_m and
  // nees read only when valid_track; valid_tri as given to Add.
  // This step's triangulation was valid but stale (call beside Add, which got valid_tri false).
  void AddStale() { ++stale_steps_; }
  void AddTrack(bool valid_track, bool valid_tri, double error_m, double nees, double nees_bound);
  // Metrics of the steps added since the last EndEpisode (or construction); then resets.
  EpisodeMetrics EndEpisode();
  int steps() const { return steps_; }

 private:
  int steps_ = 0;
  int valid_steps_ = 0;
  int visible_steps_ = 0;
  double sum_sq_error_ = 0.0;
  int first_valid_ = -1;
  std::int64_t collisions_ = 0;
  int track_loss_ = 0;
  bool prev_valid_ = false;
  int stale_steps_ = 0;
  int track_steps_ = 0;
  int track_tri_steps_ = 0;
  int track_in95_ = 0;
  double track_sum_sq_ = 0.0;
  double track_tri_sum_sq_ = 0.0;
  double track_sum_nees_ = 0.0;
};

struct MetricSummary {
  double mean = 0.0;
  double std = 0.0;
  int n_total = 0;  // values given
  int n_kept = 0;   // values already inside [p5, p95] (the others were clipped to the bounds)
  double p_lo = 0.0;
  double p_hi = 0.0;
};

// Percentile (0..100) by linear interpolation between order statistics; `sorted` ascending,
// non-empty.
double Percentile(const std::vector<double>& sorted, double pct);
// Clip to [Percentile(lo_pct), Percentile(hi_pct)], then mean and population std. An empty
// input gives an all-zero summary.
MetricSummary ClippedSummary(std::vector<double> values, double lo_pct = 5.0,
                             double hi_pct = 95.0);

struct AggregateMetrics {
  int episodes = 0;  // N
  MetricSummary rmse_m;  // over episodes with has_rmse
  MetricSummary tri_valid_pct;
  MetricSummary visibility_pct;
  MetricSummary convergence_steps;
  MetricSummary collisions_pct;
  MetricSummary track_loss;
  MetricSummary stale_pct;
  MetricSummary track_valid_pct;      // over every episode
  MetricSummary track_rmse_m;         // over episodes with has_track_rmse
  MetricSummary track_rmse_tri_m;     // over episodes with has_track_rmse_tri
  MetricSummary track_nees_mean;      // over episodes with has_track_rmse
  MetricSummary track_nees_in95_pct;  // over episodes with has_track_rmse
};

class MetricsAggregator {
 public:
  void Add(const EpisodeMetrics& m) { episodes_.push_back(m); }
  AggregateMetrics Summarize(double lo_pct = 5.0, double hi_pct = 95.0) const;
  const std::vector<EpisodeMetrics>& episodes() const { return episodes_; }

 private:
  std::vector<EpisodeMetrics> episodes_;
};

// Distribution of ages (AoI) in 1 ms bins up to kMaxMs; older ages fall in the last bin and
// the maximum is kept exactly. Allocates once; Add does not allocate.
class AgeHistogram {
 public:
  static constexpr int kMaxMs = 60'000;
  AgeHistogram() : bins_(kMaxMs + 1, 0) {}
  void Add(double age_s);
  std::int64_t count() const { return count_; }
  double max_ms() const { return max_ms_; }
  // The smallest bin's upper edge (ms) below which pct % of the ages lie; 0 when empty.
  double PercentileMs(double pct) const;

 private:
  std::vector<std::int64_t> bins_;
  std::int64_t count_ = 0;
  double max_ms_ = 0.0;
};

// Per-timestep averages across episodes (the paper's Fig. 3): at step k, RMSE over the
// episodes whose step k is valid (sqrt of the mean squared error), mean sqrt(trace(Sigma))
// over the same episodes, and visibility as the percentage of episodes visible at step k
// (episodes that ended before k do not count). Storage is allocated once, Add does not
// allocate; steps >= num_steps are ignored.
class TimestepProfile {
 public:
  explicit TimestepProfile(int num_steps);
  void Add(int step, bool valid_tri, bool visible, double error_m, double sqrt_trace_m);
  int num_steps() const { return static_cast<int>(count_.size()); }
  // Values at step k; 0 where no episode contributed.
  double RmseAt(int k) const;
  double SqrtTraceAt(int k) const;
  double VisibilityPctAt(int k) const;
  int EpisodesAt(int k) const { return count_[k]; }
  int ValidAt(int k) const { return valid_[k]; }

 private:
  std::vector<int> count_;
  std::vector<int> valid_;
  std::vector<int> visible_;
  std::vector<double> sum_sq_error_;
  std::vector<double> sum_sqrt_trace_;
};

}  // namespace datri::estimator
