#include "channel/core/models.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace datri::channel {

double NormalCdf(double z) { return 0.5 * std::erfc(-z / std::numbers::sqrt2); }

double NormalQuantile(double p) {
  if (!(p > 0.0)) return -std::numeric_limits<double>::infinity();
  if (!(p < 1.0)) return std::numeric_limits<double>::infinity();
  // Rational approximation of the quantile (relative error ~1e-9), in three regions.
  static constexpr double a[] = {-3.969683028665376e+01, 2.209460984245205e+02,
                                 -2.759285104469687e+02, 1.383577518672690e+02,
                                 -3.066479806614716e+01, 2.506628277459239e+00};
  static constexpr double b[] = {-5.447609879822406e+01, 1.615858368580409e+02,
                                 -1.556989798598866e+02, 6.680131188771972e+01,
                                 -1.328068155288572e+01};
  static constexpr double c[] = {-7.784894002430293e-03, -3.223964580411365e-01,
                                 -2.400758277161838e+00, -2.549732539343734e+00,
                                 4.374664141464968e+00,  2.938163982698783e+00};
  static constexpr double d[] = {7.784695709041462e-03, 3.224671290700398e-01,
                                 2.445134137142996e+00, 3.754408661907416e+00};
  constexpr double p_low = 0.02425;
  double x;
  if (p < p_low) {
    const double q = std::sqrt(-2.0 * std::log(p));
    x = (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1.0);
  } else if (p <= 1.0 - p_low) {
    const double q = p - 0.5;
    const double r = q * q;
    x = (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
        (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1.0);
  } else {
    const double q = std::sqrt(-2.0 * std::log1p(-p));
    x = -(((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1.0);
  }
  // One Halley step on Phi(x) - p = 0.
  const double e = NormalCdf(x) - p;
  const double u = e * std::sqrt(2.0 * std::numbers::pi) * std::exp(0.5 * x * x);
  return x - u / (1.0 + 0.5 * x * u);
}

namespace {

struct LognormalParams {
  double mu;
  double sigma;
};

LognormalParams Lognormal(const LatencyModel& m) {
  const double ratio = m.std_s / m.mean_s;
  const double sigma2 = std::log1p(ratio * ratio);
  return {std::log(m.mean_s) - 0.5 * sigma2, std::sqrt(sigma2)};
}

// Standard normal restricted to [a, b] by inverse-CDF sampling. The window is reflected into the
// left half so that the CDF values stay small numbers with full relative precision.
double SampleTruncatedStdNormal(double a, double b, Rng& rng) {
  double sign = 1.0;
  if (a > 0.0) {
    const double t = a;
    a = -b;
    b = -t;
    sign = -1.0;
  }
  const double pa = NormalCdf(a);
  const double pb = NormalCdf(b);
  const double z = NormalQuantile(pa + (pb - pa) * rng.Uniform());
  return sign * std::clamp(z, a, b);
}

}  // namespace

double SampleInterval(const IntervalModel& m, double delay_scale, Rng& rng) {
  double draw = 0.0;
  switch (m.model) {
    case IntervalKind::kFixed:
      draw = m.value_s;
      break;
    case IntervalKind::kUniform:
      draw = rng.Uniform(m.min_s, m.max_s);
      break;
    case IntervalKind::kExponential:
      draw = rng.Exponential(m.mean_s);
      break;
  }
  return delay_scale * std::max(m.min_interval_s, draw);
}

double SampleLatency(const LatencyModel& m, double delay_scale, Rng& rng) {
  double draw = 0.0;
  switch (m.model) {
    case LatencyKind::kFixed:
      draw = m.value_s;
      break;
    case LatencyKind::kUniform:
      draw = rng.Uniform(m.min_s, m.max_s);
      break;
    case LatencyKind::kTruncatedNormal: {
      const double a = (m.min_s - m.mean_s) / m.std_s;
      const double b = (m.max_s - m.mean_s) / m.std_s;
      draw = std::clamp(m.mean_s + m.std_s * SampleTruncatedStdNormal(a, b, rng), m.min_s,
                        m.max_s);
      break;
    }
    case LatencyKind::kLognormal: {
      const LognormalParams ln = Lognormal(m);
      draw = std::exp(ln.mu + ln.sigma * rng.Normal());
      break;
    }
    case LatencyKind::kShiftedExponential:
      draw = m.shift_s + rng.Exponential(m.mean_s);
      break;
  }
  return delay_scale * draw;
}

void LossProcess::Reset(const LossModel& m, Rng& rng) {
  bad_ = false;
  if (m.model == LossKind::kGilbertElliott) {
    const double total = m.p_good_to_bad + m.p_bad_to_good;
    const double pi_bad = total > 0.0 ? m.p_good_to_bad / total : 0.0;
    bad_ = rng.Bernoulli(pi_bad);
  }
}

bool LossProcess::Lose(const LossModel& m, double drop_scale, Rng& rng) {
  switch (m.model) {
    case LossKind::kBernoulli:
      return rng.Bernoulli(drop_scale * m.drop_prob);
    case LossKind::kGilbertElliott: {
      const bool lost = rng.Bernoulli(drop_scale * (bad_ ? m.loss_prob_bad : m.loss_prob_good));
      bad_ = bad_ ? !rng.Bernoulli(m.p_bad_to_good) : rng.Bernoulli(m.p_good_to_bad);
      return lost;
    }
  }
  return false;
}

double MeanLatency(const LatencyModel& m) {
  switch (m.model) {
    case LatencyKind::kFixed:
      return m.value_s;
    case LatencyKind::kUniform:
      return 0.5 * (m.min_s + m.max_s);
    case LatencyKind::kTruncatedNormal: {
      const double a = (m.min_s - m.mean_s) / m.std_s;
      const double b = (m.max_s - m.mean_s) / m.std_s;
      const double inv_sqrt_2pi = 1.0 / std::sqrt(2.0 * std::numbers::pi);
      const double phi_a = inv_sqrt_2pi * std::exp(-0.5 * a * a);
      const double phi_b = inv_sqrt_2pi * std::exp(-0.5 * b * b);
      // Window mass computed on the side with the smaller tail, for precision.
      const double mass = a > 0.0 ? NormalCdf(-a) - NormalCdf(-b) : NormalCdf(b) - NormalCdf(a);
      return m.mean_s + m.std_s * (phi_a - phi_b) / mass;
    }
    case LatencyKind::kLognormal:
      return m.mean_s;
    case LatencyKind::kShiftedExponential:
      return m.shift_s + m.mean_s;
  }
  return 0.0;
}

double LatencyCdf(const LatencyModel& m, double t) {
  switch (m.model) {
    case LatencyKind::kFixed:
      return t >= m.value_s ? 1.0 : 0.0;
    case LatencyKind::kUniform:
      if (t < m.min_s) return 0.0;
      if (t >= m.max_s) return 1.0;
      return (t - m.min_s) / (m.max_s - m.min_s);
    case LatencyKind::kTruncatedNormal: {
      if (t < m.min_s) return 0.0;
      if (t >= m.max_s) return 1.0;
      const double a = (m.min_s - m.mean_s) / m.std_s;
      const double b = (m.max_s - m.mean_s) / m.std_s;
      const double z = (t - m.mean_s) / m.std_s;
      if (a > 0.0) {  // upper-tail form for precision
        return (NormalCdf(-a) - NormalCdf(-z)) / (NormalCdf(-a) - NormalCdf(-b));
      }
      return (NormalCdf(z) - NormalCdf(a)) / (NormalCdf(b) - NormalCdf(a));
    }
    case LatencyKind::kLognormal: {
      if (t <= 0.0) return 0.0;
      const LognormalParams ln = Lognormal(m);
      return NormalCdf((std::log(t) - ln.mu) / ln.sigma);
    }
    case LatencyKind::kShiftedExponential:
      if (t <= m.shift_s) return 0.0;
      return -std::expm1(-(t - m.shift_s) / m.mean_s);
  }
  return 0.0;
}

}  // namespace datri::channel
