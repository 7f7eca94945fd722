#include "agents/core/policy.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace datri::agents {
namespace {

std::string ShapeString(const std::vector<std::int64_t>& s) {
  std::string out = "[";
  for (std::size_t i = 0; i < s.size(); ++i) out += (i ? ", " : "") + std::to_string(s[i]);
  return out + "]";
}

[[noreturn]] void Fail(const std::string& source, const std::string& what) {
  throw std::runtime_error("policy file " + source + ": " + what);
}

constexpr double kLog2Pi = 1.8378770664093453;

// log Phi(x) for the standard normal CDF, accurate in both tails.
double LogNormalCdf(double x) {
  if (x > 0.0) return std::log1p(-0.5 * std::erfc(x / std::numbers::sqrt2));
  if (x > -20.0) return std::log(0.5 * std::erfc(-x / std::numbers::sqrt2));
  // erfc underflows below about -37: Phi(x) = phi(x) / -x * (1 - 1/x^2 + 3/x^4 - 15/x^6 +
  // 105/x^8 ...), whose next term is below 1e-10 relative at x = -20.
  const double u = 1.0 / (x * x);
  return -0.5 / u - std::log(-x) - 0.5 * kLog2Pi +
         std::log(1.0 + u * (-1.0 + u * (3.0 + u * (-15.0 + u * 105.0))));
}

}  // namespace

double ClippedGaussianLogProb(const float* action, const float* mean, const float* log_std,
                              int n) {
  double lp = 0.0;
  for (int i = 0; i < n; ++i) {
    const double ls = log_std[i];
    const double inv_std = std::exp(-ls);
    if (action[i] >= 1.0f) {
      lp += LogNormalCdf((static_cast<double>(mean[i]) - 1.0) * inv_std);
    } else if (action[i] <= -1.0f) {
      lp += LogNormalCdf((-1.0 - static_cast<double>(mean[i])) * inv_std);
    } else {
      const double z = (static_cast<double>(action[i]) - mean[i]) * inv_std;
      lp += -0.5 * z * z - ls - 0.5 * kLog2Pi;
    }
  }
  return lp;
}

double SampleClippedGaussian(const float* mean, const float* log_std, const float* noise, int n,
                             float* action) {
  for (int i = 0; i < n; ++i)
    action[i] = std::clamp(mean[i] + std::exp(log_std[i]) * noise[i], -1.0f, 1.0f);
  return ClippedGaussianLogProb(action, mean, log_std, n);
}

std::unique_ptr<Policy> Policy::Load(const std::string& path) {
  return FromFile(ReadPolicyFile(path), path);
}

std::unique_ptr<Policy> Policy::FromFile(const PolicyFile& file, const std::string& source) {
  if (file.architecture == "gru") return std::make_unique<GruPolicy>(file, source);
  if (file.architecture == "mlp") return std::make_unique<MlpPolicy>(file, source);
  Fail(source, "unknown architecture '" + file.architecture + "' (expected gru or mlp)");
}

Policy::RowMatrix Policy::Matrix(const PolicyFile& f, const std::string& name, Eigen::Index rows,
                                 Eigen::Index cols) const {
  const PolicyTensor* t = nullptr;
  for (const auto& x : f.tensors)
    if (x.name == name) t = &x;
  if (!t) Fail(source_, "missing tensor '" + name + "'");
  const std::vector<std::int64_t> want = cols < 0 ? std::vector<std::int64_t>{rows}
                                                  : std::vector<std::int64_t>{rows, cols};
  if (t->shape != want)
    Fail(source_, "tensor '" + name + "' has shape " + ShapeString(t->shape) + ", expected " +
                      ShapeString(want));
  const Eigen::Index c = cols < 0 ? 1 : cols;
  return Eigen::Map<const RowMatrix>(t->data.data(), rows, c);
}

