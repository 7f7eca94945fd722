#include "trainer/core/trainer.h"

#include <ATen/Parallel.h>
#include <torch/torch.h>
#include <yaml-cpp/yaml.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <mutex>
#include <exception>
#include <stdexcept>
#include <thread>

#include <dlfcn.h>
#include <malloc.h>

#include "agents/core/base/config_error.h"
#include "agents/core/base/rng.h"
#include "trainer/core/gae.h"
#include "trainer/core/policy_writer.h"
#include "trainer/core/running_stats.h"

namespace datri::trainer {

void KeepFreedTensorMemory() {
  static std::once_flag once;
  std::call_once(once, [] {
    constexpr int kOneGiB = 1 << 30;
    // One arena for every thread: a thread's own arena is a heap of at most 64 MiB that mmaps
    // anything larger anew on every allocation and trims itself, so the concurrent critic's
    // thread paid page faults on each op (sys time 55 s of a 75 s benchmark at 4096 worlds).
    mallopt(M_ARENA_MAX, 1);
    mallopt(M_MMAP_THRESHOLD, kOneGiB);
    mallopt(M_TRIM_THRESHOLD, kOneGiB);
  });
}

void UseSingleThreadedBlas() {
  // OpenBLAS reads OPENBLAS_NUM_THREADS when it is loaded, before main() runs, so setting the
  // variable in the program is too late: without this call it ran every GEMM on one thread per
  // core, and its idle threads spun in sched_yield against the env and critic threads (half of
  // the process's CPU time was system time). Looked up at run time: a no-op with another BLAS.
  using SetThreads = void (*)(int);
  if (auto set = reinterpret_cast<SetThreads>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads")))
    set(1);
}

namespace {

constexpr double kLog2Pi = 1.8378770664093453;
constexpr int kCheckpointFormat = 1;
// Sample count given to the observation statistics of a loaded policy file (LoadActorFile).
constexpr double kLoadedObservationCount = 1e6;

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
    if (recurrent) x = GruSequence(x, starts, h0);
    return head->forward(x);
  }

  // The GRUCell's equations (torch's gate order r, z, n) unrolled over a chunk. The input
  // projection of all L steps is one matrix product instead of L small ones; only the
  // hidden-to-hidden product stays in the loop. ppo_test checks it against the rollout's
  // step-by-step GRUCell.
  torch::Tensor GruSequence(const torch::Tensor& x, const torch::Tensor& starts,
                            const torch::Tensor& h0) {
    const int64_t L = x.size(0);
    const std::vector<torch::Tensor> gi =
        torch::linear(x, gru->weight_ih, gru->bias_ih).unbind(0);
    const std::vector<torch::Tensor> keep = (1.0 - starts).unsqueeze(2).unbind(0);
    std::vector<torch::Tensor> outs;
    outs.reserve(static_cast<std::size_t>(L));
    torch::Tensor h = h0;
    for (int64_t t = 0; t < L; ++t) {
      h = h * keep[t];
      const std::vector<torch::Tensor> i = gi[t].chunk(3, 1);
      const std::vector<torch::Tensor> g = torch::linear(h, gru->weight_hh, gru->bias_hh).chunk(3, 1);
      const torch::Tensor r = torch::sigmoid(i[0] + g[0]);
      const torch::Tensor z = torch::sigmoid(i[1] + g[1]);
      const torch::Tensor n = torch::tanh(i[2] + r * g[2]);
      h = n + z * (h - n);
      outs.push_back(h);
    }
    return torch::stack(outs);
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

// Mean over the valid entries: mask undefined = every entry (plain mean), else 1/0 weights.
torch::Tensor MaskedMean(const torch::Tensor& x, const torch::Tensor& mask) {
  if (!mask.defined()) return x.mean();
  return (x * mask).sum() / mask.sum().clamp_min(1.0);
}

SurrogateOut Surrogate(const torch::Tensor& logp_new, const torch::Tensor& logp_old,
                       const torch::Tensor& adv, double clip, const torch::Tensor& mask = {}) {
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
  Impl(const TrainConfig& c, VecEnv* e, const EnvSpec& sp) : cfg(c), env(e), spec(sp) {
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
    KeepFreedTensorMemory();
    UseSingleThreadedBlas();
    torch::set_num_threads(cfg.num_threads);
    N = spec.num_envs;
    B = N * spec.num_agents;
    O = spec.obs_dim;
    S = spec.state_dim;
    T = cfg.rollout_length;
    L = cfg.sequence_length;
    const int chunks = (T / L) * B;
    if (env && cfg.num_minibatches > chunks)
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
    if (env) ResetEnvs(cfg.seed);
    if (env && cfg.imitation_updates > 0) {
      expert_actions.assign(static_cast<std::size_t>(B) * kActionDim, 0.0f);
      if (!env->ExpertActions(expert_actions.data()))
        throw ConfigError("trainer.imitation_updates",
                          "value " + std::to_string(cfg.imitation_updates) +
                              " needs an environment with an expert (VecEnv::ExpertActions); "
                              "this one has none, use 0");
    }
    if (cfg.expert_coef > 0.0) {
      buf_expert.assign(TB * kActionDim, 0.0f);
      if (!env || !env->ExpertActions(buf_expert.data()))
        throw ConfigError("trainer.expert_coef",
                          "value " + std::to_string(cfg.expert_coef) +
                              " needs an environment with an expert (VecEnv::ExpertActions); " +
                              (env ? "this one has none" : "online training has none") +
                              ", use 0");
    }
  }

  // Projection onto log_std <= max_log_std (TrainConfig::max_log_std says why).
  void BoundLogStd() {
    torch::NoGradGuard guard;
    actor->log_std.clamp_max_(cfg.max_log_std);
  }

  // One optimiser step of the actor from its accumulated gradients, staying inside the bound.
  void StepActor() {
    torch::nn::utils::clip_grad_norm_(actor->parameters(), cfg.max_grad_norm);
    actor_opt->step();
    BoundLogStd();
  }

  void ResetEnvs(std::uint64_t seed) {
    env->Reset(seed, cur_obs.data(), cur_state.data());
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

  // Imitation (expert_prob >= 0): buf_act holds the expert's actions (the regression targets)
  // and each agent-step executes the expert's action with probability expert_prob, else the
  // actor's mean; PPO (expert_prob < 0): sampled actions, executed and stored.
  void Collect(UpdateStats& st, double expert_prob = -1.0) {
    const bool imitate = expert_prob >= 0.0;
    torch::NoGradGuard guard;
    const torch::Tensor std_dev = torch::exp(actor->log_std.detach()).to(torch::kCPU);
    double reward_sum = 0.0;
    double ret_sum = 0.0, len_sum = 0.0, valid_sum = 0.0;
    std::vector<float> fs_norm(static_cast<std::size_t>(B) * S);
    for (int t = 0; t < T; ++t) {
      float* obs_n = &buf_obs[static_cast<std::size_t>(t) * B * O];
      float* state_n = &buf_state[static_cast<std::size_t>(t) * B * S];
      // A critic warm-up leaves the actor's behaviour as it was, its input scaling included.
      if (cfg.normalize_observations && !InCriticWarmup()) obs_rms.Update(cur_obs.data(), B);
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
      if (imitate) {
        ChooseImitationActions(mean, expert_prob, t);
      } else if (cfg.expert_coef > 0.0) {
        env->ExpertActions(&buf_expert[static_cast<std::size_t>(t) * B * kActionDim]);
      }

      StepOutput out;
      out.obs = cur_obs.data();
      out.state = cur_state.data();
      out.reward = env_reward.data();
      out.terminated = env_term.data();
      out.truncated = env_trunc.data();
      out.final_state = final_state.data();
      out.episode = env_episode.data();
      env->Step(env_actions.data(), out);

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

  // Stores the expert's actions as step t's targets and executes, per agent, the expert's action
  // with probability expert_prob or the actor's (clipped) mean.
  void ChooseImitationActions(const torch::Tensor& mean, double expert_prob, int t) {
    env->ExpertActions(expert_actions.data());
    std::memcpy(&buf_act[static_cast<std::size_t>(t) * B * kActionDim], expert_actions.data(),
                sizeof(float) * B * kActionDim);
    const torch::Tensor m = mean.contiguous();
    const float* mp = m.data_ptr<float>();
    const torch::Tensor u = torch::rand({B}, gen);
    const float* up = u.data_ptr<float>();
    for (int b = 0; b < B; ++b) {
      const bool expert = up[b] < expert_prob;
      for (int k = 0; k < kActionDim; ++k) {
        const std::size_t i = static_cast<std::size_t>(b) * kActionDim + k;
        env_actions[i] = expert ? expert_actions[i] : std::clamp(mp[i], -1.0f, 1.0f);
      }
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

  // Chunks of one update on the CPU: [L, C, ...] (h0 [C, H]); ret and val_old in return units.
  // mask [L, C] marks valid steps (undefined: all valid, the rollout case).
  // expert [L, C, 7]: the expert's actions for the expert term (undefined: no expert term).
  struct Batch {
    torch::Tensor obs, state, act, logp_old, start, adv, ret, val_old, h0, mask, expert;
  };

  // The rollout buffers as a batch (chunk index k*B + b).
  void Optimize(UpdateStats& st, bool imitate = false) {
    if (cfg.value_normalization) ret_rms.Update(buf_ret.data(), static_cast<int64_t>(T) * B);
    const int64_t K = T / L;
    Batch b;
    b.obs = Chunk(Blob(buf_obs, {T, B, O}));
    b.state = Chunk(Blob(buf_state, {T, B, S}));
    b.act = Chunk(Blob(buf_act, {T, B, kActionDim}));
    b.logp_old = Chunk(Blob(buf_logp, {T, B}));
    b.start = Chunk(Blob(buf_start, {T, B}));
    b.adv = Chunk(Blob(buf_adv, {T, B}));
    b.ret = Chunk(Blob(buf_ret, {T, B}));
    b.val_old = Chunk(Blob(buf_val, {T, B}));
    if (H > 0) b.h0 = Blob(buf_h, {K, L, B, H}).select(1, 0).reshape({K * B, H}).contiguous();
    if (!imitate && cfg.expert_coef > 0.0) b.expert = Chunk(Blob(buf_expert, {T, B, kActionDim}));
    OptimizeBatch(b, cfg.num_minibatches, st, imitate);
  }

  // PPO epochs over a batch of chunks (shared by RunUpdate and UpdateFromSequences). With
  // imitate, the actor's loss is the masked squared error of its mean to b.act (the expert's
  // actions) summed over the action dimensions; the critic's loss is unchanged.
  void OptimizeBatch(const Batch& b, int num_minibatches, UpdateStats& st, bool imitate = false) {
    double lr_frac = 1.0;
    if (cfg.lr_decay)
      lr_frac = std::max(0.0, 1.0 - static_cast<double>(updates) / cfg.total_updates);
    for (auto& g : actor_opt->param_groups())
      static_cast<torch::optim::AdamOptions&>(g.options()).lr(cfg.actor_lr * lr_frac);
    for (auto& g : critic_opt->param_groups())
      static_cast<torch::optim::AdamOptions&>(g.options()).lr(cfg.critic_lr * lr_frac);
    st.actor_lr = cfg.actor_lr * lr_frac;

    const torch::Tensor obs = b.obs.to(device);
    const torch::Tensor state = b.state.to(device);
    const torch::Tensor act = b.act.to(device);
    const torch::Tensor logp_old = b.logp_old.to(device);
    const torch::Tensor start = b.start.to(device);
    const torch::Tensor adv_all = b.adv.to(device);
    const bool expert_term = b.expert.defined();  // Optimize leaves it undefined when imitating
    const torch::Tensor expert_all = expert_term ? b.expert.to(device) : torch::Tensor();
    const bool masked = b.mask.defined();
    const torch::Tensor mask_all = masked ? b.mask.to(device) : torch::Tensor();
    torch::Tensor ret = b.ret;
    torch::Tensor val_old = b.val_old;
    if (cfg.value_normalization) {
      const float m = static_cast<float>(ret_rms.mean()[0]);
      const float s = ret_rms.StdFloat()[0];
      ret = (ret - m) / s;
      val_old = (val_old - m) / s;
    }
    ret = ret.to(device);
    val_old = val_old.to(device);
    const int64_t chunks = obs.size(1);
    torch::Tensor h0;
    if (H > 0) {
      h0 = b.h0.to(device);
    } else {
      h0 = torch::zeros({chunks, 0}, torch::TensorOptions().device(device));
    }
    const int M = num_minibatches;
    const int epochs = imitate ? cfg.imitation_epochs : cfg.num_epochs;
    // Every epoch's minibatches, drawn up front in the order the sequential loop drew them.
    std::vector<torch::Tensor> minibatches;
    for (int epoch = 0; epoch < epochs; ++epoch) {
      const torch::Tensor perm = torch::randperm(chunks, gen, torch::kLong);
      for (int m = 0; m < M; ++m) {
        const int64_t lo = chunks * m / M, hi = chunks * (m + 1) / M;
        minibatches.push_back(perm.slice(0, lo, hi).to(device));
      }
    }
    // The critic's steps depend on the minibatches only, not on the actor's: they run on
    // their own thread (cfg.concurrent_critic) while the actor's loop below runs on this one.
    double vl = 0;
    const auto critic_pass = [&] {
      for (const torch::Tensor& idx : minibatches) {
        const torch::Tensor mask = masked ? mask_all.index_select(1, idx) : torch::Tensor();
        vl += TimedCriticStep(state, ret, val_old, idx, mask, st);
      }
    };
    std::exception_ptr critic_error;
    std::thread critic_thread;
    if (cfg.concurrent_critic) {
      critic_thread = std::thread([&] {
        try {
          at::init_num_threads();  // this thread's intra-op threads: the configured number
          critic_pass();
        } catch (...) {
          critic_error = std::current_exception();
        }
      });
    } else {
      critic_pass();
    }
    // Joins the critic's thread on every way out of the actor's loop, exceptions included.
    struct Join {
      std::thread& t;
      ~Join() {
        if (t.joinable()) t.join();
      }
    } join{critic_thread};

    const auto actor_t0 = std::chrono::steady_clock::now();
    double pl = 0, ent = 0, kl = 0, cf = 0, xl = 0;
    int count = 0;
    for (int epoch = 0; epoch < epochs; ++epoch) {
      for (int m = 0; m < M; ++m) {
        const torch::Tensor& idx = minibatches[static_cast<std::size_t>(epoch * M + m)];
        if (st.critic_only) {
          ent += (0.5 + 0.5 * kLog2Pi + actor->log_std).sum().item<double>();
          ++count;
          continue;
        }
        const torch::Tensor mean =
            actor->Sequence(obs.index_select(1, idx), start.index_select(1, idx),
                            h0.index_select(0, idx));
        const torch::Tensor entropy = (0.5 + 0.5 * kLog2Pi + actor->log_std).sum();
        const torch::Tensor mask = masked ? mask_all.index_select(1, idx) : torch::Tensor();
        if (imitate) {
          const torch::Tensor bc = MaskedMean(ImitationError(mean, act.index_select(1, idx)), mask);
          actor_opt->zero_grad();
          bc.backward();
          StepActor();
          pl += bc.item<double>();
          ent += entropy.item<double>();
          ++count;
          continue;
        }
        const torch::Tensor logp = LogProb(act.index_select(1, idx), mean, actor->log_std);
        torch::Tensor adv = adv_all.index_select(1, idx);
        if (cfg.normalize_advantages) {
          if (masked) {
            const torch::Tensor n = mask.sum();
            const torch::Tensor mu = (adv * mask).sum() / n.clamp_min(1.0);
            const torch::Tensor var = ((adv - mu) * mask).pow(2).sum() / (n - 1.0).clamp_min(1.0);
            adv = (adv - mu) / (var.sqrt() + 1e-8) * mask;
          } else {
            adv = (adv - adv.mean()) / (adv.std() + 1e-8);
          }
        }
        const torch::Tensor logp_old_mb = logp_old.index_select(1, idx);
        if (epoch == 0 && m == 0) {
          torch::Tensor d = (logp - logp_old_mb).abs();
          if (masked) d = d * mask;
          st.initial_max_abs_log_ratio = d.max().item<double>();
        }
        const SurrogateOut s = Surrogate(logp, logp_old_mb, adv, cfg.clip_ratio, mask);
        torch::Tensor actor_loss = s.loss - cfg.entropy_coef * entropy;
        if (expert_term) {
          const torch::Tensor e =
              MaskedMean(ImitationError(mean, expert_all.index_select(1, idx)), mask);
          actor_loss = actor_loss + cfg.expert_coef * e;
          xl += e.item<double>();
        }
        actor_opt->zero_grad();
        actor_loss.backward();
        StepActor();

        pl += s.loss.item<double>();
        ent += entropy.item<double>();
        kl += s.approx_kl.item<double>();
        cf += s.clip_fraction.item<double>();
        ++count;
      }
    }
    st.actor_seconds +=
        std::chrono::duration<double>(std::chrono::steady_clock::now() - actor_t0).count();
    if (critic_thread.joinable()) critic_thread.join();
    if (critic_error) std::rethrow_exception(critic_error);
    st.policy_loss = pl / count;
    st.value_loss = vl / count;
    st.entropy = ent / count;
    st.approx_kl = kl / count;
    st.clip_fraction = cf / count;
    st.expert_loss = xl / count;
  }

  // Squared error of the actor's mean to the expert's action, summed over the action dims. An
  // expert action at the bound (+-1) is met by any mean beyond it (the env clips), so that side
  // costs nothing: the capacity goes to the actions that matter, not to matching a saturation.
  static torch::Tensor ImitationError(const torch::Tensor& mean, const torch::Tensor& target) {
    torch::Tensor e = mean - target;
    const torch::Tensor past = ((target >= 1.0f - 1e-6f) & (e > 0)) | ((target <= -1.0f + 1e-6f) & (e < 0));
    e = torch::where(past, torch::zeros_like(e), e);
    return e.pow(2).sum(-1);
  }

  double TimedCriticStep(const torch::Tensor& state, const torch::Tensor& ret,
                         const torch::Tensor& val_old, const torch::Tensor& idx,
                         const torch::Tensor& mask, UpdateStats& st) {
    const auto t0 = std::chrono::steady_clock::now();
    const double loss = CriticStep(state, ret, val_old, idx, mask);
    st.critic_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return loss;
  }

  // One optimiser step of the critic on the chunks idx (normalised units); returns its loss.
  double CriticStep(const torch::Tensor& state, const torch::Tensor& ret,
                    const torch::Tensor& val_old, const torch::Tensor& idx,
                    const torch::Tensor& mask) {
    const torch::Tensor v = critic->forward(state.index_select(1, idx));
    const torch::Tensor target = ret.index_select(1, idx);
    torch::Tensor err = (v - target).pow(2);
    if (cfg.clip_value_loss) {
      const torch::Tensor vo = val_old.index_select(1, idx);
      const torch::Tensor vc = vo + (v - vo).clamp(-cfg.value_clip, cfg.value_clip);
      err = torch::max(err, (vc - target).pow(2));
    }
    const torch::Tensor value_loss = 0.5 * MaskedMean(err, mask);
    critic_opt->zero_grad();
    (cfg.value_coef * value_loss).backward();
    torch::nn::utils::clip_grad_norm_(critic->parameters(), cfg.max_grad_norm);
    critic_opt->step();
    return value_loss.item<double>();
  }

  UpdateStats RunUpdate() {
    const auto t0 = std::chrono::steady_clock::now();
    UpdateStats st;
    actor->train();
    critic->train();
    // Curriculum hook: the env counts vector steps (one Step of every env), we count env steps.
    if (!env) throw std::logic_error("Trainer::RunUpdate: this trainer has no env");
    env->SetGlobalStep(global_step / N);
    st.imitation = updates < cfg.imitation_updates;
    const double expert_prob =
        st.imitation ? cfg.imitation_expert_mix *
                           (1.0 - static_cast<double>(updates) / cfg.imitation_updates)
                     : -1.0;
    st.critic_only = InCriticWarmup();
    Collect(st, expert_prob);
    const auto t1 = std::chrono::steady_clock::now();
    st.rollout_seconds = std::chrono::duration<double>(t1 - t0).count();
    Optimize(st, st.imitation);
    ++updates;
    ++process_updates;
    st.update = updates;
    st.global_step = global_step;
    st.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    st.fps = static_cast<double>(T) * N / std::max(st.seconds, 1e-9);
    return st;
  }

  UpdateStats UpdateFromSequences(const std::vector<AgentSequence>& seqs,
                                  std::vector<SequenceTargets>* targets) {
    const auto t0 = std::chrono::steady_clock::now();
    if (seqs.empty()) throw std::invalid_argument("UpdateFromSequences: no sequences");
    const int Q = static_cast<int>(seqs.size());
    std::vector<int> len(Q);
    int max_len = 0;
    std::int64_t total = 0;
    for (int q = 0; q < Q; ++q) {
      const AgentSequence& a = seqs[q];
      const std::size_t n = a.log_probs.size();
      auto bad = [&](const char* what) {
        throw std::invalid_argument("UpdateFromSequences: sequence " + std::to_string(q) + ": " +
                                    what);
      };
      if (n == 0) bad("empty");
      if (a.obs.size() != n * O) bad("obs size is not steps x obs_dim");
      if (a.actions.size() != n * kActionDim) bad("actions size is not steps x 7");
      if (a.rewards.size() != n) bad("rewards size is not steps");
      if (a.states.size() != n * S) bad("states size is not steps x state_dim");
      if (!a.final_state.empty() && a.final_state.size() != static_cast<std::size_t>(S))
        bad("final_state size is not state_dim");
      len[q] = static_cast<int>(n);
      max_len = std::max(max_len, len[q]);
      total += len[q];
    }
    UpdateStats st;
    actor->train();
    critic->train();
    torch::NoGradGuard no_grad;
    // States: update the running statistics, then normalise (as Collect does per step).
    std::vector<float> states_n(static_cast<std::size_t>(total) * S);
    std::vector<float> final_n(static_cast<std::size_t>(Q) * S);
    {
      std::vector<float> raw(states_n.size()), fin(final_n.size());
      std::size_t off = 0;
      for (int q = 0; q < Q; ++q) {
        std::copy(seqs[q].states.begin(), seqs[q].states.end(), raw.begin() + off);
        off += seqs[q].states.size();
        const std::vector<float>& f = seqs[q].final_state;
        if (!f.empty()) std::copy(f.begin(), f.end(), fin.begin() + static_cast<long>(q) * S);
        else std::copy(seqs[q].states.end() - S, seqs[q].states.end(), fin.begin() + static_cast<long>(q) * S);
      }
      if (cfg.normalize_states) state_rms.Update(raw.data(), total);
      NormalizeInto(state_rms, cfg.normalize_states, raw.data(), states_n.data(),
                    static_cast<int>(total));
      NormalizeInto(state_rms, cfg.normalize_states, fin.data(), final_n.data(), Q);
    }
    // Observations: frozen normalisation (the deployed agents' statistics).
    std::vector<float> obs_n(static_cast<std::size_t>(total) * O);
    {
      std::size_t off = 0;
      for (int q = 0; q < Q; ++q) {
        NormalizeInto(obs_rms, cfg.normalize_observations, seqs[q].obs.data(), &obs_n[off], len[q]);
        off += static_cast<std::size_t>(len[q]) * O;
      }
    }
    // Time-major padded views [max_len, Q, ...] to run the actor over every sequence at once
    // from zero hidden states; keep each step's input hidden state and the log-probabilities.
    const torch::Tensor log_std = actor->log_std.detach().to(torch::kCPU);
    std::vector<float> pad_obs(static_cast<std::size_t>(max_len) * Q * O, 0.0f);
    std::vector<float> pad_act(static_cast<std::size_t>(max_len) * Q * kActionDim, 0.0f);
    std::vector<std::int64_t> offset(Q, 0);
    for (int q = 1; q < Q; ++q) offset[q] = offset[q - 1] + len[q - 1];
    for (int q = 0; q < Q; ++q)
      for (int t = 0; t < len[q]; ++t) {
        std::memcpy(&pad_obs[(static_cast<std::size_t>(t) * Q + q) * O],
                    &obs_n[static_cast<std::size_t>(offset[q] + t) * O], sizeof(float) * O);
        std::memcpy(&pad_act[(static_cast<std::size_t>(t) * Q + q) * kActionDim],
                    &seqs[q].actions[static_cast<std::size_t>(t) * kActionDim],
                    sizeof(float) * kActionDim);
      }
    std::vector<float> seq_h(static_cast<std::size_t>(total) * H, 0.0f);  // input hidden per step
    std::vector<float> seq_logp(static_cast<std::size_t>(total), 0.0f);
    {
      torch::Tensor h = torch::zeros({Q, H}, torch::TensorOptions().device(device));
      for (int t = 0; t < max_len; ++t) {
        const torch::Tensor o_t =
            torch::from_blob(&pad_obs[static_cast<std::size_t>(t) * Q * O], {Q, O}).to(device);
        if (H > 0) {
          const torch::Tensor hc = h.to(torch::kCPU).contiguous();
          for (int q = 0; q < Q; ++q)
            if (t < len[q])
              std::memcpy(&seq_h[static_cast<std::size_t>(offset[q] + t) * H],
                          hc.data_ptr<float>() + static_cast<std::size_t>(q) * H, sizeof(float) * H);
        }
        torch::Tensor h_new;
        const torch::Tensor mean = actor->Step(o_t, h, &h_new).to(torch::kCPU);
        const torch::Tensor a_t =
            torch::from_blob(&pad_act[static_cast<std::size_t>(t) * Q * kActionDim], {Q, kActionDim});
        const torch::Tensor lp = LogProb(a_t, mean, log_std).contiguous();
        for (int q = 0; q < Q; ++q)
          if (t < len[q]) seq_logp[static_cast<std::size_t>(offset[q] + t)] = lp.data_ptr<float>()[q];
        if (H > 0) h = h_new;
      }
    }
    // Values, GAE per sequence.
    const torch::Tensor v_all = Values(torch::from_blob(states_n.data(), {total, S}));
    const torch::Tensor v_fin = Values(torch::from_blob(final_n.data(), {Q, S}));
    std::vector<float> val(v_all.data_ptr<float>(), v_all.data_ptr<float>() + total);
    std::vector<float> adv(static_cast<std::size_t>(total)), ret(static_cast<std::size_t>(total));
    double reward_sum = 0.0, ret_sum = 0.0, len_sum = 0.0;
    double max_lr = 0.0;
    if (targets) targets->assign(static_cast<std::size_t>(Q), SequenceTargets{});
    for (int q = 0; q < Q; ++q) {
      const AgentSequence& a = seqs[q];
      const int n = len[q];
      const std::size_t o = static_cast<std::size_t>(offset[q]);
      std::vector<std::uint8_t> term(static_cast<std::size_t>(n), 0), trunc(static_cast<std::size_t>(n), 0);
      std::vector<float> trunc_v(static_cast<std::size_t>(n), 0.0f);
      const float boot = a.terminated ? 0.0f : v_fin.data_ptr<float>()[q];
      float last_v = boot;
      if (a.terminated) term[n - 1] = 1;
      else if (a.truncated) {
        trunc[n - 1] = 1;
        trunc_v[n - 1] = boot;
      }
      ComputeGae(n, 1, a.rewards.data(), &val[o], &last_v, term.data(), trunc.data(), trunc_v.data(),
                 static_cast<float>(cfg.gamma), static_cast<float>(cfg.gae_lambda), &adv[o], &ret[o]);
      double r = 0.0;
      for (float x : a.rewards) r += x;
      reward_sum += r;
      if (a.terminated || a.truncated) {
        ++st.episodes;
        ret_sum += r;
        len_sum += n;
      }
      if (a.starts_episode)
        for (int t = 0; t < n; ++t)
          max_lr = std::max(max_lr, static_cast<double>(std::abs(seq_logp[o + t] - a.log_probs[t])));
      if (targets) {
        SequenceTargets& tg = (*targets)[q];
        tg.values.assign(val.begin() + static_cast<long>(o), val.begin() + static_cast<long>(o) + n);
        tg.advantages.assign(adv.begin() + static_cast<long>(o), adv.begin() + static_cast<long>(o) + n);
        tg.returns.assign(ret.begin() + static_cast<long>(o), ret.begin() + static_cast<long>(o) + n);
        tg.log_probs.assign(seq_logp.begin() + static_cast<long>(o),
                            seq_logp.begin() + static_cast<long>(o) + n);
        tg.bootstrap_value = boot;
      }
    }
    st.sequence_max_abs_log_ratio = max_lr;
    st.mean_reward = reward_sum / static_cast<double>(total);
    if (st.episodes > 0) {
      st.episode_return = ret_sum / st.episodes;
      st.episode_length = len_sum / st.episodes;
    }
    if (cfg.value_normalization) ret_rms.Update(ret.data(), total);

    // Chunks of L steps per sequence (the last one padded and masked).
    std::vector<int> chunk_seq, chunk_t0;
    for (int q = 0; q < Q; ++q)
      for (int t = 0; t < len[q]; t += L) {
        chunk_seq.push_back(q);
        chunk_t0.push_back(t);
      }
    const int Cn = static_cast<int>(chunk_seq.size());
    auto zeros = [&](std::vector<int64_t> sizes) { return torch::zeros(sizes, torch::kFloat32); };
    Batch b;
    b.obs = zeros({L, Cn, O});
    b.state = zeros({L, Cn, S});
    b.act = zeros({L, Cn, kActionDim});
    b.logp_old = zeros({L, Cn});
    b.start = zeros({L, Cn});
    b.adv = zeros({L, Cn});
    b.ret = zeros({L, Cn});
    b.val_old = zeros({L, Cn});
    b.mask = zeros({L, Cn});
    b.h0 = zeros({Cn, H});
    float* p_obs = b.obs.data_ptr<float>();
    float* p_state = b.state.data_ptr<float>();
    float* p_act = b.act.data_ptr<float>();
    float* p_logp = b.logp_old.data_ptr<float>();
    float* p_start = b.start.data_ptr<float>();
    float* p_adv = b.adv.data_ptr<float>();
    float* p_ret = b.ret.data_ptr<float>();
    float* p_val = b.val_old.data_ptr<float>();
    float* p_mask = b.mask.data_ptr<float>();
    float* p_h0 = b.h0.data_ptr<float>();
    for (int c = 0; c < Cn; ++c) {
      const int q = chunk_seq[c], t0 = chunk_t0[c];
      const std::size_t o = static_cast<std::size_t>(offset[q]);
      if (H > 0)
        std::memcpy(p_h0 + static_cast<std::size_t>(c) * H, &seq_h[(o + t0) * H], sizeof(float) * H);
      for (int l = 0; l < L && t0 + l < len[q]; ++l) {
        const std::size_t i = o + t0 + l;          // step in the flat arrays
        const std::size_t j = static_cast<std::size_t>(l) * Cn + c;  // entry in the batch
        std::memcpy(p_obs + j * O, &obs_n[i * O], sizeof(float) * O);
        std::memcpy(p_state + j * S, &states_n[i * S], sizeof(float) * S);
        std::memcpy(p_act + j * kActionDim, &seqs[q].actions[static_cast<std::size_t>(t0 + l) * kActionDim],
                    sizeof(float) * kActionDim);
        p_logp[j] = seqs[q].log_probs[static_cast<std::size_t>(t0 + l)];
        p_start[j] = (t0 + l == 0) ? 1.0f : 0.0f;
        p_adv[j] = adv[i];
        p_ret[j] = ret[i];
        p_val[j] = val[i];
        p_mask[j] = 1.0f;
      }
    }
    {
      // OptimizeBatch needs gradients.
      at::AutoGradMode grad(true);
      st.critic_only = InCriticWarmup();
      OptimizeBatch(b, std::min(cfg.num_minibatches, Cn), st);
    }
    global_step += total / std::max(1, spec.num_agents);
    ++updates;
    ++process_updates;
    st.update = updates;
    st.global_step = global_step;
    st.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    st.fps = static_cast<double>(total) / std::max(1, spec.num_agents) / std::max(st.seconds, 1e-9);
    return st;
  }

  void LoadActorFile(const agents::PolicyFile& f) {
    auto fail = [&](const std::string& what) {
      throw std::runtime_error("LoadActor: policy file " + what);
    };
    if (f.architecture != cfg.architecture) fail("architecture differs from the trainer's");
    if (f.activation != cfg.activation) fail("activation differs from the trainer's");
    if (f.obs_dim != O) fail("obs_dim " + std::to_string(f.obs_dim) + " != " + std::to_string(O));
    if (f.hidden_size != H) fail("hidden_size differs from the trainer's");
    if (f.encoder_layers != static_cast<int>(actor->encoder.size()))
      fail("encoder_layers differs from the trainer's");
    const agents::PolicyFile mine = MakeFile();
    torch::NoGradGuard guard;
    auto params = ActorParamsByName();
    for (const auto& t : mine.tensors) {
      const agents::PolicyTensor& src = f.Tensor(t.name);
      if (src.shape != t.shape) fail("tensor " + t.name + " has another shape");
      torch::Tensor& dst = *params.at(t.name);
      const torch::Tensor v =
          torch::from_blob(const_cast<float*>(src.data.data()), dst.sizes(), torch::kFloat32);
      dst.copy_(v.to(dst.device()));
    }
    if (cfg.normalize_observations) {
      std::vector<double> ser(static_cast<std::size_t>(1 + 2 * O));
      // The file keeps no sample count. With a count of one, the first rollout of a fine-tuning
      // run (every world at its first step) would replace the statistics the actor was trained
      // with; this weight lets them move over some thirty updates of 256 worlds instead.
      ser[0] = kLoadedObservationCount;
      for (int i = 0; i < O; ++i) {
        const double mu = f.obs_mean.empty() ? 0.0 : f.obs_mean[i];
        const double sd = f.obs_mean.empty() ? 1.0 : f.obs_std[i];
        ser[1 + i] = mu;
        ser[1 + O + i] = std::max(sd * sd - 1e-8, 0.0);
      }
      obs_rms.Deserialize(ser);
    } else if (!f.obs_mean.empty()) {
      fail("has observation normalisation but the trainer's normalize_observations is off");
    }
    BoundLogStd();
    updates = f.policy_version;
  }

  std::map<std::string, torch::Tensor*> ActorParamsByName() {
    std::map<std::string, torch::Tensor*> m;
    for (std::size_t i = 0; i < actor->encoder.size(); ++i) {
      m["encoder." + std::to_string(i) + ".weight"] = &actor->encoder[i]->weight;
      m["encoder." + std::to_string(i) + ".bias"] = &actor->encoder[i]->bias;
    }
    if (actor->recurrent) {
      m["gru.weight_ih"] = &actor->gru->weight_ih;
      m["gru.weight_hh"] = &actor->gru->weight_hh;
      m["gru.bias_ih"] = &actor->gru->bias_ih;
      m["gru.bias_hh"] = &actor->gru->bias_hh;
    }
    m["head.weight"] = &actor->head->weight;
    m["head.bias"] = &actor->head->bias;
    m["log_std"] = &actor->log_std;
    return m;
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
    const bool has_env = env && env->SaveState(&env_bytes);
    std::vector<std::uint8_t> eb(env_bytes.begin(), env_bytes.end());
    ar.write("env_state_valid", torch::tensor(std::vector<int64_t>{has_env ? 1 : 0}, torch::kInt64));
    ar.write("env_state", VecTensor(eb, torch::kUInt8));
    const std::string tmp = path + ".tmp";
    ar.save_to(tmp);
    if (std::rename(tmp.c_str(), path.c_str()) != 0)
      throw std::runtime_error("checkpoint: cannot rename " + tmp + " to " + path);
  }

  bool Load(const std::string& path) {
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
    BoundLogStd();  // a resumed run may bound the noise more tightly than the saved one did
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
      restored = env && env->LoadState(std::string_view(reinterpret_cast<const char*>(eb.data()), eb.size()));
    }
    if (restored) {
      TensorToVec(read("cur_obs"), cur_obs, "cur_obs");
      TensorToVec(read("cur_state"), cur_state, "cur_state");
      TensorToVec(read("cur_h"), cur_h, "cur_h");
      TensorToVec(read("cur_start"), cur_start, "cur_start");
    } else if (env) {
      ResetEnvs(Rng::Derive(cfg.seed, static_cast<std::uint64_t>(updates))());
    }
    return restored;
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
  VecEnv* env = nullptr;  // null: fed by UpdateFromSequences only
  EnvSpec spec;
  torch::Device device{torch::kCPU};
  int N = 0, B = 0, O = 0, S = 0, T = 0, L = 0, H = 0;
  Actor actor{nullptr};
  Critic critic{nullptr};
  std::unique_ptr<torch::optim::Adam> actor_opt, critic_opt;
  at::Generator gen;
  RunningMeanStd obs_rms, state_rms, ret_rms;
  std::int64_t global_step = 0, updates = 0;
  std::int64_t process_updates = 0;  // updates since this trainer was made (not checkpointed)
  bool InCriticWarmup() const { return process_updates < cfg.critic_warmup_updates; }
  // Carry-over between rollouts.
  std::vector<float> cur_obs, cur_state, cur_h, cur_start;
  // Env output scratch.
  std::vector<float> final_state, env_reward, env_actions;
  std::vector<float> expert_actions;  // [B*7], imitation targets of the current step
  std::vector<float> buf_expert;      // [T*B*7], the expert term's targets (expert_coef > 0)
  std::vector<std::uint8_t> env_term, env_trunc;
  std::vector<EpisodeInfo> env_episode;
  // Rollout [T, B, ...].
  std::vector<float> buf_obs, buf_state, buf_act, buf_logp, buf_val, buf_rew, buf_trunc_val,
      buf_start, buf_h, buf_adv, buf_ret;
  std::vector<std::uint8_t> buf_term, buf_trunc;
};

Trainer::Trainer(const TrainConfig& config, VecEnv& env)
    : impl_(std::make_unique<Impl>(config, &env, env.Spec())) {}
Trainer::Trainer(const TrainConfig& config, const EnvSpec& spec)
    : impl_(std::make_unique<Impl>(config, nullptr, spec)) {}
Trainer::~Trainer() = default;
UpdateStats Trainer::RunUpdate() { return impl_->RunUpdate(); }
UpdateStats Trainer::UpdateFromSequences(const std::vector<AgentSequence>& sequences,
                                         std::vector<SequenceTargets>* targets) {
  return impl_->UpdateFromSequences(sequences, targets);
}
void Trainer::LoadActor(const agents::PolicyFile& file) { impl_->LoadActorFile(file); }
std::int64_t Trainer::global_step() const { return impl_->global_step; }
std::int64_t Trainer::num_updates() const { return impl_->updates; }
const TrainConfig& Trainer::config() const { return impl_->cfg; }
int Trainer::hidden_size() const { return impl_->H; }
void Trainer::SaveCheckpoint(const std::string& path) const { impl_->Save(path); }
bool Trainer::LoadCheckpoint(const std::string& path) { return impl_->Load(path); }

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

TrainConfig ConfigForPolicy(TrainConfig c, const agents::PolicyFile& f) {
  if (f.architecture != "gru" && f.architecture != "mlp")
    throw std::runtime_error("policy file: architecture '" + f.architecture + "'");
  if (f.encoder_layers < 1) throw std::runtime_error("policy file: no encoder layers");
  c.architecture = f.architecture;
  c.activation = f.activation;
  const int width = static_cast<int>(f.Tensor("encoder.0.weight").shape.at(0));
  if (f.architecture == "gru") {
    c.encoder_layers = f.encoder_layers;
    c.encoder_width = width;
    c.gru_hidden = f.hidden_size;
  } else {
    c.mlp_layers = f.encoder_layers;
    c.mlp_width = width;
  }
  c.normalize_observations = !f.obs_mean.empty();
  if (c.normalize_observations) c.obs_clip = f.obs_clip > 0.0f ? f.obs_clip : 1e6;
  return c;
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
