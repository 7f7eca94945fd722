// Actor inference for deployed agents, Eigen only (float): the same numbers as the trainer's
// torch actor. An actor is: observation normalisation (x - mean) / std clipped to +-clip, dense
// encoder layers with tanh or relu, an optional GRU (torch gate order r, z, n), and a linear head
// giving the mean of a Gaussian over the 7 actions with state-independent log-std.
//   GRU: r = s(W_ir x + b_ir + W_hr h + b_hr), z = s(W_iz x + b_iz + W_hz h + b_hz),
//        n = tanh(W_in x + b_in + r * (W_hn h + b_hn)), h' = (1 - z) * n + z * h.
// Forward/Act/Sample do not allocate (scratch buffers are members): one object per thread.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "agents/core/base/rng.h"
#include "agents/core/policy_file.h"

namespace datri::agents {

// The stochastic policy's action distribution, one convention for the deployed agents and both
// trainers: u ~ N(mean, diag(exp(log_std))^2) is drawn, and the action executed AND stored in a
// transition is a = clip(u, -1, 1) per component. Clipping puts a point mass on each bound, so
// the log-probability of a is taken against Lebesgue measure on (-1, 1) plus a unit atom at
// each of -1 and +1 (per component, summed over components):
//   log N(a_i; m_i, s_i)           for -1 < a_i < 1
//   log Phi((-1 - m_i) / s_i)      for a_i = -1   (the mass of u_i <= -1)
//   log Phi((m_i - 1) / s_i)       for a_i = +1   (the mass of u_i >= +1)
// A ratio of two such probabilities of the same a is a proper likelihood ratio, so PPO's ratio
// is exact for the executed action (the unclipped draw never reaches the trainer, and the
// density of the clipped value at a bound would overstate how likely the policy made it).
double ClippedGaussianLogProb(const float* action, const float* mean, const float* log_std,
                              int n);
// a = clip(mean + exp(log_std) * noise, -1, 1) for standard-normal noise[n]; returns
// ClippedGaussianLogProb of a.
double SampleClippedGaussian(const float* mean, const float* log_std, const float* noise, int n,
                             float* action);

class Policy {
 public:
  using RowMatrix = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  virtual ~Policy() = default;

  // Builds a GruPolicy or MlpPolicy from a file; throws std::runtime_error naming the file and
  // the wrong field or tensor shape.
  static std::unique_ptr<Policy> Load(const std::string& path);
  static std::unique_ptr<Policy> FromFile(const PolicyFile& file, const std::string& source);

  int obs_dim() const { return obs_dim_; }
  int action_dim() const { return action_dim_; }
  int hidden_size() const { return hidden_size_; }  // 0 for mlp: hidden arguments ignored
  const std::string& config_hash() const { return config_hash_; }
  std::int64_t policy_version() const { return policy_version_; }
  const std::vector<PolicyObsField>& obs_layout() const { return obs_layout_; }
  // A residual policy (PolicyFile::action_base "scripted"): the caller passes the scripted
  // controller's action as `base` to Act and Sample, and the Gaussian's mean is base + Forward.
  bool scripted_base() const { return scripted_base_; }

  // Unclipped Gaussian mean for raw observation obs[obs_dim] and hidden_in[hidden_size]
  // (zeros at an episode start); writes mean[action_dim] and hidden_out[hidden_size].
  // hidden_out may alias hidden_in.
  virtual void Forward(const float* obs, const float* hidden_in, float* mean,
                       float* hidden_out) = 0;
  // Deterministic deployment action: the mean (plus base[action_dim] when not null) clipped to
  // [-1, 1]. A residual policy needs its base: throws std::invalid_argument without it.
  void Act(const float* obs, const float* hidden_in, float* action, float* hidden_out,
           const float* base = nullptr);
  // Stochastic action: clip(mean (+ base) + exp(log_std) * N(0, 1), -1, 1)
  // (SampleClippedGaussian); returns its log-probability, the one a transition stores.
  float Sample(const float* obs, const float* hidden_in, Rng& rng, float* action,
               float* hidden_out, const float* base = nullptr);

  const Eigen::VectorXf& log_std() const { return log_std_; }

 protected:
  Policy(const PolicyFile& file, const std::string& source, int expected_hidden);
  // Normalises obs and runs the encoder; the result is in enc_out().
  void Encode(const float* obs);
  const Eigen::VectorXf& enc_out() const { return act_.back(); }
  void Head(const float* features, Eigen::Index n, float* mean);
  // Reads a tensor and checks its shape, naming the file and tensor on mismatch.
  RowMatrix Matrix(const PolicyFile& f, const std::string& name, Eigen::Index rows,
                   Eigen::Index cols) const;
  Eigen::VectorXf Vector(const PolicyFile& f, const std::string& name, Eigen::Index n) const;

  std::string source_;
  int obs_dim_ = 0;
  int action_dim_ = 0;
  int hidden_size_ = 0;
  bool relu_ = false;
  std::string config_hash_;
  std::int64_t policy_version_ = 0;
  bool scripted_base_ = false;
  std::vector<PolicyObsField> obs_layout_;
  Eigen::VectorXf obs_mean_, obs_std_;
  bool normalize_ = false;
  float obs_clip_ = 0.0f;
  std::vector<RowMatrix> enc_w_;
  std::vector<Eigen::VectorXf> enc_b_;
  RowMatrix head_w_;
  Eigen::VectorXf head_b_, log_std_;
  // Scratch: act_[0] normalised input, act_[i+1] output of encoder layer i.
  std::vector<Eigen::VectorXf> act_;
  std::vector<float> sample_mean_, sample_noise_;  // Sample's mean and noise

 private:
  // mean += base; a residual policy without a base is the caller's error.
  void AddBase(const float* base, float* mean) const;
};

class MlpPolicy : public Policy {
 public:
  MlpPolicy(const PolicyFile& file, const std::string& source);
  void Forward(const float* obs, const float* hidden_in, float* mean, float* hidden_out) override;
};

class GruPolicy : public Policy {
 public:
  GruPolicy(const PolicyFile& file, const std::string& source);
  void Forward(const float* obs, const float* hidden_in, float* mean, float* hidden_out) override;

 private:
  RowMatrix w_ih_, w_hh_;
  Eigen::VectorXf b_ih_, b_hh_;
  Eigen::VectorXf gi_, gh_, h_;
};

}  // namespace datri::agents