Eigen::VectorXf Policy::Vector(const PolicyFile& f, const std::string& name,
                               Eigen::Index n) const {
  return Matrix(f, name, n, -1).col(0);
}

Policy::Policy(const PolicyFile& f, const std::string& source, int expected_hidden)
    : source_(source),
      obs_dim_(f.obs_dim),
      action_dim_(f.action_dim),
      hidden_size_(expected_hidden),
      config_hash_(f.config_hash),
      policy_version_(f.policy_version),
      scripted_base_(f.action_base == "scripted"),
      obs_layout_(f.obs_layout) {
  if (f.obs_dim <= 0) Fail(source, "obs_dim " + std::to_string(f.obs_dim) + " must be positive");
  if (f.action_dim != 7)
    Fail(source, "action_dim " + std::to_string(f.action_dim) + ", expected 7");
  if (f.encoder_layers < 1)
    Fail(source, "encoder_layers " + std::to_string(f.encoder_layers) + " must be >= 1");
  if (f.activation == "relu") {
    relu_ = true;
  } else if (f.activation != "tanh") {
    Fail(source, "unknown activation '" + f.activation + "' (expected tanh or relu)");
  }
  if (!f.obs_layout.empty()) {
    int sum = 0;
    for (const auto& o : f.obs_layout) sum += o.dim;
    if (sum != f.obs_dim)
      Fail(source, "obs_layout dims sum to " + std::to_string(sum) + ", obs_dim is " +
                       std::to_string(f.obs_dim));
  }
  normalize_ = !f.obs_mean.empty();
  if (normalize_) {
    obs_mean_ = Eigen::Map<const Eigen::VectorXf>(f.obs_mean.data(), f.obs_dim);
    obs_std_ = Eigen::Map<const Eigen::VectorXf>(f.obs_std.data(), f.obs_dim);
    obs_clip_ = f.obs_clip;
  }
  act_.emplace_back(Eigen::VectorXf::Zero(obs_dim_));
  Eigen::Index in = obs_dim_;
  for (int i = 0; i < f.encoder_layers; ++i) {
    const std::string p = "encoder." + std::to_string(i) + ".";
    const PolicyTensor& w = f.Tensor(p + "weight");
    if (w.shape.size() != 2) Fail(source, "tensor '" + p + "weight' must be 2-D");
    const Eigen::Index out = w.shape[0];
    enc_w_.push_back(Matrix(f, p + "weight", out, in));
    enc_b_.push_back(Vector(f, p + "bias", out));
    act_.emplace_back(Eigen::VectorXf::Zero(out));
    in = out;
  }
  log_std_ = Vector(f, "log_std", action_dim_);
  sample_mean_.assign(static_cast<std::size_t>(action_dim_), 0.0f);
  sample_noise_.assign(static_cast<std::size_t>(action_dim_), 0.0f);
}

void Policy::Encode(const float* obs) {
  Eigen::Map<const Eigen::VectorXf> x(obs, obs_dim_);
  if (normalize_) {
    // Division (not multiplication by 1/std) matches the trainer's arithmetic exactly.
    act_[0] = (x - obs_mean_).cwiseQuotient(obs_std_);
    if (obs_clip_ > 0.0f) act_[0] = act_[0].cwiseMax(-obs_clip_).cwiseMin(obs_clip_);
  } else {
    act_[0] = x;
  }
  for (std::size_t i = 0; i < enc_w_.size(); ++i) {
    act_[i + 1].noalias() = enc_w_[i] * act_[i];
    act_[i + 1] += enc_b_[i];
    if (relu_) {
      act_[i + 1] = act_[i + 1].cwiseMax(0.0f);
    } else {
      act_[i + 1] = act_[i + 1].array().tanh().matrix();
    }
  }
}

void Policy::Head(const float* features, Eigen::Index n, float* mean) {
  Eigen::Map<Eigen::VectorXf> m(mean, action_dim_);
  m.noalias() = head_w_ * Eigen::Map<const Eigen::VectorXf>(features, n);
  m += head_b_;
}

