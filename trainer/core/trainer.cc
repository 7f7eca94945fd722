#include "trainer/core/trainer.h"

#include <torch/torch.h>
#include <yaml-cpp/yaml.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include "agents/core/base/config_error.h"
#include "agents/core/base/rng.h"
#include "trainer/core/gae.h"
#include "trainer/core/policy_writer.h"
#include "trainer/core/running_stats.h"

namespace datri::trainer {
namespace {

constexpr double kLog2Pi = 1.8378770664093453;
constexpr int kCheckpointFormat = 1;

torch::Tensor Activate(const torch::Tensor& x, bool relu) {
  return relu ? torch::relu(x) : torch::tanh(x);
}

double HiddenGain(bool relu) { return relu ? std::sqrt(2.0) : 5.0 / 3.0; }

void InitLinear(torch::nn::Linear& l, double gain, bool orthogonal) {
  if (!orthogonal) return;
  torch::NoGradGuard guard;
  torch::nn::init::orthogonal_(l->weight, gain);
  l->bias.zero_();
}

struct ActorImpl : torch::nn::Module {
  ActorImpl(int obs_dim, const TrainConfig& c) {
    recurrent = c.architecture == "gru";
    relu = c.activation == "relu";
    const int width = recurrent ? c.encoder_width : c.mlp_width;
    const int layers = recurrent ? c.encoder_layers : c.mlp_layers;
    int in = obs_dim;
    for (int i = 0; i < layers; ++i) {
      encoder.push_back(register_module("encoder" + std::to_string(i), torch::nn::Linear(in, width)));
      InitLinear(encoder.back(), HiddenGain(relu), c.orthogonal_init);
      in = width;
    }
    if (recurrent) {
      hidden = c.gru_hidden;
      gru = register_module("gru", torch::nn::GRUCell(torch::nn::GRUCellOptions(in, hidden)));
      if (c.orthogonal_init) {
        torch::NoGradGuard guard;
        torch::nn::init::orthogonal_(gru->weight_ih);
        torch::nn::init::orthogonal_(gru->weight_hh);
        gru->bias_ih.zero_();
        gru->bias_hh.zero_();
      }
      in = hidden;
    }
    head = register_module("head", torch::nn::Linear(in, kActionDim));
    InitLinear(head, 0.01, c.orthogonal_init);
    log_std = register_parameter("log_std", torch::full({kActionDim}, c.init_log_std));
  }

  torch::Tensor Encode(torch::Tensor x) {
    for (auto& l : encoder) x = Activate(l->forward(x), relu);
    return x;
  }

  // One step for [B, O] normalised observations and [B, H] hidden states (already zeroed at
  // episode starts). Returns the mean; writes the new hidden state.
  torch::Tensor Step(const torch::Tensor& obs, const torch::Tensor& h, torch::Tensor* h_out) {
    torch::Tensor x = Encode(obs);
    if (recurrent) {
      *h_out = gru->forward(x, h);
      x = *h_out;
    }
    return head->forward(x);
  }

  // A chunk: obs [L, M, O], starts [L, M] (1 = hidden reset before the step), h0 [M, H].
  torch::Tensor Sequence(const torch::Tensor& obs, const torch::Tensor& starts,
                         const torch::Tensor& h0) {
    torch::Tensor x = Encode(obs);
    if (recurrent) {
      const int64_t L = obs.size(0);
      std::vector<torch::Tensor> outs;
      outs.reserve(static_cast<std::size_t>(L));
      torch::Tensor h = h0;
      for (int64_t t = 0; t < L; ++t) {
        h = h * (1.0 - starts[t]).unsqueeze(1);
        h = gru->forward(x[t], h);
        outs.push_back(h);
      }
      x = torch::stack(outs);
    }
    return head->forward(x);
  }

