// LogHistogram against the exact percentiles of the whole sample (sorted, linearly
// interpolated: estimator::Percentile, what datri-channel reported before).
#include "agents/core/base/log_histogram.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "agents/core/base/rng.h"
#include "estimator/core/metrics.h"

namespace datri {
namespace {

TEST(LogHistogram, PercentilesWithinTheBinWidthOfTheExactOnes) {
  // Latencies as the channel sees them: lognormal around 100 ms, a heavy tail, a few zeros.
  Rng rng(17);
  LogHistogram h(1e-6, 1e3, 0.01);
  std::vector<double> all;
  double sum = 0.0;
  for (int i = 0; i < 20000; ++i) {
    const double x = i % 997 == 0 ? 0.0 : 0.1 * std::exp(0.4 * rng.Normal()) + (i % 50 == 0 ? 2.0 : 0.0);
    h.Add(x);
    all.push_back(x);
    sum += x;
  }
  std::sort(all.begin(), all.end());
  EXPECT_EQ(h.count(), all.size());
  EXPECT_DOUBLE_EQ(h.mean(), sum / static_cast<double>(all.size()));
  EXPECT_DOUBLE_EQ(h.max(), all.back());
  for (double p : {1.0, 10.0, 50.0, 90.0, 99.0, 99.9}) {
    const double exact = estimator::Percentile(all, p);
    EXPECT_NEAR(h.Percentile(p) / exact, 1.0, 0.01) << "p" << p << " exact " << exact;
  }
  // The zeros (0.1 % of the sample) report the lower bound.
  EXPECT_DOUBLE_EQ(h.Percentile(0.0), 1e-6);
}

TEST(LogHistogram, BoundsEmptyAndOneValue) {
  LogHistogram h(1.0, 100.0, 0.05);
  EXPECT_EQ(h.Percentile(50), 0.0);
  EXPECT_EQ(h.mean(), 0.0);
  h.Add(10.0);
  for (double p : {0.0, 50.0, 100.0}) EXPECT_NEAR(h.Percentile(p) / 10.0, 1.0, 0.05);
  h.Add(1e6);  // above hi: the last bin
  EXPECT_DOUBLE_EQ(h.Percentile(100), 100.0);
  EXPECT_DOUBLE_EQ(h.max(), 1e6);
}

}  // namespace
}  // namespace datri
