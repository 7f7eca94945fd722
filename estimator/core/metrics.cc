#include "estimator/core/metrics.h"

#include <algorithm>
#include <cmath>

#include "agents/core/base/assert.h"

namespace datri::estimator {

void EpisodeAccumulator::Add(bool valid_tri, bool visible, double error_m, int collision_count) {
  if (valid_tri) {
    ++valid_steps_;
    sum_sq_error_ += error_m * error_m;
    if (first_valid_ < 0) first_valid_ = steps_;
  } else if (prev_valid_) {
    ++track_loss_;
  }
  if (visible) ++visible_steps_;
  collisions_ += std::max(0, collision_count);
  prev_valid_ = valid_tri;
  ++steps_;
}

void EpisodeAccumulator::AddTrack(bool valid_track, bool valid_tri, double error_m, double nees,
                                  double nees_bound) {
  if (!valid_track) return;
  ++track_steps_;
  track_sum_sq_ += error_m * error_m;
  track_sum_nees_ += nees;
  if (nees <= nees_bound) ++track_in95_;
  if (valid_tri) {
    ++track_tri_steps_;
    track_tri_sum_sq_ += error_m * error_m;
  }
}

EpisodeMetrics EpisodeAccumulator::EndEpisode() {
  EpisodeMetrics m;
  m.steps = steps_;
  m.valid_steps = valid_steps_;
  m.visible_steps = visible_steps_;
  m.has_rmse = valid_steps_ > 0;
  m.rmse_m = m.has_rmse ? std::sqrt(sum_sq_error_ / valid_steps_) : 0.0;
  const double per_step = steps_ > 0 ? 100.0 / steps_ : 0.0;
  m.tri_valid_pct = valid_steps_ * per_step;
  m.visibility_pct = visible_steps_ * per_step;
  m.converged = first_valid_ >= 0;
  m.convergence_steps = m.converged ? first_valid_ : steps_;
  m.collision_events = collisions_;
  m.collisions_pct = static_cast<double>(collisions_) * per_step;
  m.track_loss = track_loss_;
  m.stale_steps = stale_steps_;
  m.stale_pct = stale_steps_ * per_step;
  m.track_steps = track_steps_;
  m.track_valid_pct = track_steps_ * per_step;
  m.has_track_rmse = track_steps_ > 0;
  if (m.has_track_rmse) {
    m.track_rmse_m = std::sqrt(track_sum_sq_ / track_steps_);
    m.track_nees_mean = track_sum_nees_ / track_steps_;
    m.track_nees_in95_pct = 100.0 * track_in95_ / track_steps_;
  }
  m.has_track_rmse_tri = track_tri_steps_ > 0;
  if (m.has_track_rmse_tri) m.track_rmse_tri_m = std::sqrt(track_tri_sum_sq_ / track_tri_steps_);
  *this = EpisodeAccumulator();
  return m;
}

double Percentile(const std::vector<double>& sorted, double pct) {
  DATRI_ASSERT(!sorted.empty(), "Percentile of an empty list");
  const double pos = std::clamp(pct, 0.0, 100.0) / 100.0 * static_cast<double>(sorted.size() - 1);
  const std::size_t lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, sorted.size() - 1);
  const double t = pos - static_cast<double>(lo);
  return sorted[lo] + t * (sorted[hi] - sorted[lo]);
}

MetricSummary ClippedSummary(std::vector<double> values, double lo_pct, double hi_pct) {
  MetricSummary s;
  s.n_total = static_cast<int>(values.size());
  if (values.empty()) return s;
  std::sort(values.begin(), values.end());
  s.p_lo = Percentile(values, lo_pct);
  s.p_hi = Percentile(values, hi_pct);
  // Winsorise: values outside [p_lo, p_hi] are clipped to the bound, so every episode counts and
  // a handful of episodes never empties the summary.
  double sum = 0.0;
  int inside = 0;
  for (double& v : values) {
    if (v >= s.p_lo && v <= s.p_hi) ++inside;
    v = std::clamp(v, s.p_lo, s.p_hi);
    sum += v;
  }
  s.n_kept = inside;
  s.mean = sum / static_cast<double>(values.size());
  double ss = 0.0;
  for (double v : values) ss += (v - s.mean) * (v - s.mean);
  s.std = std::sqrt(ss / static_cast<double>(values.size()));
  return s;
}