  bool recurrent = true;
  bool relu = false;
  int hidden = 0;
  std::vector<torch::nn::Linear> encoder;
  torch::nn::GRUCell gru{nullptr};
  torch::nn::Linear head{nullptr};
  torch::Tensor log_std;
};
TORCH_MODULE(Actor);

struct CriticImpl : torch::nn::Module {
  CriticImpl(int state_dim, const TrainConfig& c) {
    relu = c.activation == "relu";
    int in = state_dim;
    for (int i = 0; i < c.critic_layers; ++i) {
      layers.push_back(register_module("layer" + std::to_string(i),
                                       torch::nn::Linear(in, c.critic_width)));
      InitLinear(layers.back(), HiddenGain(relu), c.orthogonal_init);
      in = c.critic_width;
    }
    out = register_module("out", torch::nn::Linear(in, 1));
    InitLinear(out, 1.0, c.orthogonal_init);
  }
  torch::Tensor forward(torch::Tensor x) {
    for (auto& l : layers) x = Activate(l->forward(x), relu);
    return out->forward(x).squeeze(-1);
  }
  bool relu = false;
  std::vector<torch::nn::Linear> layers;
  torch::nn::Linear out{nullptr};
};
TORCH_MODULE(Critic);

torch::Tensor LogProb(const torch::Tensor& a, const torch::Tensor& mean,
                      const torch::Tensor& log_std) {
  const torch::Tensor z = (a - mean) * torch::exp(-log_std);
  return (-0.5 * z * z - log_std - 0.5 * kLog2Pi).sum(-1);
}

struct SurrogateOut {
  torch::Tensor loss, clip_fraction, approx_kl;
};

SurrogateOut Surrogate(const torch::Tensor& logp_new, const torch::Tensor& logp_old,
                       const torch::Tensor& adv, double clip) {
  const torch::Tensor log_ratio = logp_new - logp_old;
  const torch::Tensor ratio = torch::exp(log_ratio);
  const torch::Tensor s1 = ratio * adv;
  const torch::Tensor s2 = torch::clamp(ratio, 1.0 - clip, 1.0 + clip) * adv;
  SurrogateOut o;
  o.loss = -torch::min(s1, s2).mean();
  torch::NoGradGuard guard;
  o.clip_fraction = ((ratio - 1.0).abs() > clip).to(torch::kFloat32).mean();
  o.approx_kl = ((ratio - 1.0) - log_ratio).mean();
  return o;
}

torch::Tensor Blob(std::vector<float>& v, torch::IntArrayRef sizes) {
  return torch::from_blob(v.data(), sizes, torch::kFloat32);
}

std::vector<float> Flatten(const std::vector<torch::Tensor>& params) {
  std::vector<float> out;
  for (const auto& p : params) {
    const torch::Tensor c = p.detach().to(torch::kCPU).contiguous().to(torch::kFloat32);
    out.insert(out.end(), c.data_ptr<float>(), c.data_ptr<float>() + c.numel());
  }
  return out;
}

torch::Tensor DoublesTensor(const std::vector<double>& v) {
  return torch::tensor(v, torch::kFloat64);
}

std::vector<double> TensorDoubles(const torch::Tensor& t) {
  const torch::Tensor c = t.contiguous().to(torch::kFloat64);
  return std::vector<double>(c.data_ptr<double>(), c.data_ptr<double>() + c.numel());
}

template <typename T>
torch::Tensor VecTensor(const std::vector<T>& v, torch::Dtype dtype) {
  torch::Tensor t = torch::empty({static_cast<int64_t>(v.size())}, dtype);
  if (!v.empty()) std::memcpy(t.data_ptr(), v.data(), v.size() * sizeof(T));
  return t;
}

template <typename T>
void TensorToVec(const torch::Tensor& t, std::vector<T>& v, const char* what) {
  const torch::Tensor c = t.contiguous();
  if (static_cast<std::size_t>(c.numel()) * c.element_size() != v.size() * sizeof(T))
    throw std::runtime_error(std::string("checkpoint: '") + what + "' has the wrong size");
  if (!v.empty()) std::memcpy(v.data(), c.data_ptr(), v.size() * sizeof(T));
}

}  // namespace

struct Trainer::Impl {
  Impl(const TrainConfig& c, VecEnv& e) : cfg(c), env(e), spec(e.Spec()) {
    Validate(cfg);
    if (spec.num_envs < 1 || spec.num_agents < 1 || spec.obs_dim < 1 || spec.state_dim < 1 ||
        spec.action_dim != kActionDim)
      throw std::invalid_argument("Trainer: env spec must have positive sizes and action_dim 7");
    if (cfg.device == "cuda") {
      if (!torch::cuda::is_available())
        throw ConfigError("trainer.device",
                          "'cuda' requested but torch reports no usable CUDA device (CPU-only "
                          "libtorch build or no GPU visible); use 'cpu'");
      device = torch::Device(torch::kCUDA);
    }
    torch::set_num_threads(cfg.num_threads);
    N = spec.num_envs;
    B = N * spec.num_agents;
    O = spec.obs_dim;
    S = spec.state_dim;
    T = cfg.rollout_length;
    L = cfg.sequence_length;
    const int chunks = (T / L) * B;
    if (cfg.num_minibatches > chunks)
      throw ConfigError("trainer.num_minibatches",
                        "value " + std::to_string(cfg.num_minibatches) + " exceeds the " +
                            std::to_string(chunks) + " sequence chunks of a rollout");
    torch::manual_seed(cfg.seed);
    actor = Actor(O, cfg);
    critic = Critic(S, cfg);
    actor->to(device);
    critic->to(device);
    H = actor->recurrent ? actor->hidden : 0;
    actor_opt = std::make_unique<torch::optim::Adam>(
        actor->parameters(), torch::optim::AdamOptions(cfg.actor_lr).eps(cfg.adam_eps));
    critic_opt = std::make_unique<torch::optim::Adam>(
        critic->parameters(), torch::optim::AdamOptions(cfg.critic_lr).eps(cfg.adam_eps));
    gen = at::make_generator<at::CPUGeneratorImpl>(cfg.seed ^ 0x5eedull);
    obs_rms = RunningMeanStd(O);
    state_rms = RunningMeanStd(S);
    ret_rms = RunningMeanStd(1);

    cur_obs.assign(static_cast<std::size_t>(B) * O, 0.0f);
    cur_state.assign(static_cast<std::size_t>(B) * S, 0.0f);
    cur_h.assign(static_cast<std::size_t>(B) * H, 0.0f);
    cur_start.assign(B, 1.0f);
    final_state.assign(static_cast<std::size_t>(B) * S, 0.0f);
    env_reward.assign(B, 0.0f);
    env_term.assign(N, 0);
    env_trunc.assign(N, 0);
    env_episode.assign(N, EpisodeInfo{});
    env_actions.assign(static_cast<std::size_t>(B) * kActionDim, 0.0f);
    const std::size_t TB = static_cast<std::size_t>(T) * B;
    buf_obs.assign(TB * O, 0.0f);
    buf_state.assign(TB * S, 0.0f);
    buf_act.assign(TB * kActionDim, 0.0f);
    buf_logp.assign(TB, 0.0f);
    buf_val.assign(TB, 0.0f);
    buf_rew.assign(TB, 0.0f);
    buf_term.assign(TB, 0);
    buf_trunc.assign(TB, 0);
    buf_trunc_val.assign(TB, 0.0f);
    buf_start.assign(TB, 0.0f);
    buf_h.assign(TB * H, 0.0f);
    buf_adv.assign(TB, 0.0f);
    buf_ret.assign(TB, 0.0f);
    ResetEnvs(cfg.seed);
  }

