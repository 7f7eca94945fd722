// The batch environment interface the MAPPO trainer drives. The vectorized simulator implements
// it; tests implement it with small toy worlds. No torch here: the interface is plain buffers.
//
// Shapes (row-major, env index outermost, then agent):
//   N = num_envs, C = num_agents, O = obs_dim, S = state_dim, A = action_dim (7)
//   actions     [N*C*A]  in [-1,1] (the trainer clips before calling Step)
//   obs         [N*C*O]  what each agent's actor sees (noisy, delayed, maybe stacked)
//   state       [N*C*S]  the centralized critic's input for each agent (may use ground truth)
//   reward      [N*C]    per agent
//   terminated  [N]      1 when the episode ended in a true terminal state (no bootstrap)
//   truncated   [N]      1 when the episode was cut by a time limit (bootstrap from final_state)
//   final_state [N*C*S]  only rows of truncated envs are read: the critic state of the last
//                        observation before the reset (V(final_state) bootstraps the return)
//   episode     [N]      filled where terminated or truncated (ended = true), else ended = false
//
// Episodes end for all agents of an env at once. Auto-reset: after a step that ends an env's
// episode, Step has already reset it, so obs/state hold the FIRST observation of the new episode
// for that env (the final observation of the old episode only appears as final_state).
// A step with both flags set counts as terminated. Step must not allocate, throw or log.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace datri::trainer {

inline constexpr int kActionDim = 7;

// One named block of the observation vector (e.g. {"ego_state", 16}); the blocks, in order,
// make up obs_dim. Written into exported policy files so a deployed agent can check its layout.
struct ObsField {
  std::string name;
  int dim = 0;
};

struct EnvSpec {
  int num_envs = 0;             // N >= 1
  int num_agents = 0;           // C >= 1
  int obs_dim = 0;              // O >= 1
  int state_dim = 0;            // S >= 1
  int action_dim = kActionDim;  // A, always 7 for datri
  std::vector<ObsField> obs_layout;  // optional; dims must sum to obs_dim when given
};

// Summary of one finished episode of one env.
struct EpisodeInfo {
  bool ended = false;                   // true only in the step where the episode ended
  float episode_return = 0.0f;          // sum over steps of the mean reward over agents
  int length = 0;                       // steps in the episode
  float valid_triangulation_rate = 0.0f;  // fraction of steps with a valid triangulation [0,1]
};

// Output buffers of one Step, all preallocated by the caller with the shapes above.
struct StepOutput {
  float* obs = nullptr;
  float* state = nullptr;
  float* reward = nullptr;
  std::uint8_t* terminated = nullptr;
  std::uint8_t* truncated = nullptr;
  float* final_state = nullptr;
  EpisodeInfo* episode = nullptr;
};

class VecEnv {
 public:
  virtual ~VecEnv() = default;
  virtual EnvSpec Spec() const = 0;
  // Starts a fresh episode in every env (env e seeded from seed and e); fills obs and state.
  virtual void Reset(std::uint64_t seed, float* obs, float* state) = 0;
  // Advances every env by one step with the given actions, auto-resetting finished envs.
  virtual void Step(const float* actions, const StepOutput& out) = 0;
  // The trainer's global step counter (one step = one Step of every env), for a curriculum.
  virtual void SetGlobalStep(std::int64_t /*global_step*/) {}
  // Optional: an expert's actions [N*C*A] in [-1,1] for the current observations (between
  // Reset/Step calls), the targets of the trainer's imitation warm start. False: no expert.
  virtual bool ExpertActions(float* /*actions*/) const { return false; }
  // Optional: the full simulator state (including random generators), so a run resumed from a
  // checkpoint continues bit-identically. Return false when unsupported; the trainer then
  // resets the envs on resume (parameters are restored exactly, the world is not).
  virtual bool SaveState(std::string* /*bytes*/) const { return false; }
  virtual bool LoadState(std::string_view /*bytes*/) { return false; }
};

}  // namespace datri::trainer
