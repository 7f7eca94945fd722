#include "trainer/core/rollout.h"

#include <algorithm>
#include <cstring>

#include "agents/core/base/config_error.h"
#include "agents/core/policy.h"
#include "trainer/core/gae.h"

namespace datri::trainer {

RolloutCollector::RolloutCollector(Learner& learner, VecEnv& env) : ln_(learner), env_(env) {
  const TrainConfig& c = ln_.cfg;
  N_ = ln_.spec.num_envs;
  C_ = ln_.spec.num_agents;
  B_ = N_ * C_;
  T_ = c.rollout_length;
  const int chunks = (T_ / c.sequence_length) * B_;
  if (c.num_minibatches > chunks)
    throw ConfigError("trainer.num_minibatches",
                      "value " + std::to_string(c.num_minibatches) + " exceeds the " +
                          std::to_string(chunks) + " sequence chunks of a rollout");
  const std::size_t B = static_cast<std::size_t>(B_);
  cur_obs.assign(B * ln_.O, 0.0f);
  cur_state.assign(B * ln_.S, 0.0f);
  cur_h.assign(B * ln_.H, 0.0f);
  cur_start.assign(B, 1.0f);
  final_state_.assign(B * ln_.S, 0.0f);
  final_state_n_.assign(B * ln_.S, 0.0f);
  env_reward_.assign(B, 0.0f);
  env_term_.assign(static_cast<std::size_t>(N_), 0);
  env_trunc_.assign(static_cast<std::size_t>(N_), 0);
  env_episode_.assign(static_cast<std::size_t>(N_), EpisodeInfo{});
  env_actions_.assign(B * kActionDim, 0.0f);
  buf_.Allocate(T_, B_, ln_.O, ln_.S, ln_.H, c.expert_coef > 0.0, c.scripted_base);
  Reset(c.seed);
  if (c.imitation_updates > 0) {
    expert_actions_.assign(B * kActionDim, 0.0f);
    if (!env_.ExpertActions(expert_actions_.data()))
      throw ConfigError("trainer.imitation_updates",
                        "value " + std::to_string(c.imitation_updates) +
                            " needs an environment with an expert (VecEnv::ExpertActions); "
                            "this one has none, use 0");
  }
  if (c.scripted_base && !env_.ExpertActions(buf_.base.data()))
    throw ConfigError("trainer.scripted_base",
                      "true needs an environment with a scripted controller "
                      "(VecEnv::ExpertActions); this one has none, use false");
  if (c.expert_coef > 0.0 && !env_.ExpertActions(buf_.expert.data()))
    throw ConfigError("trainer.expert_coef",
                      "value " + std::to_string(c.expert_coef) +
                          " needs an environment with an expert (VecEnv::ExpertActions); this "
                          "one has none, use 0");
}

void RolloutCollector::Reset(std::uint64_t seed) {
  env_.Reset(seed, cur_obs.data(), cur_state.data());
  std::fill(cur_h.begin(), cur_h.end(), 0.0f);
  std::fill(cur_start.begin(), cur_start.end(), 1.0f);
}

void RolloutCollector::Collect(double expert_prob, UpdateStats& st) {
  torch::NoGradGuard guard;
  reward_sum_ = return_sum_ = length_sum_ = valid_sum_ = 0.0;
  episodes_ = 0;
  for (int t = 0; t < T_; ++t) {
    RecordInputs(t);
    ChooseActions(t, expert_prob);
    StepEnvs(t);
  }
  ln_.global_step += static_cast<std::int64_t>(T_) * N_;
  ComputeAdvantages();
  st.mean_reward = reward_sum_ / (static_cast<double>(T_) * B_);
  st.episodes = episodes_;
  if (episodes_ > 0) {
    st.episode_return = return_sum_ / episodes_;
    st.episode_length = length_sum_ / episodes_;
    st.valid_triangulation_rate = valid_sum_ / episodes_;
  }
}

void RolloutCollector::RecordInputs(int t) {
  const std::size_t row0 = static_cast<std::size_t>(t) * B_;
  // A critic warm-up leaves the actor's behaviour as it was, its input scaling included.
  if (ln_.cfg.normalize_observations && !ln_.InCriticWarmup()) ln_.obs_rms.Update(cur_obs.data(), B_);
  if (ln_.cfg.normalize_states) ln_.state_rms.Update(cur_state.data(), B_);
  ln_.NormalizeObservations(cur_obs.data(), &buf_.obs[row0 * ln_.O], B_);
  ln_.NormalizeStates(cur_state.data(), &buf_.state[row0 * ln_.S], B_);
  const int H = ln_.H;
  for (int b = 0; b < B_; ++b) {
    buf_.starts[row0 + b] = cur_start[b];
    if (cur_start[b] > 0.5f) std::fill_n(cur_h.begin() + static_cast<long>(b) * H, H, 0.0f);
  }
  std::copy(cur_h.begin(), cur_h.end(), buf_.hidden.begin() + static_cast<long>(row0) * H);
}

void RolloutCollector::ChooseActions(int t, double expert_prob) {
  const std::size_t row0 = static_cast<std::size_t>(t) * B_;
  const int O = ln_.O, S = ln_.S, H = ln_.H;
  const torch::Tensor log_std = ln_.actor->log_std.detach().to(torch::kCPU);
  const torch::Tensor obs_t = torch::from_blob(&buf_.obs[row0 * O], {B_, O}).to(ln_.device);
  const torch::Tensor h_t = torch::from_blob(cur_h.data(), {B_, H}).to(ln_.device);
  torch::Tensor h_new;
  torch::Tensor mean = ln_.actor->Step(obs_t, h_t, &h_new).to(torch::kCPU);
  // The scripted controller acts once per step (its memory follows the steps): its action is
  // the residual policy's base and, with an expert term, the term's target too.
  float* base = buf_.base.empty() ? nullptr : &buf_.base[row0 * kActionDim];
  if (base) {
    env_.ExpertActions(base);
    mean = mean + torch::from_blob(base, {B_, kActionDim});
  }
  mean = mean.contiguous();
  const torch::Tensor noise = torch::randn({B_, kActionDim}, ln_.gen);
  // The deployed agents' sampling (agents/core/policy.h): the clipped action is executed and
  // stored, with its log-probability under the clipped Gaussian.
  const float* mp = mean.data_ptr<float>();
  const float* np = noise.data_ptr<float>();
  const float* lsp = log_std.data_ptr<float>();
  for (int b = 0; b < B_; ++b) {
    const std::size_t k = static_cast<std::size_t>(b) * kActionDim;
    float* a = &buf_.actions[(row0 + b) * kActionDim];
    buf_.log_probs[row0 + b] = static_cast<float>(
        agents::SampleClippedGaussian(mp + k, lsp, np + k, kActionDim, a));
    std::copy_n(a, kActionDim, env_actions_.begin() + static_cast<std::ptrdiff_t>(k));
  }
  const torch::Tensor v = ln_.Values(torch::from_blob(&buf_.state[row0 * S], {B_, S}));
  std::memcpy(&buf_.values[row0], v.data_ptr<float>(), sizeof(float) * B_);
  if (H > 0) {
    const torch::Tensor hc = h_new.to(torch::kCPU).contiguous();
    std::memcpy(cur_h.data(), hc.data_ptr<float>(), sizeof(float) * B_ * H);
  }
  if (expert_prob >= 0.0) {
    ChooseImitationActions(mean, expert_prob, t);
  } else if (!buf_.expert.empty()) {
    float* expert = &buf_.expert[row0 * kActionDim];
    if (base) std::copy_n(base, B_ * kActionDim, expert);
    else env_.ExpertActions(expert);
  }
}

// Stores the expert's actions as step t's targets and executes, per agent, the expert's action
// with probability expert_prob or the actor's (clipped) mean.
void RolloutCollector::ChooseImitationActions(const torch::Tensor& mean, double expert_prob,
                                              int t) {
  // The controller acts once per step: a residual policy's base is its action of this step.
  if (!buf_.base.empty())
    std::copy_n(&buf_.base[static_cast<std::size_t>(t) * B_ * kActionDim], B_ * kActionDim,
                expert_actions_.begin());
  else
    env_.ExpertActions(expert_actions_.data());
  std::memcpy(&buf_.actions[static_cast<std::size_t>(t) * B_ * kActionDim],
              expert_actions_.data(), sizeof(float) * B_ * kActionDim);
  const torch::Tensor m = mean.contiguous();
  const float* mp = m.data_ptr<float>();
  const torch::Tensor u = torch::rand({B_}, ln_.gen);
  const float* up = u.data_ptr<float>();
  for (int b = 0; b < B_; ++b) {
    const bool expert = up[b] < expert_prob;
    for (int k = 0; k < kActionDim; ++k) {
      const std::size_t i = static_cast<std::size_t>(b) * kActionDim + k;
      env_actions_[i] = expert ? expert_actions_[i] : std::clamp(mp[i], -1.0f, 1.0f);
    }
  }
}

void RolloutCollector::StepEnvs(int t) {
  StepOutput out;
  out.obs = cur_obs.data();
  out.state = cur_state.data();
  out.reward = env_reward_.data();
  out.terminated = env_term_.data();
  out.truncated = env_trunc_.data();
  out.final_state = final_state_.data();
  out.episode = env_episode_.data();
  env_.Step(env_actions_.data(), out);

  // After the auto-reset cur_state is the next episode's first state: a truncated episode's
  // bootstrap is the value of the final state the env reports beside it.
  bool any_trunc = false;
  for (int e = 0; e < N_; ++e) any_trunc = any_trunc || (env_trunc_[e] && !env_term_[e]);
  torch::Tensor trunc_v;
  if (any_trunc) {
    ln_.NormalizeStates(final_state_.data(), final_state_n_.data(), B_);
    trunc_v = ln_.Values(torch::from_blob(final_state_n_.data(), {B_, ln_.S}));
  }
  for (int e = 0; e < N_; ++e) {
    const bool term = env_term_[e] != 0;
    const bool trunc = env_trunc_[e] != 0 && !term;
    for (int c = 0; c < C_; ++c) {
      const int b = e * C_ + c;
      const std::size_t i = static_cast<std::size_t>(t) * B_ + b;
      buf_.rewards[i] = env_reward_[b];
      reward_sum_ += env_reward_[b];
      buf_.terminated[i] = term ? 1 : 0;
      buf_.truncated[i] = trunc ? 1 : 0;
      buf_.truncation_values[i] = trunc ? trunc_v.data_ptr<float>()[b] : 0.0f;
      cur_start[b] = (term || trunc) ? 1.0f : 0.0f;
    }
    if (env_episode_[e].ended) {
      ++episodes_;
      return_sum_ += env_episode_[e].episode_return;
      length_sum_ += env_episode_[e].length;
      valid_sum_ += env_episode_[e].valid_triangulation_rate;
    }
  }
}

void RolloutCollector::ComputeAdvantages() {
  std::vector<float> last_n(static_cast<std::size_t>(B_) * ln_.S);
  ln_.NormalizeStates(cur_state.data(), last_n.data(), B_);
  const torch::Tensor last_v = ln_.Values(torch::from_blob(last_n.data(), {B_, ln_.S}));
  std::copy_n(last_v.data_ptr<float>(), B_, buf_.last_values.begin());
  ComputeGae(T_, B_, buf_.rewards.data(), buf_.values.data(), buf_.last_values.data(),
             buf_.terminated.data(), buf_.truncated.data(), buf_.truncation_values.data(),
             static_cast<float>(ln_.cfg.gamma), static_cast<float>(ln_.cfg.gae_lambda),
             buf_.advantages.data(), buf_.returns.data());
}

std::vector<SequenceTargets> RolloutCollector::Targets() const {
  std::vector<SequenceTargets> out(static_cast<std::size_t>(B_));
  for (int b = 0; b < B_; ++b) {
    SequenceTargets& tg = out[static_cast<std::size_t>(b)];
    for (int t = 0; t < T_; ++t) {
      const std::size_t i = static_cast<std::size_t>(t) * B_ + b;
      tg.values.push_back(buf_.values[i]);
      tg.advantages.push_back(buf_.advantages[i]);
      tg.returns.push_back(buf_.returns[i]);
      tg.log_probs.push_back(buf_.log_probs[i]);
    }
    tg.bootstrap_value = buf_.last_values[static_cast<std::size_t>(b)];
  }
  return out;
}

}  // namespace datri::trainer