  void ResetEnvs(std::uint64_t seed) {
    env.Reset(seed, cur_obs.data(), cur_state.data());
    std::fill(cur_h.begin(), cur_h.end(), 0.0f);
    std::fill(cur_start.begin(), cur_start.end(), 1.0f);
  }

  // Critic values in return units for `rows` normalised states.
  torch::Tensor Values(const torch::Tensor& states_n) {
    torch::Tensor v = critic->forward(states_n.to(device)).to(torch::kCPU);
    if (cfg.value_normalization) {
      const float m = static_cast<float>(ret_rms.mean()[0]);
      const float s = ret_rms.StdFloat()[0];
      v = v * s + m;
    }
    return v.contiguous();
  }

  void NormalizeInto(RunningMeanStd& rms, bool enabled, const float* in, float* out, int rows) {
    if (enabled) {
      rms.Normalize(in, out, rows, static_cast<float>(cfg.obs_clip));
    } else {
      std::memcpy(out, in, sizeof(float) * static_cast<std::size_t>(rows) * rms.dim());
    }
  }

  void Collect(UpdateStats& st) {
    torch::NoGradGuard guard;
    const torch::Tensor std_dev = torch::exp(actor->log_std.detach()).to(torch::kCPU);
    double reward_sum = 0.0;
    double ret_sum = 0.0, len_sum = 0.0, valid_sum = 0.0;
    std::vector<float> fs_norm(static_cast<std::size_t>(B) * S);
    for (int t = 0; t < T; ++t) {
      float* obs_n = &buf_obs[static_cast<std::size_t>(t) * B * O];
      float* state_n = &buf_state[static_cast<std::size_t>(t) * B * S];
      if (cfg.normalize_observations) obs_rms.Update(cur_obs.data(), B);
      if (cfg.normalize_states) state_rms.Update(cur_state.data(), B);
      NormalizeInto(obs_rms, cfg.normalize_observations, cur_obs.data(), obs_n, B);
      NormalizeInto(state_rms, cfg.normalize_states, cur_state.data(), state_n, B);
      for (int b = 0; b < B; ++b) {
        buf_start[static_cast<std::size_t>(t) * B + b] = cur_start[b];
        if (cur_start[b] > 0.5f)
          std::fill_n(cur_h.begin() + static_cast<long>(b) * H, H, 0.0f);
      }
      std::copy(cur_h.begin(), cur_h.end(), buf_h.begin() + static_cast<long>(t) * B * H);

      const torch::Tensor obs_t = torch::from_blob(obs_n, {B, O}).to(device);
      torch::Tensor h_t = torch::from_blob(cur_h.data(), {B, H}).to(device);
      torch::Tensor h_new;
      const torch::Tensor mean = actor->Step(obs_t, h_t, &h_new).to(torch::kCPU);
      const torch::Tensor noise = torch::randn({B, kActionDim}, gen);
      const torch::Tensor a = (mean + std_dev * noise).contiguous();
      const torch::Tensor logp = LogProb(a, mean, actor->log_std.detach().to(torch::kCPU))
                                     .contiguous();
      const torch::Tensor v = Values(torch::from_blob(state_n, {B, S}));
      std::memcpy(&buf_act[static_cast<std::size_t>(t) * B * kActionDim], a.data_ptr<float>(),
                  sizeof(float) * B * kActionDim);
      std::memcpy(&buf_logp[static_cast<std::size_t>(t) * B], logp.data_ptr<float>(),
                  sizeof(float) * B);
      std::memcpy(&buf_val[static_cast<std::size_t>(t) * B], v.data_ptr<float>(),
                  sizeof(float) * B);
      if (H > 0) {
        const torch::Tensor hc = h_new.to(torch::kCPU).contiguous();
        std::memcpy(cur_h.data(), hc.data_ptr<float>(), sizeof(float) * B * H);
      }
      const float* ap = a.data_ptr<float>();
      for (std::size_t i = 0; i < env_actions.size(); ++i)
        env_actions[i] = std::clamp(ap[i], -1.0f, 1.0f);

      StepOutput out;
      out.obs = cur_obs.data();
      out.state = cur_state.data();
      out.reward = env_reward.data();
      out.terminated = env_term.data();
      out.truncated = env_trunc.data();
      out.final_state = final_state.data();
      out.episode = env_episode.data();
      env.Step(env_actions.data(), out);

      bool any_trunc = false;
      for (int e = 0; e < N; ++e) any_trunc = any_trunc || (env_trunc[e] && !env_term[e]);
      torch::Tensor trunc_v;
      if (any_trunc) {
        NormalizeInto(state_rms, cfg.normalize_states, final_state.data(), fs_norm.data(), B);
        trunc_v = Values(torch::from_blob(fs_norm.data(), {B, S}));
      }
      const int C = spec.num_agents;
      for (int e = 0; e < N; ++e) {
        const bool term = env_term[e] != 0;
        const bool trunc = env_trunc[e] != 0 && !term;
        for (int c = 0; c < C; ++c) {
          const int b = e * C + c;
          const std::size_t i = static_cast<std::size_t>(t) * B + b;
          buf_rew[i] = env_reward[b];
          reward_sum += env_reward[b];
          buf_term[i] = term ? 1 : 0;
          buf_trunc[i] = trunc ? 1 : 0;
          buf_trunc_val[i] = trunc ? trunc_v.data_ptr<float>()[b] : 0.0f;
          cur_start[b] = (term || trunc) ? 1.0f : 0.0f;
        }
        if (env_episode[e].ended) {
          ++st.episodes;
          ret_sum += env_episode[e].episode_return;
          len_sum += env_episode[e].length;
          valid_sum += env_episode[e].valid_triangulation_rate;
        }
      }
    }
    global_step += static_cast<std::int64_t>(T) * N;
    // Bootstrap values of the states after the last step.
    std::vector<float> last_n(static_cast<std::size_t>(B) * S);
    NormalizeInto(state_rms, cfg.normalize_states, cur_state.data(), last_n.data(), B);
    const torch::Tensor last_v = Values(torch::from_blob(last_n.data(), {B, S}));
    ComputeGae(T, B, buf_rew.data(), buf_val.data(), last_v.data_ptr<float>(), buf_term.data(),
               buf_trunc.data(), buf_trunc_val.data(), static_cast<float>(cfg.gamma),
               static_cast<float>(cfg.gae_lambda), buf_adv.data(), buf_ret.data());
    st.mean_reward = reward_sum / (static_cast<double>(T) * B);
    if (st.episodes > 0) {
      st.episode_return = ret_sum / st.episodes;
      st.episode_length = len_sum / st.episodes;
      st.valid_triangulation_rate = valid_sum / st.episodes;
    }
  }

