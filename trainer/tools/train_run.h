// The datri-train run file and the pieces of a training run that need no torch: the YAML with
// `env:` (world::EnvConfig), `trainer:` (TrainConfig) and `run:` (budget and bookkeeping) sections, an
// env wrapper that times Step, and the training-curve CSV (the data of the paper's Fig. 4).
#pragma once

#include <yaml-cpp/yaml.h>

#include <chrono>
#include <cstdint>
#include <iosfwd>
#include <string>
#include <string_view>

#include "agents/core/base/config_fields.h"
#include "agents/world/env_config.h"
#include "trainer/core/config.h"
#include "trainer/core/env_interface.h"

namespace datri::trainer {

// Budget and bookkeeping of a run; command-line options override these.
struct RunConfig {
  int envs = 1024;             // parallel worlds N [1, 65536]
  int env_threads = 0;         // threads stepping the worlds [0, 256]; 0 = one per core
  std::int64_t steps = 0;      // budget in global steps (one Step of every world) [0, 1e12];
                               // 0 = no step budget
  double wall_s = 0.0;         // budget in wall-clock seconds [0, 1e8]; 0 = no wall budget
  int checkpoint_every = 10;   // updates between checkpoints [0, 1e6]; 0 = only the final one

  bool operator==(const RunConfig&) const = default;
};

struct TrainFile {
  world::EnvConfig env;
  TrainConfig trainer;
  RunConfig run;

  bool operator==(const TrainFile&) const = default;
};

// Field visitors (agents/core/base/config_fields.h).
template <ConfigOf<RunConfig> C, class V>
void VisitFields(C& c, V& v) {
  v("envs", c.envs, Range(1, 65536));
  v("env_threads", c.env_threads, Range(0, 256));
  v("steps", c.steps, Range(0.0, 1e12));
  v("wall_s", c.wall_s, Range(0.0, 1e8));
  v("checkpoint_every", c.checkpoint_every, Range(0, 1'000'000));
}

template <ConfigOf<TrainFile> C, class V>
void VisitFields(C& t, V& v) {
  v("env", t.env);
  v("trainer", t.trainer);
  v("run", t.run);
}

void Validate(const RunConfig& c, std::string_view path = "run");

// Reads a run file; unknown keys are rejected and every error (datri::ConfigError) names the
// full field path, e.g. "trainer.rollout_length" or "env.observation.stack_k". Validates all
// three sections.
TrainFile LoadTrainFile(const YAML::Node& root);
TrainFile LoadTrainFileFromPath(const std::string& file);
// The resolved run file: every field of the three sections, read back by LoadTrainFile.
std::string TrainFileToYaml(const TrainFile& t);

// Forwards to an env and accumulates the wall time spent in Step (the env part of a rollout).
class TimedEnv final : public VecEnv {
 public:
  explicit TimedEnv(VecEnv& inner) : inner_(inner) {}
  EnvSpec Spec() const override { return inner_.Spec(); }
  void Reset(std::uint64_t seed, float* obs, float* state) override {
    inner_.Reset(seed, obs, state);
  }
  void Step(const float* actions, const StepOutput& out) override {
    const auto t0 = std::chrono::steady_clock::now();
    inner_.Step(actions, out);
    step_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  void SetGlobalStep(std::int64_t global_step) override {
    global_step_ = global_step;
    inner_.SetGlobalStep(global_step);
  }
  bool ExpertActions(float* actions) const override { return inner_.ExpertActions(actions); }
  bool SaveState(std::string* bytes) const override { return inner_.SaveState(bytes); }
  bool LoadState(std::string_view bytes) override { return inner_.LoadState(bytes); }

  // Seconds spent in Step since the last call (then resets the counter).
  double TakeStepSeconds() {
    const double s = step_seconds_;
    step_seconds_ = 0.0;
    return s;
  }
  std::int64_t last_global_step() const { return global_step_; }

 private:
  VecEnv& inner_;
  double step_seconds_ = 0.0;
  std::int64_t global_step_ = 0;
};

// One row of the training curve.
struct CurveRow {
  std::int64_t update = 0;
  std::int64_t global_step = 0;  // vector steps (one Step of every world)
  std::int64_t env_steps = 0;    // global_step x N (transitions per agent)
  double wall_s = 0.0;           // since the start of this process
  double mean_reward = 0.0;
  int episodes = 0;               // episodes that ended in this update's rollout
  // The next three are written as empty fields when episodes == 0.
  double episode_return = 0.0;
  double valid_rate = 0.0;  // valid-triangulation rate of the episodes that ended [0, 1]
  double episode_length = 0.0;
  double policy_loss = 0.0, value_loss = 0.0, entropy = 0.0, approx_kl = 0.0, clip_fraction = 0.0;
  double expert_loss = 0.0;  // the expert term's squared error (trainer.expert_coef > 0)
  double actor_lr = 0.0;
  double fps = 0.0;         // env steps per second of this update
  double env_step_s = 0.0;  // time in env Step during the rollout
  double rollout_s = 0.0;   // whole rollout (env + actor/critic forward + buffers)
  double update_s = 0.0;    // PPO optimisation
  double levels[world::kNumCurriculumDims] = {};
};

void WriteCurveHeader(std::ostream& os);
void WriteCurveRow(std::ostream& os, const CurveRow& r);

}  // namespace datri::trainer
