// Evaluation of a policy on the vectorized environment: runs E episodes (each world runs its
// share, so short episodes are not over-represented), collects the Table I metrics per episode,
// the per-timestep profile (paper Fig. 6) and, optionally, a per-step trace.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "agents/core/policy.h"
#include "agents/core/scripted_policy.h"
#include "estimator/core/metrics.h"
#include "trainer/core/env/vec_env.h"

namespace datri::trainer {

// Chooses actions for every (world, agent). `episode_start[e]` is 1 when world e has just begun
// an episode (recurrent state must be reset).
class EvalPolicy {
 public:
  virtual ~EvalPolicy() = default;
  virtual std::string Name() const = 0;
  virtual void Act(const VectorEnv& env, const float* obs, const std::uint8_t* episode_start,
                   float* actions) = 0;
};

// The scripted baseline: acts on each agent's AgentView (what it observes), not on truth.
class ScriptedEvalPolicy final : public EvalPolicy {
 public:
  explicit ScriptedEvalPolicy(agents::ScriptedConfig config = {}) : config_(config) {}
  std::string Name() const override { return "scripted"; }
  void Act(const VectorEnv& env, const float* obs, const std::uint8_t* episode_start,
           float* actions) override;

 private:
  agents::ScriptedConfig config_;
};

// A policy file (GRU or MLP actor, Eigen inference), deterministic mean actions.
class FileEvalPolicy final : public EvalPolicy {
 public:
  // Throws if the file's observation size does not match the environment's.
  FileEvalPolicy(const std::string& path, const VectorEnv& env);
  std::string Name() const override { return name_; }
  void Act(const VectorEnv& env, const float* obs, const std::uint8_t* episode_start,
           float* actions) override;

 private:
  std::string name_;
  std::unique_ptr<agents::Policy> policy_;
  std::vector<float> hidden_;
  std::vector<float> base_;  // a residual policy: the scripted controller's actions of the step
};

std::unique_ptr<EvalPolicy> MakeEvalPolicy(const std::string& spec, const VectorEnv& env);

struct EvalOptions {
  int episodes = 200;
  std::uint64_t seed = 1;
  // Called every step with the finished episodes plus the elapsed fraction of each counted
  // episode under way (progress display: a rate before the first episodes end).
  std::function<void(double done, int total)> progress;
  // Called for every step of the first `trace_episodes` episodes of world 0..trace_worlds-1
  // (world index, row).
  std::function<void(int, const world::TraceRow&)> trace;
  int trace_worlds = 1;
  int trace_episodes = 1;
};

struct EvalResult {
  estimator::MetricsAggregator episodes;
  estimator::TimestepProfile profile{1};
  std::vector<double> mean_sqrt_trace;  // per episode, over valid steps
  // Per episode, 100 * (steps with StepMetrics::valid_ceiling) / steps: the tri valid that the
  // misses no action can change (occlusion, recall above recall_max) leave to any policy on the same episode (the draws do not depend
  // on the actions), so tri_valid_pct <= valid_ceiling_pct episode by episode.
  std::vector<double> valid_ceiling_pct;
  std::vector<world::EndReason> end_reasons;   // per episode
  std::int64_t steps = 0;               // world steps simulated
  double wall_s = 0.0;
};

EvalResult Evaluate(VectorEnv& env, EvalPolicy& policy, const EvalOptions& options);

}  // namespace datri::trainer
