#include "trainer/core/online_update.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>

#include "trainer/core/gae.h"
#include "trainer/core/ppo_loss.h"
#include "trainer/core/ppo_update.h"
#include "trainer/core/sequence_batching.h"

namespace datri::trainer {
namespace {

// Step counts of the sequences; throws std::invalid_argument naming a malformed one.
std::vector<int> CheckedLengths(const std::vector<AgentSequence>& seqs, int O, int S,
                                bool with_base) {
  if (seqs.empty()) throw std::invalid_argument("UpdateFromSequences: no sequences");
  std::vector<int> len;
  for (std::size_t q = 0; q < seqs.size(); ++q) {
    const AgentSequence& a = seqs[q];
    const std::size_t n = a.log_probs.size();
    auto bad = [&](const char* what) {
      throw std::invalid_argument("UpdateFromSequences: sequence " + std::to_string(q) + ": " +
                                  what);
    };
    if (n == 0) bad("empty");
    if (a.obs.size() != n * O) bad("obs size is not steps x obs_dim");
    if (a.actions.size() != n * kActionDim) bad("actions size is not steps x 7");
    if (a.bases.size() != (with_base ? n * kActionDim : 0))
      bad(with_base ? "bases size is not steps x 7 (a residual policy needs its base actions)"
                    : "bases given, but the actor is not a residual policy");
    if (a.rewards.size() != n) bad("rewards size is not steps");
    if (a.states.size() != n * S) bad("states size is not steps x state_dim");
    if (!a.final_state.empty() && a.final_state.size() != static_cast<std::size_t>(S))
      bad("final_state size is not state_dim");
    len.push_back(static_cast<int>(n));
  }
  return len;
}

// The sequences' steps concatenated (TrackLayout::Concatenated), normalised as the networks
// see them, with what the actor recomputed over them.
struct Steps {
  std::int64_t total = 0;
  std::vector<float> obs, state, actions, log_probs, starts;
  std::vector<float> base;         // a residual policy's base actions (else empty)
  std::vector<float> final_state;  // [Q*S] normalised s_T of each sequence
  std::vector<float> hidden;       // the recomputed input hidden state of each step
  std::vector<float> trainer_log_probs;  // log pi(a_t|o_t) of the current actor
};

// Critic states update their running statistics, then are normalised (as a rollout does per
// step); a sequence without final_state bootstraps from its last state.
void NormalizeStates(Learner& ln, const std::vector<AgentSequence>& seqs, Steps& st) {
  const int S = ln.S, Q = static_cast<int>(seqs.size());
  std::vector<float> raw, fin(static_cast<std::size_t>(Q) * S);
  for (int q = 0; q < Q; ++q) {
    const AgentSequence& a = seqs[static_cast<std::size_t>(q)];
    raw.insert(raw.end(), a.states.begin(), a.states.end());
    const auto src = a.final_state.empty() ? a.states.end() - S : a.final_state.begin();
    std::copy(src, src + S, fin.begin() + static_cast<long>(q) * S);
  }
  if (ln.cfg.normalize_states) ln.state_rms.Update(raw.data(), st.total);
  st.state.resize(raw.size());
  st.final_state.resize(fin.size());
  ln.NormalizeStates(raw.data(), st.state.data(), st.total);
  ln.NormalizeStates(fin.data(), st.final_state.data(), Q);
}

// Runs the actor over every sequence at once from zero hidden states (time-major padded views
// [max_len, Q, ...]), keeping each step's input hidden state and log-probability.
void RecomputeActor(Learner& ln, const TrackLayout& layout, Steps& st) {
  const int Q = layout.tracks(), O = ln.O, H = ln.H;
  int max_len = 0;
  for (int q = 0; q < Q; ++q) max_len = std::max(max_len, layout.length(q));
  std::vector<float> pad_obs(static_cast<std::size_t>(max_len) * Q * O, 0.0f);
  std::vector<float> pad_act(static_cast<std::size_t>(max_len) * Q * kActionDim, 0.0f);
  std::vector<float> pad_base(st.base.empty() ? 0 : pad_act.size(), 0.0f);
  for (int q = 0; q < Q; ++q)
    for (int t = 0; t < layout.length(q); ++t) {
      const std::size_t i = static_cast<std::size_t>(layout.Index(q, t));
      const std::size_t j = static_cast<std::size_t>(t) * Q + q;
      std::memcpy(&pad_obs[j * O], &st.obs[i * O], sizeof(float) * O);
      std::memcpy(&pad_act[j * kActionDim], &st.actions[i * kActionDim],
                  sizeof(float) * kActionDim);
      if (!st.base.empty())
        std::memcpy(&pad_base[j * kActionDim], &st.base[i * kActionDim],
                    sizeof(float) * kActionDim);
    }
  st.hidden.assign(static_cast<std::size_t>(st.total) * H, 0.0f);
  st.trainer_log_probs.assign(static_cast<std::size_t>(st.total), 0.0f);
  const torch::Tensor log_std = ln.actor->log_std.detach().to(torch::kCPU);
  torch::Tensor h = torch::zeros({Q, H}, torch::TensorOptions().device(ln.device));
  for (int t = 0; t < max_len; ++t) {
    const std::size_t row0 = static_cast<std::size_t>(t) * Q;
    const torch::Tensor o_t = torch::from_blob(&pad_obs[row0 * O], {Q, O}).to(ln.device);
    if (H > 0) {
      const torch::Tensor hc = h.to(torch::kCPU).contiguous();
      for (int q = 0; q < Q; ++q)
        if (t < layout.length(q))
          std::memcpy(&st.hidden[static_cast<std::size_t>(layout.Index(q, t)) * H],
                      hc.data_ptr<float>() + static_cast<std::size_t>(q) * H, sizeof(float) * H);
    }
    torch::Tensor h_new;
    torch::Tensor mean = ln.actor->Step(o_t, h, &h_new).to(torch::kCPU);
    if (!pad_base.empty())
      mean = mean + torch::from_blob(&pad_base[row0 * kActionDim], {Q, kActionDim});
    const torch::Tensor a_t = torch::from_blob(&pad_act[row0 * kActionDim], {Q, kActionDim});
    const torch::Tensor lp = ActionLogProb(a_t, mean, log_std).contiguous();
    for (int q = 0; q < Q; ++q)
      if (t < layout.length(q))
        st.trainer_log_probs[static_cast<std::size_t>(layout.Index(q, t))] = lp.data_ptr<float>()[q];
    if (H > 0) h = h_new;
  }
}

Steps GatherSteps(Learner& ln, const std::vector<AgentSequence>& seqs, const TrackLayout& layout) {
  Steps st;
  for (int q = 0; q < layout.tracks(); ++q) st.total += layout.length(q);
  NormalizeStates(ln, seqs, st);
  // Observations: frozen normalisation (the deployed agents' statistics).
  st.obs.resize(static_cast<std::size_t>(st.total) * ln.O);
  for (int q = 0; q < layout.tracks(); ++q) {
    const AgentSequence& a = seqs[static_cast<std::size_t>(q)];
    const std::size_t i = static_cast<std::size_t>(layout.Index(q, 0));
    ln.NormalizeObservations(a.obs.data(), &st.obs[i * ln.O], layout.length(q));
    st.actions.insert(st.actions.end(), a.actions.begin(), a.actions.end());
    st.base.insert(st.base.end(), a.bases.begin(), a.bases.end());
    st.log_probs.insert(st.log_probs.end(), a.log_probs.begin(), a.log_probs.end());
    st.starts.resize(st.starts.size() + a.log_probs.size(), 0.0f);
    st.starts[i] = 1.0f;  // hidden states are recomputed from zero at each sequence's start
  }
  RecomputeActor(ln, layout, st);
  return st;
}

// Values and per-sequence GAE (terminated: no bootstrap; truncated or open: V(final state)).
struct Targets {
  std::vector<float> values, advantages, returns, bootstrap;
};

Targets SequenceGae(Learner& ln, const std::vector<AgentSequence>& seqs,
                    const TrackLayout& layout, Steps& st) {
  const int Q = layout.tracks();
  const torch::Tensor v_all = ln.Values(torch::from_blob(st.state.data(), {st.total, ln.S}));
  const torch::Tensor v_fin = ln.Values(torch::from_blob(st.final_state.data(), {Q, ln.S}));
  Targets tg;
  tg.values.assign(v_all.data_ptr<float>(), v_all.data_ptr<float>() + st.total);
  tg.advantages.resize(static_cast<std::size_t>(st.total));
  tg.returns.resize(static_cast<std::size_t>(st.total));
  for (int q = 0; q < Q; ++q) {
    const AgentSequence& a = seqs[static_cast<std::size_t>(q)];
    const int n = layout.length(q);
    const std::size_t o = static_cast<std::size_t>(layout.Index(q, 0));
    std::vector<std::uint8_t> term(static_cast<std::size_t>(n), 0), trunc(term);
    std::vector<float> trunc_v(static_cast<std::size_t>(n), 0.0f);
    const float boot = a.terminated ? 0.0f : v_fin.data_ptr<float>()[q];
    float last_v = boot;
    if (a.terminated) {
      term.back() = 1;
    } else if (a.truncated) {
      trunc.back() = 1;
      trunc_v.back() = boot;
    }
    ComputeGae(n, 1, a.rewards.data(), &tg.values[o], &last_v, term.data(), trunc.data(),
               trunc_v.data(), static_cast<float>(ln.cfg.gamma),
               static_cast<float>(ln.cfg.gae_lambda), &tg.advantages[o], &tg.returns[o]);
    tg.bootstrap.push_back(boot);
  }
  return tg;
}

// Rewards, episodes and the log-probability self-check into st.
void SequenceStats(const std::vector<AgentSequence>& seqs, const TrackLayout& layout,
                   const Steps& steps, UpdateStats& st) {
  double reward_sum = 0.0, ret_sum = 0.0, len_sum = 0.0, max_lr = 0.0;
  for (int q = 0; q < layout.tracks(); ++q) {
    const AgentSequence& a = seqs[static_cast<std::size_t>(q)];
    double r = 0.0;
    for (float x : a.rewards) r += x;
    reward_sum += r;
    if (a.terminated || a.truncated) {
      ++st.episodes;
      ret_sum += r;
      len_sum += layout.length(q);
    }
    if (!a.starts_episode) continue;
    for (int t = 0; t < layout.length(q); ++t) {
      const float mine = steps.trainer_log_probs[static_cast<std::size_t>(layout.Index(q, t))];
      max_lr = std::max(max_lr, static_cast<double>(std::abs(mine - a.log_probs[t])));
    }
  }
  st.sequence_max_abs_log_ratio = max_lr;
  st.mean_reward = reward_sum / static_cast<double>(steps.total);
  if (st.episodes > 0) {
    st.episode_return = ret_sum / st.episodes;
    st.episode_length = len_sum / st.episodes;
  }
}

std::vector<SequenceTargets> PerSequence(const TrackLayout& layout, const Steps& steps,
                                         const Targets& tg) {
  std::vector<SequenceTargets> out(static_cast<std::size_t>(layout.tracks()));
  for (int q = 0; q < layout.tracks(); ++q) {
    const auto from = [&](const std::vector<float>& v) {
      const auto b = v.begin() + layout.Index(q, 0);
      return std::vector<float>(b, b + layout.length(q));
    };
    SequenceTargets& s = out[static_cast<std::size_t>(q)];
    s.values = from(tg.values);
    s.advantages = from(tg.advantages);
    s.returns = from(tg.returns);
    s.log_probs = from(steps.trainer_log_probs);
    s.bootstrap_value = tg.bootstrap[static_cast<std::size_t>(q)];
  }
  return out;
}

}  // namespace

UpdateStats UpdateFromSequences(Learner& ln, const std::vector<AgentSequence>& seqs,
                                std::vector<SequenceTargets>* targets) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<int> lengths = CheckedLengths(seqs, ln.O, ln.S, ln.cfg.scripted_base);
  const TrackLayout layout = TrackLayout::Concatenated(lengths);
  std::int64_t total = 0;
  for (int n : lengths) total += n;
  UpdateStats st;
  ln.actor->train();
  ln.critic->train();
  ChunkBatch batch;
  {
    torch::NoGradGuard no_grad;
    Steps steps = GatherSteps(ln, seqs, layout);
    const Targets tg = SequenceGae(ln, seqs, layout, steps);
    SequenceStats(seqs, layout, steps, st);
    if (targets) *targets = PerSequence(layout, steps, tg);
    if (ln.cfg.value_normalization) ln.ret_rms.Update(tg.returns.data(), steps.total);
    StepArrays s;
    s.obs_dim = ln.O;
    s.state_dim = ln.S;
    s.action_dim = kActionDim;
    s.hidden_dim = ln.H;
    s.obs = steps.obs.data();
    s.state = steps.state.data();
    s.actions = steps.actions.data();
    s.log_probs = steps.log_probs.data();
    s.starts = steps.starts.data();
    s.advantages = tg.advantages.data();
    s.returns = tg.returns.data();
    s.values = tg.values.data();
    s.hidden = steps.hidden.data();
    s.base = steps.base.empty() ? nullptr : steps.base.data();
    const int L = ln.cfg.sequence_length;
    batch = GatherChunks(layout, TrackChunks(layout, L), L, s);
  }
  st.critic_only = ln.InCriticWarmup();
  OptimizeBatch(ln, batch, std::min(ln.cfg.num_minibatches, batch.chunks), false, st);
  // Env steps: every agent of a world contributes a sequence step per world step.
  const int agents = std::max(1, ln.spec.num_agents);
  ln.global_step += total / agents;
  ln.FinishUpdate(static_cast<double>(total) / agents, t0, st);
  return st;
}

}  // namespace datri::trainer
