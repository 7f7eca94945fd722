// The vectorized Dec-POMDP of the paper's Section III: N independent worlds (agents/world/world.h:
// C agents and one target each), stepped in lock-step (envpool-like) on a pool of threads. A
// VectorEnv is a pool of world::World objects and the buffers of the trainer's interface: it adds
// the observation encoding (eq. 6, optional AoI, optional frame stacking), the critic's global
// state, auto-reset and the curriculum; every rule of the world is World's.
//
// Finished worlds reset automatically (see env_interface.h). World w of a run with seed s plays
// the episodes world::EpisodeSeed(world::WorldSeed(s, w), 0, 1, ...), so results do not depend on
// the number of threads, and datri-target (episode master of the distributed system) plays the
// same episodes as world 0. Step neither allocates, throws nor logs.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "agents/core/observation.h"
#include "agents/core/scripted_policy.h"
#include "estimator/core/metrics.h"
#include "target/core/target_motion.h"
#include "agents/world/curriculum.h"
#include "agents/world/env_config.h"
#include "agents/world/world.h"
#include "trainer/core/env/world_pool.h"
#include "trainer/core/env_interface.h"

namespace datri::trainer {

class VectorEnv final : public VecEnv {
 public:
  // threads <= 0: one per core. Throws ConfigError for an invalid configuration.
  VectorEnv(const world::EnvConfig& config, int num_envs, int threads = 0);
  ~VectorEnv() override;

  EnvSpec Spec() const override;
  void Reset(std::uint64_t seed, float* obs, float* state) override;
  void Step(const float* actions, const StepOutput& out) override;

  // Curriculum: levels follow the global step counter (applied at each world's next episode).
  void SetGlobalStep(std::int64_t global_step) override;
  // The scripted baseline (agents/core/scripted_policy.h) on each agent's current view: the
  // expert of the trainer's imitation warm start (default ScriptedConfig).
  bool ExpertActions(float* actions) const override;
  // The scripted baseline with the given gains for every (world, agent): actions [N*C*7].
  void ScriptedActions(const agents::ScriptedConfig& config, float* actions) const;
  const world::CurriculumLevels& levels() const { return levels_; }
  // Every world's target tracking (world::World::SetTracking; on by default). The trainer
  // turns it off: it reads neither the track nor its metrics, and nothing else changes.
  void SetTracking(bool on);
  // Every world's full state (bodies, target, streams with their random generators, frame
  // stacks, episode accumulators) and the curriculum levels, so that a resumed training run
  // continues bit-identically. For the same build and configuration: LoadState refuses (false,
  // nothing changed) a snapshot of another shape.
  bool SaveState(std::string* bytes) const override;
  bool LoadState(std::string_view bytes) override;

  const world::EnvConfig& config() const { return config_; }
  int num_envs() const { return num_envs_; }
  int num_agents() const { return config_.num_agents; }
  int obs_dim() const { return obs_dim_; }
  int state_dim() const { return state_dim_; }
  int threads() const { return pool_.threads(); }

  // Inspection (valid between calls): what agent i of world e observes (noisy path), the truth,
  // the step's metrics and, in the step an episode ended, its metrics.
  const agents::AgentView& View(int e, int i) const;
  const agents::AgentState& AgentTruth(int e, int i) const;
  const target::TargetState& TargetTruth(int e) const;
  const world::StepMetrics& LastStep(int e) const;
  const estimator::EpisodeMetrics& LastEpisode(int e) const;
  double Time(int e) const;
  const world::World& GetWorld(int e) const;

  // Per-step traces of the worlds 0 .. worlds - 1 (0: off): after each Step, LastTrace(e) is the
  // row of the step just taken, made before an ended world was reset.
  void SetTraceWorlds(int worlds);
  const world::TraceRow& LastTrace(int e) const;

 private:
  struct Slot;
  void ResetSlot(Slot& s);
  void StepSlot(Slot& s, int index, const float* actions, float* obs, float* state, float* reward,
                std::uint8_t* terminated, std::uint8_t* truncated, float* final_state,
                EpisodeInfo* episode);
  void WriteObservations(Slot& s, float* obs, bool reset_stack);
  void WriteState(const Slot& s, float* state) const;

  world::EnvConfig config_;
  int num_envs_;
  int obs_dim_, frame_dim_, state_dim_;
  world::CurriculumLevels levels_{};
  std::vector<std::unique_ptr<Slot>> worlds_;
  int trace_worlds_ = 0;
  WorldPool pool_;
};

}  // namespace datri::trainer
