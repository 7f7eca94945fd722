#include "trainer/core/ppo_update.h"

#include <ATen/Parallel.h>

#include <algorithm>
#include <chrono>
#include <exception>
#include <thread>
#include <vector>

#include "trainer/core/ppo_loss.h"

namespace datri::trainer {
namespace {

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// A read-only tensor over a batch field (the batch outlives the optimisation).
torch::Tensor View(const std::vector<float>& v, std::vector<int64_t> sizes) {
  return torch::from_blob(const_cast<float*>(v.data()), sizes, torch::kFloat32);
}

// The batch's fields as tensors on the learner's device; ret and val_old in the critic's units.
struct BatchTensors {
  torch::Tensor obs, state, act, logp_old, start, adv, ret, val_old, h0, mask, expert, base;
};

BatchTensors ToTensors(const Learner& ln, const ChunkBatch& b) {
  const int64_t L = b.length, K = b.chunks;
  const torch::Device d = ln.device;
  BatchTensors t;
  t.obs = View(b.obs, {L, K, b.obs_dim}).to(d);
  t.state = View(b.state, {L, K, b.state_dim}).to(d);
  t.act = View(b.actions, {L, K, b.action_dim}).to(d);
  t.logp_old = View(b.log_probs, {L, K}).to(d);
  t.start = View(b.starts, {L, K}).to(d);
  t.adv = View(b.advantages, {L, K}).to(d);
  if (!b.expert.empty()) t.expert = View(b.expert, {L, K, b.action_dim}).to(d);
  if (!b.base.empty()) t.base = View(b.base, {L, K, b.action_dim}).to(d);
  if (b.masked) t.mask = View(b.mask, {L, K}).to(d);
  torch::Tensor ret = View(b.returns, {L, K});
  torch::Tensor val_old = View(b.values, {L, K});
  if (ln.cfg.value_normalization) {
    const float m = static_cast<float>(ln.ret_rms.mean()[0]);
    const float s = ln.ret_rms.StdFloat()[0];
    ret = (ret - m) / s;
    val_old = (val_old - m) / s;
  }
  t.ret = ret.to(d);
  t.val_old = val_old.to(d);
  t.h0 = b.hidden_dim > 0 ? View(b.h0, {K, b.hidden_dim}).to(d)
                          : torch::zeros({K, 0}, torch::TensorOptions().device(d));
  return t;
}

// Linear decay of both learning rates over total_updates (lr_decay); returns the actor's.
double SetLearningRates(Learner& ln) {
  const TrainConfig& c = ln.cfg;
  double frac = 1.0;
  if (c.lr_decay) frac = std::max(0.0, 1.0 - static_cast<double>(ln.updates) / c.total_updates);
  for (auto& g : ln.actor_opt->param_groups())
    static_cast<torch::optim::AdamOptions&>(g.options()).lr(c.actor_lr * frac);
  for (auto& g : ln.critic_opt->param_groups())
    static_cast<torch::optim::AdamOptions&>(g.options()).lr(c.critic_lr * frac);
  return c.actor_lr * frac;
}

// Every epoch's minibatches of chunk indices, drawn up front (epoch-major).
std::vector<torch::Tensor> DrawMinibatches(Learner& ln, int64_t chunks, int epochs, int M) {
  std::vector<torch::Tensor> out;
  for (int epoch = 0; epoch < epochs; ++epoch) {
    const torch::Tensor perm = torch::randperm(chunks, ln.gen, torch::kLong);
    for (int m = 0; m < M; ++m) {
      const int64_t lo = chunks * m / M, hi = chunks * (m + 1) / M;
      out.push_back(perm.slice(0, lo, hi).to(ln.device));
    }
  }
  return out;
}

torch::Tensor Select(const torch::Tensor& x, const torch::Tensor& idx) {
  return x.defined() ? x.index_select(1, idx) : torch::Tensor();
}

// One optimiser step of the critic on the chunks idx (normalised units); returns its loss.
double CriticStep(Learner& ln, const BatchTensors& b, const torch::Tensor& idx) {
  const TrainConfig& c = ln.cfg;
  const torch::Tensor v = ln.critic->forward(b.state.index_select(1, idx));
  const torch::Tensor target = b.ret.index_select(1, idx);
  torch::Tensor err = (v - target).pow(2);
  if (c.clip_value_loss) {
    const torch::Tensor vo = b.val_old.index_select(1, idx);
    const torch::Tensor vc = vo + (v - vo).clamp(-c.value_clip, c.value_clip);
    err = torch::max(err, (vc - target).pow(2));
  }
  const torch::Tensor value_loss = 0.5 * MaskedMean(err, Select(b.mask, idx));
  ln.critic_opt->zero_grad();
  (c.value_coef * value_loss).backward();
  torch::nn::utils::clip_grad_norm_(ln.critic->parameters(), c.max_grad_norm);
  ln.critic_opt->step();
  return value_loss.item<double>();
}

// Sums of the actor's per-minibatch diagnostics.
struct ActorSums {
  double policy_loss = 0, entropy = 0, kl = 0, clip_fraction = 0, expert = 0;
  int count = 0;
};

// One optimiser step of the actor on the chunks idx (imitation or PPO).
void ActorStep(Learner& ln, const BatchTensors& b, const torch::Tensor& idx, bool imitate,
               bool first, ActorSums& sums, UpdateStats& st) {
  const TrainConfig& c = ln.cfg;
  ++sums.count;
  const torch::Tensor entropy = GaussianEntropy(ln.actor->log_std);
  if (st.critic_only) {
    sums.entropy += entropy.item<double>();
    return;
  }
  torch::Tensor mean = ln.actor->Sequence(b.obs.index_select(1, idx),
                                          b.start.index_select(1, idx), b.h0.index_select(0, idx));
  if (b.base.defined()) mean = mean + b.base.index_select(1, idx);  // a residual policy
  const torch::Tensor mask = Select(b.mask, idx);
  if (imitate) {
    const torch::Tensor bc = MaskedMean(ImitationError(mean, b.act.index_select(1, idx)), mask);
    ln.actor_opt->zero_grad();
    bc.backward();
    ln.StepActor();
    sums.policy_loss += bc.item<double>();
    sums.entropy += entropy.item<double>();
    return;
  }
  const torch::Tensor logp = ActionLogProb(b.act.index_select(1, idx), mean, ln.actor->log_std);
  torch::Tensor adv = b.adv.index_select(1, idx);
  if (c.normalize_advantages) adv = NormalizeAdvantages(adv, mask);
  const torch::Tensor logp_old = b.logp_old.index_select(1, idx);
  if (first) {
    torch::Tensor d = (logp - logp_old).abs();
    if (mask.defined()) d = d * mask;
    st.initial_max_abs_log_ratio = d.max().item<double>();
  }
  const SurrogateOut s = Surrogate(logp, logp_old, adv, c.clip_ratio, mask);
  torch::Tensor actor_loss = s.loss - c.entropy_coef * entropy;
  if (b.expert.defined()) {
    const torch::Tensor e = MaskedMean(ImitationError(mean, b.expert.index_select(1, idx)), mask);
    actor_loss = actor_loss + c.expert_coef * e;
    sums.expert += e.item<double>();
  }
  ln.actor_opt->zero_grad();
  actor_loss.backward();
  ln.StepActor();
  sums.policy_loss += s.loss.item<double>();
  sums.entropy += entropy.item<double>();
  sums.kl += s.approx_kl.item<double>();
  sums.clip_fraction += s.clip_fraction.item<double>();
}

}  // namespace

void OptimizeBatch(Learner& ln, const ChunkBatch& batch, int num_minibatches, bool imitate,
                   UpdateStats& st) {
  st.actor_lr = SetLearningRates(ln);
  BatchTensors b = ToTensors(ln, batch);
  if (imitate) b.expert = torch::Tensor();  // the targets are the actions themselves
  const int epochs = imitate ? ln.cfg.imitation_epochs : ln.cfg.num_epochs;
  const std::vector<torch::Tensor> minibatches =
      DrawMinibatches(ln, batch.chunks, epochs, num_minibatches);

  // The critic's steps depend on the minibatches only, not on the actor's: they run on
  // their own thread (cfg.concurrent_critic) while the actor's loop below runs on this one.
  double value_loss = 0;
  const auto critic_pass = [&] {
    for (const torch::Tensor& idx : minibatches) {
      const auto t0 = Clock::now();
      value_loss += CriticStep(ln, b, idx);
      st.critic_seconds += SecondsSince(t0);
    }
  };
  std::exception_ptr critic_error;
  std::thread critic_thread;
  if (ln.cfg.concurrent_critic) {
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

  const auto actor_t0 = Clock::now();
  ActorSums sums;
  for (std::size_t i = 0; i < minibatches.size(); ++i)
    ActorStep(ln, b, minibatches[i], imitate, i == 0, sums, st);
  st.actor_seconds += SecondsSince(actor_t0);
  if (critic_thread.joinable()) critic_thread.join();
  if (critic_error) std::rethrow_exception(critic_error);
  const int n = sums.count;
  st.policy_loss = sums.policy_loss / n;
  st.value_loss = value_loss / n;
  st.entropy = sums.entropy / n;
  st.approx_kl = sums.kl / n;
  st.clip_fraction = sums.clip_fraction / n;
  st.expert_loss = sums.expert / n;
}

}  // namespace datri::trainer
