// The generator's distributions against their closed forms: the normal's CDF (erfc), its tail
// beyond the ziggurat's base layer, and a chi-square over fine bins that crosses every layer edge.
#include "agents/core/base/rng.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace datri {
namespace {

double NormalCdf(double x) { return 0.5 * std::erfc(-x / std::numbers::sqrt2); }

TEST(RngNormal, KolmogorovSmirnovAgainstTheNormalCdf) {
  Rng rng(5);
  const int n = 200000;
  std::vector<double> xs(n);
  for (double& x : xs) x = rng.Normal();
  std::sort(xs.begin(), xs.end());
  double d = 0.0;
  for (int i = 0; i < n; ++i) {
    const double cdf = NormalCdf(xs[i]);
    d = std::max({d, (i + 1.0) / n - cdf, cdf - static_cast<double>(i) / n});
  }
  // Critical value of the KS statistic at the 0.1 % level.
  EXPECT_LT(d, 1.95 / std::sqrt(static_cast<double>(n))) << "D " << d;
}

TEST(RngNormal, BinnedChiSquareAcrossEveryLayerEdge) {
  // 0.02-wide bins over [-4, 4]: each of the 256 layers' edges (x from 0 to 3.65) falls within a
  // few bins, so a wrong wedge or a gap between layers shows as a run of bad bins.
  Rng rng(11);
  const int n = 8000000;
  const double lo = -4.0;
  const double width = 0.02;
  const int bins = 400;
  std::vector<double> counts(bins + 2, 0.0);  // [0] below lo, [bins + 1] above hi
  for (int i = 0; i < n; ++i) {
    const double x = rng.Normal();
    const int b = x < lo ? 0 : std::min(bins + 1, 1 + static_cast<int>((x - lo) / width));
    counts[b] += 1.0;
  }
  double chi2 = 0.0;
  for (int b = 0; b < bins + 2; ++b) {
    const double a = b == 0 ? -INFINITY : lo + (b - 1) * width;
    const double c = b == bins + 1 ? INFINITY : lo + b * width;
    const double expected = n * (NormalCdf(c) - NormalCdf(a));
    chi2 += (counts[b] - expected) * (counts[b] - expected) / expected;
  }
  const double dof = bins + 1;
  // Five standard deviations of the chi-square above its mean.
  EXPECT_LT(chi2, dof + 5.0 * std::sqrt(2.0 * dof)) << "chi2 " << chi2 << " dof " << dof;
}

TEST(RngNormal, TailBeyondTheBaseLayerHasTheNormalsMassAndShape) {
  Rng rng(23);
  const int n = 8000000;
  const double r = 3.6541528853610088;
  int beyond_r = 0;
  int beyond_4 = 0;
  int beyond_4_5 = 0;
  int negative_tail = 0;
  for (int i = 0; i < n; ++i) {
    const double x = rng.Normal();
    const double a = std::abs(x);
    if (a > r) {
      ++beyond_r;
      if (x < 0) ++negative_tail;
    }
    if (a > 4.0) ++beyond_4;
    if (a > 4.5) ++beyond_4_5;
  }
  auto expect_binomial = [n](int count, double p, const char* what) {
    const double mean = n * p;
    EXPECT_NEAR(count, mean, 5.0 * std::sqrt(mean * (1.0 - p))) << what;
  };
  expect_binomial(beyond_r, std::erfc(r / std::numbers::sqrt2), "|x| > r");
  expect_binomial(beyond_4, std::erfc(4.0 / std::numbers::sqrt2), "|x| > 4");
  expect_binomial(beyond_4_5, std::erfc(4.5 / std::numbers::sqrt2), "|x| > 4.5");
  EXPECT_NEAR(negative_tail, 0.5 * beyond_r, 5.0 * std::sqrt(0.25 * beyond_r));
}

TEST(RngNormal, MomentsAndScaledForm) {
  Rng rng(31);
  const int n = 1000000;
  double s1 = 0.0, s2 = 0.0, s4 = 0.0;
  for (int i = 0; i < n; ++i) {
    const double x = rng.Normal();
    s1 += x;
    s2 += x * x;
    s4 += x * x * x * x;
  }
  // Standard errors: 1/sqrt(n) for the mean, sqrt(2/n) for the variance, sqrt(96/n) for E[x^4].
  EXPECT_NEAR(s1 / n, 0.0, 5.0 / std::sqrt(n));
  EXPECT_NEAR(s2 / n, 1.0, 5.0 * std::sqrt(2.0 / n));
  EXPECT_NEAR(s4 / n, 3.0, 5.0 * std::sqrt(96.0 / n));
  Rng a(7), b(7);
  for (int i = 0; i < 100; ++i) EXPECT_DOUBLE_EQ(a.Normal(2.0, 3.0), 2.0 + 3.0 * b.Normal());
}

TEST(RngNormal, ReproducibleFromTheSeedAndIndependentOfTheStream) {
  Rng a(99), b(99);
  for (int i = 0; i < 1000; ++i) ASSERT_EQ(a.Normal(), b.Normal());
  // Two derived streams are uncorrelated (|rho| within five standard errors of zero).
  Rng s0 = Rng::Derive(99, 0), s1 = Rng::Derive(99, 1);
  const int n = 200000;
  double sxy = 0.0;
  for (int i = 0; i < n; ++i) sxy += s0.Normal() * s1.Normal();
  EXPECT_NEAR(sxy / n, 0.0, 5.0 / std::sqrt(n));
}

}  // namespace
}  // namespace datri