  // [T, B, ...] -> [L, K*B, ...] with chunk index k*B + b.
  torch::Tensor Chunk(const torch::Tensor& x) {
    const int64_t K = T / L;
    std::vector<int64_t> sizes = {K, L, B};
    for (int64_t d = 2; d < x.dim(); ++d) sizes.push_back(x.size(d));
    torch::Tensor y = x.reshape(sizes).transpose(0, 1);
    std::vector<int64_t> out = {L, K * B};
    for (int64_t d = 2; d < x.dim(); ++d) out.push_back(x.size(d));
    return y.reshape(out).contiguous();
  }

  void Optimize(UpdateStats& st) {
    if (cfg.value_normalization) ret_rms.Update(buf_ret.data(), static_cast<int64_t>(T) * B);
    double lr_frac = 1.0;
    if (cfg.lr_decay)
      lr_frac = std::max(0.0, 1.0 - static_cast<double>(updates) / cfg.total_updates);
    for (auto& g : actor_opt->param_groups())
      static_cast<torch::optim::AdamOptions&>(g.options()).lr(cfg.actor_lr * lr_frac);
    for (auto& g : critic_opt->param_groups())
      static_cast<torch::optim::AdamOptions&>(g.options()).lr(cfg.critic_lr * lr_frac);
    st.actor_lr = cfg.actor_lr * lr_frac;

    const int64_t K = T / L;
    const torch::Tensor obs = Chunk(Blob(buf_obs, {T, B, O})).to(device);
    const torch::Tensor state = Chunk(Blob(buf_state, {T, B, S})).to(device);
    const torch::Tensor act = Chunk(Blob(buf_act, {T, B, kActionDim})).to(device);
    const torch::Tensor logp_old = Chunk(Blob(buf_logp, {T, B})).to(device);
    const torch::Tensor start = Chunk(Blob(buf_start, {T, B})).to(device);
    const torch::Tensor adv_all = Chunk(Blob(buf_adv, {T, B})).to(device);
    torch::Tensor ret = Chunk(Blob(buf_ret, {T, B}));
    torch::Tensor val_old = Chunk(Blob(buf_val, {T, B}));
    if (cfg.value_normalization) {
      const float m = static_cast<float>(ret_rms.mean()[0]);
      const float s = ret_rms.StdFloat()[0];
      ret = (ret - m) / s;
      val_old = (val_old - m) / s;
    }
    ret = ret.to(device);
    val_old = val_old.to(device);
    torch::Tensor h0;
    if (H > 0) {
      h0 = Blob(buf_h, {K, L, B, H}).select(1, 0).reshape({K * B, H}).contiguous().to(device);
    } else {
      h0 = torch::zeros({K * B, 0}, torch::TensorOptions().device(device));
    }
    const int64_t chunks = K * B;
    const int M = cfg.num_minibatches;
    double pl = 0, vl = 0, ent = 0, kl = 0, cf = 0;
    int count = 0;
    for (int epoch = 0; epoch < cfg.num_epochs; ++epoch) {
      const torch::Tensor perm = torch::randperm(chunks, gen, torch::kLong);
      for (int m = 0; m < M; ++m) {
        const int64_t lo = chunks * m / M, hi = chunks * (m + 1) / M;
        const torch::Tensor idx = perm.slice(0, lo, hi).to(device);
        const torch::Tensor mean =
            actor->Sequence(obs.index_select(1, idx), start.index_select(1, idx),
                            h0.index_select(0, idx));
        const torch::Tensor logp = LogProb(act.index_select(1, idx), mean, actor->log_std);
        torch::Tensor adv = adv_all.index_select(1, idx);
        if (cfg.normalize_advantages) adv = (adv - adv.mean()) / (adv.std() + 1e-8);
        const torch::Tensor logp_old_mb = logp_old.index_select(1, idx);
        if (epoch == 0 && m == 0)
          st.initial_max_abs_log_ratio = (logp - logp_old_mb).abs().max().item<double>();
        const SurrogateOut s = Surrogate(logp, logp_old_mb, adv, cfg.clip_ratio);
        const torch::Tensor entropy = (0.5 + 0.5 * kLog2Pi + actor->log_std).sum();
        const torch::Tensor actor_loss = s.loss - cfg.entropy_coef * entropy;
        actor_opt->zero_grad();
        actor_loss.backward();
        torch::nn::utils::clip_grad_norm_(actor->parameters(), cfg.max_grad_norm);
        actor_opt->step();

        const torch::Tensor v = critic->forward(state.index_select(1, idx));
        const torch::Tensor target = ret.index_select(1, idx);
        torch::Tensor err = (v - target).pow(2);
        if (cfg.clip_value_loss) {
          const torch::Tensor vo = val_old.index_select(1, idx);
          const torch::Tensor vc = vo + (v - vo).clamp(-cfg.value_clip, cfg.value_clip);
          err = torch::max(err, (vc - target).pow(2));
        }
        const torch::Tensor value_loss = 0.5 * err.mean();
        critic_opt->zero_grad();
        (cfg.value_coef * value_loss).backward();
        torch::nn::utils::clip_grad_norm_(critic->parameters(), cfg.max_grad_norm);
        critic_opt->step();

        pl += s.loss.item<double>();
        vl += value_loss.item<double>();
        ent += entropy.item<double>();
        kl += s.approx_kl.item<double>();
        cf += s.clip_fraction.item<double>();
        ++count;
      }
    }
    st.policy_loss = pl / count;
    st.value_loss = vl / count;
    st.entropy = ent / count;
    st.approx_kl = kl / count;
    st.clip_fraction = cf / count;
  }