AggregateMetrics MetricsAggregator::Summarize(double lo_pct, double hi_pct) const {
  AggregateMetrics a;
  a.episodes = static_cast<int>(episodes_.size());
  std::vector<double> rmse, valid, vis, conv, coll, loss;
  std::vector<double> t_valid, t_rmse, t_rmse_tri, t_nees, t_in95, stale;
  for (const EpisodeMetrics& m : episodes_) {
    if (m.has_rmse) rmse.push_back(m.rmse_m);
    valid.push_back(m.tri_valid_pct);
    vis.push_back(m.visibility_pct);
    conv.push_back(m.convergence_steps);
    coll.push_back(m.collisions_pct);
    loss.push_back(m.track_loss);
    stale.push_back(m.stale_pct);
    t_valid.push_back(m.track_valid_pct);
    if (m.has_track_rmse) {
      t_rmse.push_back(m.track_rmse_m);
      t_nees.push_back(m.track_nees_mean);
      t_in95.push_back(m.track_nees_in95_pct);
    }
    if (m.has_track_rmse_tri) t_rmse_tri.push_back(m.track_rmse_tri_m);
  }
  a.rmse_m = ClippedSummary(std::move(rmse), lo_pct, hi_pct);
  a.tri_valid_pct = ClippedSummary(std::move(valid), lo_pct, hi_pct);
  a.visibility_pct = ClippedSummary(std::move(vis), lo_pct, hi_pct);
  a.convergence_steps = ClippedSummary(std::move(conv), lo_pct, hi_pct);
  a.collisions_pct = ClippedSummary(std::move(coll), lo_pct, hi_pct);
  a.track_loss = ClippedSummary(std::move(loss), lo_pct, hi_pct);
  a.stale_pct = ClippedSummary(std::move(stale), lo_pct, hi_pct);
  a.track_valid_pct = ClippedSummary(std::move(t_valid), lo_pct, hi_pct);
  a.track_rmse_m = ClippedSummary(std::move(t_rmse), lo_pct, hi_pct);
  a.track_rmse_tri_m = ClippedSummary(std::move(t_rmse_tri), lo_pct, hi_pct);
  a.track_nees_mean = ClippedSummary(std::move(t_nees), lo_pct, hi_pct);
  a.track_nees_in95_pct = ClippedSummary(std::move(t_in95), lo_pct, hi_pct);
  return a;
}

void AgeHistogram::Add(double age_s) {
  if (!std::isfinite(age_s)) return;
  const double ms = std::max(0.0, age_s * 1e3);
  const int bin = ms >= kMaxMs ? kMaxMs : static_cast<int>(ms);
  ++bins_[bin];
  ++count_;
  max_ms_ = std::max(max_ms_, ms);
}

double AgeHistogram::PercentileMs(double pct) const {
  if (count_ == 0) return 0.0;
  const double want = std::clamp(pct, 0.0, 100.0) / 100.0 * static_cast<double>(count_);
  std::int64_t seen = 0;
  for (int b = 0; b <= kMaxMs; ++b) {
    seen += bins_[b];
    if (seen > 0 && static_cast<double>(seen) >= want) return std::min<double>(b + 1, max_ms_);
  }
  return max_ms_;
}

TimestepProfile::TimestepProfile(int num_steps)
    : count_(num_steps, 0),
      valid_(num_steps, 0),
      visible_(num_steps, 0),
      sum_sq_error_(num_steps, 0.0),
      sum_sqrt_trace_(num_steps, 0.0) {
  DATRI_ASSERT(num_steps > 0, "TimestepProfile needs at least one step");
}

void TimestepProfile::Add(int step, bool valid_tri, bool visible, double error_m,
                          double sqrt_trace_m) {
  if (step < 0 || step >= num_steps()) return;
  ++count_[step];
  if (visible) ++visible_[step];
  if (valid_tri) {
    ++valid_[step];
    sum_sq_error_[step] += error_m * error_m;
    sum_sqrt_trace_[step] += sqrt_trace_m;
  }
}

double TimestepProfile::RmseAt(int k) const {
  return valid_[k] > 0 ? std::sqrt(sum_sq_error_[k] / valid_[k]) : 0.0;
}
double TimestepProfile::SqrtTraceAt(int k) const {
  return valid_[k] > 0 ? sum_sqrt_trace_[k] / valid_[k] : 0.0;
}
double TimestepProfile::VisibilityPctAt(int k) const {
  return count_[k] > 0 ? 100.0 * visible_[k] / count_[k] : 0.0;
}

}  // namespace datri::estimator