void Policy::AddBase(const float* base, float* mean) const {
  if (!base) {
    if (scripted_base_)
      throw std::invalid_argument(source_ + ": a residual policy (action_base \"scripted\") needs "
                                  "the scripted controller's action as its base");
    return;
  }
  for (int i = 0; i < action_dim_; ++i) mean[i] += base[i];
}

void Policy::Act(const float* obs, const float* hidden_in, float* action, float* hidden_out,
                 const float* base) {
  Forward(obs, hidden_in, action, hidden_out);
  AddBase(base, action);
  for (int i = 0; i < action_dim_; ++i) action[i] = std::clamp(action[i], -1.0f, 1.0f);
}

float Policy::Sample(const float* obs, const float* hidden_in, Rng& rng, float* action,
                     float* hidden_out, const float* base) {
  Forward(obs, hidden_in, sample_mean_.data(), hidden_out);
  AddBase(base, sample_mean_.data());
  for (int i = 0; i < action_dim_; ++i) sample_noise_[i] = static_cast<float>(rng.Normal());
  return static_cast<float>(SampleClippedGaussian(sample_mean_.data(), log_std_.data(),
                                                  sample_noise_.data(), action_dim_, action));
}

MlpPolicy::MlpPolicy(const PolicyFile& f, const std::string& source) : Policy(f, source, 0) {
  if (f.hidden_size != 0)
    Fail(source, "mlp policy with hidden_size " + std::to_string(f.hidden_size) + ", expected 0");
  head_w_ = Matrix(f, "head.weight", action_dim_, enc_out().size());
  head_b_ = Vector(f, "head.bias", action_dim_);
}

void MlpPolicy::Forward(const float* obs, const float* /*hidden_in*/, float* mean,
                        float* /*hidden_out*/) {
  Encode(obs);
  Head(enc_out().data(), enc_out().size(), mean);
}

GruPolicy::GruPolicy(const PolicyFile& f, const std::string& source)
    : Policy(f, source, f.hidden_size) {
  const Eigen::Index H = f.hidden_size;
  if (H <= 0) Fail(source, "gru policy with hidden_size " + std::to_string(H) + ", expected > 0");
  const Eigen::Index in = enc_out().size();
  w_ih_ = Matrix(f, "gru.weight_ih", 3 * H, in);
  w_hh_ = Matrix(f, "gru.weight_hh", 3 * H, H);
  b_ih_ = Vector(f, "gru.bias_ih", 3 * H);
  b_hh_ = Vector(f, "gru.bias_hh", 3 * H);
  head_w_ = Matrix(f, "head.weight", action_dim_, H);
  head_b_ = Vector(f, "head.bias", action_dim_);
  gi_ = Eigen::VectorXf::Zero(3 * H);
  gh_ = Eigen::VectorXf::Zero(3 * H);
  h_ = Eigen::VectorXf::Zero(H);
}

void GruPolicy::Forward(const float* obs, const float* hidden_in, float* mean,
                        float* hidden_out) {
  const Eigen::Index H = hidden_size_;
  Encode(obs);
  h_ = Eigen::Map<const Eigen::VectorXf>(hidden_in, H);
  gi_.noalias() = w_ih_ * enc_out();
  gi_ += b_ih_;
  gh_.noalias() = w_hh_ * h_;
  gh_ += b_hh_;
  for (Eigen::Index j = 0; j < H; ++j) {
    const float r = 1.0f / (1.0f + std::exp(-(gi_[j] + gh_[j])));
    const float z = 1.0f / (1.0f + std::exp(-(gi_[H + j] + gh_[H + j])));
    const float n = std::tanh(gi_[2 * H + j] + r * gh_[2 * H + j]);
    hidden_out[j] = (1.0f - z) * n + z * h_[j];
  }
  Head(hidden_out, H, mean);
}

}  // namespace datri::agents