  UpdateStats RunUpdate() {
    const auto t0 = std::chrono::steady_clock::now();
    UpdateStats st;
    actor->train();
    critic->train();
    // Curriculum hook: the env counts vector steps (one Step of every env), we count env steps.
    env.SetGlobalStep(global_step / N);
    Collect(st);
    const auto t1 = std::chrono::steady_clock::now();
    st.rollout_seconds = std::chrono::duration<double>(t1 - t0).count();
    Optimize(st);
    ++updates;
    st.update = updates;
    st.global_step = global_step;
    st.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    st.fps = static_cast<double>(T) * N / std::max(st.seconds, 1e-9);
    return st;
  }

  void Save(const std::string& path) const {
    torch::serialize::OutputArchive ar;
    torch::serialize::OutputArchive a_ar, c_ar, ao_ar, co_ar;
    actor->save(a_ar);
    critic->save(c_ar);
    actor_opt->save(ao_ar);
    critic_opt->save(co_ar);
    ar.write("actor", a_ar);
    ar.write("critic", c_ar);
    ar.write("actor_optimizer", ao_ar);
    ar.write("critic_optimizer", co_ar);
    ar.write("config_yaml", c10::IValue(TrainConfigToYaml(cfg)));
    ar.write("counters", torch::tensor(std::vector<int64_t>{kCheckpointFormat, global_step, updates,
                                                            N, spec.num_agents, O, S},
                                       torch::kInt64));
    ar.write("obs_rms", DoublesTensor(obs_rms.Serialize()));
    ar.write("state_rms", DoublesTensor(state_rms.Serialize()));
    ar.write("ret_rms", DoublesTensor(ret_rms.Serialize()));
    ar.write("generator", gen.get_state());
    ar.write("cur_obs", VecTensor(cur_obs, torch::kFloat32));
    ar.write("cur_state", VecTensor(cur_state, torch::kFloat32));
    ar.write("cur_h", VecTensor(cur_h, torch::kFloat32));
    ar.write("cur_start", VecTensor(cur_start, torch::kFloat32));
    std::string env_bytes;
    const bool has_env = env.SaveState(&env_bytes);
    std::vector<std::uint8_t> eb(env_bytes.begin(), env_bytes.end());
    ar.write("env_state_valid", torch::tensor(std::vector<int64_t>{has_env ? 1 : 0}, torch::kInt64));
    ar.write("env_state", VecTensor(eb, torch::kUInt8));
    const std::string tmp = path + ".tmp";
    ar.save_to(tmp);
    if (std::rename(tmp.c_str(), path.c_str()) != 0)
      throw std::runtime_error("checkpoint: cannot rename " + tmp + " to " + path);
  }

