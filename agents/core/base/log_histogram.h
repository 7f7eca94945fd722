// Percentiles of a long stream of positive values in fixed memory: bins of equal width in log
// space between `lo` and `hi`, each `rel` wide relative to its lower edge (1 % by default).
// A process that runs for days (datri-channel's per-link latencies) cannot keep every sample to
// sort it, nor sort a growing list twice a second.
//
//   LogHistogram h(1e-6, 1e3);   // seconds, 1 us .. 1000 s
//   h.Add(0.104);
//   h.Percentile(99);            // within `rel` of the sample's 99th percentile
//
// Percentile(p) is the geometric centre of the bin that holds the order statistic at rank
// floor(p / 100 * (n - 1)) (0-based), so it lies within a factor (1 + rel) of the exact
// percentile by linear interpolation (estimator::Percentile) for values inside [lo, hi]. Values
// below `lo` (zero and negative ones too) count in the first bin and report `lo`, values above
// `hi` in the last and report `hi`. mean() and max() are exact.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "agents/core/base/assert.h"

namespace datri {

class LogHistogram {
 public:
  LogHistogram(double lo, double hi, double rel = 0.01)
      : lo_(lo), hi_(hi), log_lo_(std::log(lo)), inv_log_step_(1.0 / std::log1p(rel)) {
    DATRI_ASSERT(lo > 0.0 && hi > lo && rel > 0.0, "LogHistogram needs 0 < lo < hi and rel > 0");
    bins_.assign(static_cast<std::size_t>(std::ceil((std::log(hi) - log_lo_) * inv_log_step_)) + 1,
                 0);
  }

  void Add(double x) {
    ++bins_[Bin(x)];
    ++count_;
    sum_ += x;
    max_ = std::max(max_, x);
  }

  std::uint64_t count() const { return count_; }
  double mean() const { return count_ ? sum_ / static_cast<double>(count_) : 0.0; }
  double max() const { return count_ ? max_ : 0.0; }

  // 0 when empty; see the top of the file.
  double Percentile(double pct) const {
    if (count_ == 0) return 0.0;
    const double pos = std::clamp(pct, 0.0, 100.0) / 100.0 * static_cast<double>(count_ - 1);
    const auto rank = static_cast<std::uint64_t>(std::floor(pos));
    std::uint64_t seen = 0;
    for (std::size_t b = 0; b < bins_.size(); ++b) {
      seen += bins_[b];
      if (seen > rank) return Centre(b);
    }
    return Centre(bins_.size() - 1);
  }

 private:
  std::size_t Bin(double x) const {
    if (!(x > lo_)) return 0;
    if (x >= hi_) return bins_.size() - 1;
    return std::min(bins_.size() - 1,
                    static_cast<std::size_t>((std::log(x) - log_lo_) * inv_log_step_));
  }
  double Centre(std::size_t b) const {
    if (b == 0) return lo_;
    if (b == bins_.size() - 1) return hi_;
    return std::exp(log_lo_ + (static_cast<double>(b) + 0.5) / inv_log_step_);
  }

  double lo_, hi_, log_lo_, inv_log_step_;
  std::vector<std::uint64_t> bins_;
  std::uint64_t count_ = 0;
  double sum_ = 0.0;
  double max_ = -std::numeric_limits<double>::infinity();
};

}  // namespace datri
