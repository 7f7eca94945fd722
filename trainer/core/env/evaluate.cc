#include "trainer/core/env/evaluate.h"

#include <algorithm>
#include <chrono>
#include <stdexcept>

namespace datri::trainer {

void ScriptedEvalPolicy::Act(const VectorEnv& env, const float* /*obs*/,
                             const std::uint8_t* /*episode_start*/, float* actions) {
  env.ScriptedActions(config_, actions);
}

FileEvalPolicy::FileEvalPolicy(const std::string& path, const VectorEnv& env)
    : name_(path), policy_(agents::Policy::Load(path)) {
  if (policy_->obs_dim() != env.obs_dim())
    throw std::runtime_error(path + ": policy expects " + std::to_string(policy_->obs_dim()) +
                             " observation values, the environment gives " +
                             std::to_string(env.obs_dim()) +
                             " (check num_agents, observation.use_aoi and stack_k)");
  const std::string mismatch = agents::PolicyLayoutMismatch(
      policy_->obs_layout(),
      agents::ObservationLayout(env.num_agents(), env.config().observation));
  if (!mismatch.empty())
    throw std::runtime_error(path + ": " + mismatch +
                             " (check observation.monocular_fallback, use_track, use_aoi and stack_k)");
  hidden_.assign(static_cast<std::size_t>(env.num_envs()) * env.num_agents() *
                     std::max(1, policy_->hidden_size()),
                 0.0f);
  if (policy_->scripted_base())
    base_.assign(static_cast<std::size_t>(env.num_envs()) * env.num_agents() * kActionDim, 0.0f);
}

void FileEvalPolicy::Act(const VectorEnv& env, const float* obs,
                         const std::uint8_t* episode_start, float* actions) {
  const int n = env.num_envs(), c = env.num_agents(), o = env.obs_dim();
  const int h = std::max(1, policy_->hidden_size());
  if (!base_.empty()) env.ScriptedActions(agents::ScriptedConfig{}, base_.data());
  for (int e = 0; e < n; ++e)
    for (int i = 0; i < c; ++i) {
      const std::size_t row = static_cast<std::size_t>(e) * c + i;
      float* hid = hidden_.data() + row * h;
      if (episode_start[e])
        for (int k = 0; k < h; ++k) hid[k] = 0.0f;
      policy_->Act(obs + row * o, hid, actions + row * kActionDim, hid,
                   base_.empty() ? nullptr : base_.data() + row * kActionDim);
    }
}

std::unique_ptr<EvalPolicy> MakeEvalPolicy(const std::string& spec, const VectorEnv& env) {
  if (spec == "scripted") return std::make_unique<ScriptedEvalPolicy>();
  return std::make_unique<FileEvalPolicy>(spec, env);
}

EvalResult Evaluate(VectorEnv& env, EvalPolicy& policy, const EvalOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  const int n = env.num_envs(), c = env.num_agents();
  const EnvSpec spec = env.Spec();
  std::vector<float> obs(static_cast<std::size_t>(n) * c * spec.obs_dim);
  std::vector<float> state(static_cast<std::size_t>(n) * c * spec.state_dim);
  std::vector<float> final_state(state.size());
  std::vector<float> reward(static_cast<std::size_t>(n) * c);
  std::vector<float> actions(static_cast<std::size_t>(n) * c * kActionDim);
  std::vector<std::uint8_t> terminated(n), truncated(n), start(n, 1);
  std::vector<EpisodeInfo> info(n);
  std::vector<int> quota(n, options.episodes / n), done(n, 0), episode_index(n, 0);
  for (int e = 0; e < options.episodes % n; ++e) ++quota[e];
  std::vector<double> sum_sqrt_trace(n, 0.0);
  std::vector<int> valid_count(n, 0);
  std::vector<int> ceiling_count(n, 0);

  EvalResult result;
  result.profile = estimator::TimestepProfile(env.config().EpisodeSteps());
  env.SetTraceWorlds(options.trace ? options.trace_worlds : 0);
  env.Reset(options.seed, obs.data(), state.data());
  int finished = 0;
  const double episode_steps = std::max(env.config().EpisodeSteps(), 1);
  const StepOutput out{obs.data(), state.data(), reward.data(), terminated.data(),
                       truncated.data(), final_state.data(), info.data()};
  while (finished < options.episodes) {
    policy.Act(env, obs.data(), start.data(), actions.data());
    env.Step(actions.data(), out);
    result.steps += n;
    double under_way = 0.0;
    for (int e = 0; e < n; ++e) {
      start[e] = 0;
      const world::StepMetrics& m = env.LastStep(e);
      const bool counting = done[e] < quota[e];
      if (counting) {
        result.profile.Add(m.step - 1, m.tri_valid, m.visible, m.error_m, m.sqrt_trace_m);
        if (m.tri_valid) {
          sum_sqrt_trace[e] += m.sqrt_trace_m;
          ++valid_count[e];
        }
        ceiling_count[e] += m.valid_ceiling ? 1 : 0;
        if (options.trace && e < options.trace_worlds && episode_index[e] < options.trace_episodes) {
          options.trace(e, env.LastTrace(e));
        }
      }
      if (!info[e].ended) {
        if (counting) under_way += static_cast<double>(m.step) / episode_steps;
        continue;
      }
      start[e] = 1;
      ++episode_index[e];
      if (!counting) continue;
      const estimator::EpisodeMetrics& episode = env.LastEpisode(e);
      result.episodes.Add(episode);
      result.mean_sqrt_trace.push_back(valid_count[e] ? sum_sqrt_trace[e] / valid_count[e] : 0.0);
      result.end_reasons.push_back(m.end);
      result.valid_ceiling_pct.push_back(100.0 * ceiling_count[e] / std::max(episode.steps, 1));
      sum_sqrt_trace[e] = 0.0;
      valid_count[e] = 0;
      ceiling_count[e] = 0;
      ++done[e];
      ++finished;
    }
    if (options.progress) options.progress(finished + under_way, options.episodes);
  }
  result.wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

}  // namespace datri::trainer