  void Load(const std::string& path) {
    torch::serialize::InputArchive ar;
    ar.load_from(path);
    torch::Tensor counters;
    ar.read("counters", counters);
    const auto cnt = TensorDoubles(counters);
    if (cnt.size() != 7 || static_cast<int>(cnt[0]) != kCheckpointFormat)
      throw std::runtime_error("checkpoint " + path + ": unsupported checkpoint format");
    if (static_cast<int>(cnt[3]) != N || static_cast<int>(cnt[4]) != spec.num_agents ||
        static_cast<int>(cnt[5]) != O || static_cast<int>(cnt[6]) != S)
      throw std::runtime_error("checkpoint " + path + ": env spec differs (saved N=" +
                               std::to_string(static_cast<int>(cnt[3])) + " C=" +
                               std::to_string(static_cast<int>(cnt[4])) + " obs_dim=" +
                               std::to_string(static_cast<int>(cnt[5])) + " state_dim=" +
                               std::to_string(static_cast<int>(cnt[6])) + ")");
    c10::IValue yaml;
    ar.read("config_yaml", yaml);
    const TrainConfig saved = LoadTrainConfig(YAML::Load(yaml.toStringRef()));
    auto same = [&](const char* field, auto a, auto b) {
      if (a != b) throw std::runtime_error("checkpoint " + path + ": network shape field '" +
                                           field + "' differs from this trainer's config");
    };
    same("architecture", saved.architecture, cfg.architecture);
    same("activation", saved.activation, cfg.activation);
    same("encoder_width", saved.encoder_width, cfg.encoder_width);
    same("encoder_layers", saved.encoder_layers, cfg.encoder_layers);
    same("gru_hidden", saved.gru_hidden, cfg.gru_hidden);
    same("mlp_width", saved.mlp_width, cfg.mlp_width);
    same("mlp_layers", saved.mlp_layers, cfg.mlp_layers);
    same("critic_width", saved.critic_width, cfg.critic_width);
    same("critic_layers", saved.critic_layers, cfg.critic_layers);
    torch::serialize::InputArchive a_ar, c_ar, ao_ar, co_ar;
    ar.read("actor", a_ar);
    ar.read("critic", c_ar);
    ar.read("actor_optimizer", ao_ar);
    ar.read("critic_optimizer", co_ar);
    actor->load(a_ar);
    critic->load(c_ar);
    actor->to(device);
    critic->to(device);
    actor_opt->load(ao_ar);
    critic_opt->load(co_ar);
    global_step = static_cast<std::int64_t>(cnt[1]);
    updates = static_cast<std::int64_t>(cnt[2]);
    // InputArchive::read set_()s into a defined tensor: read each key into a fresh one.
    auto read = [&](const char* key) {
      torch::Tensor t;
      ar.read(key, t);
      return t;
    };
    obs_rms.Deserialize(TensorDoubles(read("obs_rms")));
    state_rms.Deserialize(TensorDoubles(read("state_rms")));
    ret_rms.Deserialize(TensorDoubles(read("ret_rms")));
    gen.set_state(read("generator"));
    const torch::Tensor valid = read("env_state_valid");
    const torch::Tensor env_state = read("env_state");
    bool restored = false;
    if (valid.item<int64_t>() == 1) {
      std::vector<std::uint8_t> eb(static_cast<std::size_t>(env_state.numel()));
      TensorToVec(env_state, eb, "env_state");
      restored = env.LoadState(std::string_view(reinterpret_cast<const char*>(eb.data()), eb.size()));
    }
    if (restored) {
      TensorToVec(read("cur_obs"), cur_obs, "cur_obs");
      TensorToVec(read("cur_state"), cur_state, "cur_state");
      TensorToVec(read("cur_h"), cur_h, "cur_h");
      TensorToVec(read("cur_start"), cur_start, "cur_start");
    } else {
      ResetEnvs(Rng::Derive(cfg.seed, static_cast<std::uint64_t>(updates))());
    }
  }

