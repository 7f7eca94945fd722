#include "trainer/core/ppo_loss.h"

namespace datri::trainer {

torch::Tensor ActionLogProb(const torch::Tensor& a, const torch::Tensor& mean,
                            const torch::Tensor& log_std) {
  const torch::Tensor inv_std = torch::exp(-log_std);
  const torch::Tensor z = (a - mean) * inv_std;
  const torch::Tensor inside = -0.5 * z * z - log_std - 0.5 * kLog2Pi;
  // The tail masses only where an action sits at a bound (a tenth of the entries or fewer):
  // log_ndtr over every entry, twice, was most of the cost of the log-probability. At +1 the
  // mass is Phi((mean - 1) / std), at -1 Phi((-1 - mean) / std) = Phi((-mean - 1) / std): one
  // expression with the bound's sign, the same floating-point operations as the dense form.
  const torch::Tensor flat_a = a.reshape({-1});
  const torch::Tensor at = torch::nonzero((flat_a >= 1.0) | (flat_a <= -1.0)).squeeze(1);
  if (at.numel() == 0) return inside.sum(-1);
  const int64_t dims = a.size(-1);
  const torch::Tensor sign = flat_a.index_select(0, at).sign();
  const torch::Tensor m = mean.reshape({-1}).index_select(0, at);
  const torch::Tensor s = inv_std.index_select(0, at.remainder(dims));
  const torch::Tensor tail = torch::special::log_ndtr((sign * m - 1.0) * s);
  return inside.reshape({-1}).scatter(0, at, tail).view_as(inside).sum(-1);
}

torch::Tensor GaussianEntropy(const torch::Tensor& log_std) {
  return (0.5 + 0.5 * kLog2Pi + log_std).sum();
}

torch::Tensor MaskedMean(const torch::Tensor& x, const torch::Tensor& mask) {
  if (!mask.defined()) return x.mean();
  return (x * mask).sum() / mask.sum().clamp_min(1.0);
}

torch::Tensor NormalizeAdvantages(const torch::Tensor& adv, const torch::Tensor& mask) {
  if (!mask.defined()) return (adv - adv.mean()) / (adv.std() + 1e-8);
  const torch::Tensor n = mask.sum();
  const torch::Tensor mu = (adv * mask).sum() / n.clamp_min(1.0);
  const torch::Tensor var = ((adv - mu) * mask).pow(2).sum() / (n - 1.0).clamp_min(1.0);
  return (adv - mu) / (var.sqrt() + 1e-8) * mask;
}

SurrogateOut Surrogate(const torch::Tensor& logp_new, const torch::Tensor& logp_old,
                       const torch::Tensor& adv, double clip, const torch::Tensor& mask) {
  // Padded entries get log ratio 0 (ratio 1) so they cannot overflow; the mean skips them.
  const torch::Tensor log_ratio =
      mask.defined() ? (logp_new - logp_old) * mask : logp_new - logp_old;
  const torch::Tensor ratio = torch::exp(log_ratio);
  const torch::Tensor s1 = ratio * adv;
  const torch::Tensor s2 = torch::clamp(ratio, 1.0 - clip, 1.0 + clip) * adv;
  SurrogateOut o;
  o.loss = -MaskedMean(torch::min(s1, s2), mask);
  torch::NoGradGuard guard;
  o.clip_fraction = MaskedMean(((ratio - 1.0).abs() > clip).to(torch::kFloat32), mask);
  o.approx_kl = MaskedMean((ratio - 1.0) - log_ratio, mask);
  return o;
}

torch::Tensor ImitationError(const torch::Tensor& mean, const torch::Tensor& target) {
  torch::Tensor e = mean - target;
  const torch::Tensor past =
      ((target >= 1.0f - 1e-6f) & (e > 0)) | ((target <= -1.0f + 1e-6f) & (e < 0));
  e = torch::where(past, torch::zeros_like(e), e);
  return e.pow(2).sum(-1);
}

}  // namespace datri::trainer