  void Forward(const float* obs, const float* h_in, int rows, float* mean_out, float* h_out) {
    torch::NoGradGuard guard;
    std::vector<float> obs_n(static_cast<std::size_t>(rows) * O);
    NormalizeInto(obs_rms, cfg.normalize_observations, obs, obs_n.data(), rows);
    std::vector<float> h(static_cast<std::size_t>(rows) * H, 0.0f);
    if (H > 0) std::copy(h_in, h_in + h.size(), h.begin());
    torch::Tensor h_new;
    const torch::Tensor mean =
        actor->Step(torch::from_blob(obs_n.data(), {rows, O}).to(device),
                    torch::from_blob(h.data(), {rows, H}).to(device), &h_new)
            .to(torch::kCPU)
            .contiguous();
    std::memcpy(mean_out, mean.data_ptr<float>(), sizeof(float) * rows * kActionDim);
    if (H > 0) {
      const torch::Tensor hc = h_new.to(torch::kCPU).contiguous();
      std::memcpy(h_out, hc.data_ptr<float>(), sizeof(float) * rows * H);
    }
  }

  agents::PolicyFile MakeFile() const {
    agents::PolicyFile f;
    f.architecture = cfg.architecture;
    f.activation = cfg.activation;
    f.obs_dim = O;
    f.action_dim = kActionDim;
    f.hidden_size = H;
    f.encoder_layers = static_cast<int>(actor->encoder.size());
    for (const auto& o : spec.obs_layout) f.obs_layout.push_back({o.name, o.dim});
    if (cfg.normalize_observations) {
      f.obs_mean = obs_rms.MeanFloat();
      f.obs_std = obs_rms.StdFloat();
      f.obs_clip = static_cast<float>(cfg.obs_clip);
    }
    f.config_hash = TrainConfigHash(cfg);
    f.policy_version = updates;
    auto add = [&](const std::string& name, const torch::Tensor& p) {
      agents::PolicyTensor t;
      t.name = name;
      for (auto s : p.sizes()) t.shape.push_back(s);
      t.data = Flatten({p});
      f.tensors.push_back(std::move(t));
    };
    for (std::size_t i = 0; i < actor->encoder.size(); ++i) {
      add("encoder." + std::to_string(i) + ".weight", actor->encoder[i]->weight);
      add("encoder." + std::to_string(i) + ".bias", actor->encoder[i]->bias);
    }
    if (actor->recurrent) {
      add("gru.weight_ih", actor->gru->weight_ih);
      add("gru.weight_hh", actor->gru->weight_hh);
      add("gru.bias_ih", actor->gru->bias_ih);
      add("gru.bias_hh", actor->gru->bias_hh);
    }
    add("head.weight", actor->head->weight);
    add("head.bias", actor->head->bias);
    add("log_std", actor->log_std);
    return f;
  }

  TrainConfig cfg;
  VecEnv& env;
  EnvSpec spec;
  torch::Device device{torch::kCPU};
  int N = 0, B = 0, O = 0, S = 0, T = 0, L = 0, H = 0;
  Actor actor{nullptr};
  Critic critic{nullptr};
  std::unique_ptr<torch::optim::Adam> actor_opt, critic_opt;
  at::Generator gen;
  RunningMeanStd obs_rms, state_rms, ret_rms;
  std::int64_t global_step = 0, updates = 0;
  // Carry-over between rollouts.
  std::vector<float> cur_obs, cur_state, cur_h, cur_start;
  // Env output scratch.
  std::vector<float> final_state, env_reward, env_actions;
  std::vector<std::uint8_t> env_term, env_trunc;
  std::vector<EpisodeInfo> env_episode;
  // Rollout [T, B, ...].
  std::vector<float> buf_obs, buf_state, buf_act, buf_logp, buf_val, buf_rew, buf_trunc_val,
      buf_start, buf_h, buf_adv, buf_ret;
  std::vector<std::uint8_t> buf_term, buf_trunc;
};

Trainer::Trainer(const TrainConfig& config, VecEnv& env)
    : impl_(std::make_unique<Impl>(config, env)) {}
Trainer::~Trainer() = default;
UpdateStats Trainer::RunUpdate() { return impl_->RunUpdate(); }
std::int64_t Trainer::global_step() const { return impl_->global_step; }
std::int64_t Trainer::num_updates() const { return impl_->updates; }
const TrainConfig& Trainer::config() const { return impl_->cfg; }
int Trainer::hidden_size() const { return impl_->H; }
void Trainer::SaveCheckpoint(const std::string& path) const { impl_->Save(path); }
void Trainer::LoadCheckpoint(const std::string& path) { impl_->Load(path); }

TrainConfig Trainer::ReadCheckpointConfig(const std::string& path) {
  torch::serialize::InputArchive ar;
  ar.load_from(path);
  c10::IValue yaml;
  ar.read("config_yaml", yaml);
  return LoadTrainConfig(YAML::Load(yaml.toStringRef()));
}

agents::PolicyFile Trainer::MakePolicyFile() const { return impl_->MakeFile(); }
void Trainer::ExportPolicy(const std::string& path) const {
  WritePolicyFile(impl_->MakeFile(), path);
}
std::vector<float> Trainer::ActorParameters() const {
  return Flatten(impl_->actor->parameters());
}
std::vector<float> Trainer::CriticParameters() const {
  return Flatten(impl_->critic->parameters());
}
void Trainer::ActorForward(const float* obs, const float* hidden_in, int rows, float* mean,
                           float* hidden_out) const {
  impl_->Forward(obs, hidden_in, rows, mean, hidden_out);
}

SurrogateTerms ClippedSurrogate(const std::vector<float>& logp_new,
                                const std::vector<float>& logp_old,
                                const std::vector<float>& advantages, double clip_ratio) {
  auto t = [](const std::vector<float>& v) {
    return torch::tensor(torch::ArrayRef<float>(v.data(), v.size()), torch::kFloat32);
  };
  const SurrogateOut o = Surrogate(t(logp_new), t(logp_old), t(advantages), clip_ratio);
  return {o.loss.item<double>(), o.clip_fraction.item<double>(), o.approx_kl.item<double>()};
}

}  // namespace datri::trainer
