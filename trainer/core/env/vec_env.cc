#include "trainer/core/env/vec_env.h"

#include <array>

#include "agents/core/base/assert.h"
#include "agents/core/base/config_error.h"
#include "agents/world/global_state.h"
#include "agents/world/seeds.h"
#include "agents/world/state_archive.h"

namespace datri::trainer {

struct VectorEnv::Slot {
  Slot(const world::EnvConfig& c, int frame_dim) : world(c) {
    for (int i = 0; i < c.num_agents; ++i)
      stacks.emplace_back(frame_dim, c.observation.stack_k, c.observation.stack_skip);
    frame.assign(static_cast<std::size_t>(frame_dim), 0.0f);
  }
  world::World world;
  std::uint64_t world_seed = 0;     // world::WorldSeed(env seed, world index)
  std::uint64_t episode_index = 0;  // episodes started
  std::vector<agents::FrameStack> stacks;
  // The scripted controller's memory per agent (ScriptedActions is const for the caller; the
  // memory follows the world's episodes by itself).
  mutable std::array<agents::ScriptedMemory, agents::kMaxAgents> scripted{};
  std::vector<float> frame;
  world::TraceRow trace;
};

VectorEnv::VectorEnv(const world::EnvConfig& config, int num_envs, int threads)
    : config_(config), num_envs_(num_envs), pool_(threads) {
  Validate(config_);
  if (num_envs < 1) throw ConfigError("num_envs", "must be >= 1");
  frame_dim_ = agents::FrameDim(config_.num_agents, config_.observation);
  obs_dim_ = agents::ObservationDim(config_.num_agents, config_.observation);
  state_dim_ = world::GlobalStateDim(config_.num_agents);
  levels_ = world::LevelsAt(config_.curriculum, 0.0);
  worlds_.reserve(static_cast<std::size_t>(num_envs));
  for (int e = 0; e < num_envs; ++e) worlds_.push_back(std::make_unique<Slot>(config_, frame_dim_));
}

VectorEnv::~VectorEnv() = default;

EnvSpec VectorEnv::Spec() const {
  EnvSpec s;
  s.num_envs = num_envs_;
  s.num_agents = config_.num_agents;
  s.obs_dim = obs_dim_;
  s.state_dim = state_dim_;
  s.action_dim = kActionDim;
  for (const auto& b : agents::ObservationLayout(config_.num_agents, config_.observation))
    s.obs_layout.push_back({b.name, b.dim});
  return s;
}

void VectorEnv::SetGlobalStep(std::int64_t global_step) {
  levels_ = world::LevelsAt(config_.curriculum, static_cast<double>(global_step));
}

void VectorEnv::ScriptedActions(const agents::ScriptedConfig& config, float* actions) const {
  const int c = config_.num_agents;
  for (int e = 0; e < num_envs_; ++e)
    for (int i = 0; i < c; ++i) {
      const Slot& s = *worlds_[static_cast<std::size_t>(e)];
      agents::ScriptedMemory& m = s.scripted[static_cast<std::size_t>(i)];
      m.Sync((s.world_seed << 20) ^ s.episode_index, s.world.step());
      const agents::Action a =
          agents::ScriptedAction(View(e, i), config_.agent, config_.reward, config, &m);
      float* out = actions + (static_cast<std::size_t>(e) * c + i) * kActionDim;
      for (int k = 0; k < kActionDim; ++k) out[k] = static_cast<float>(a[k]);
    }
}

bool VectorEnv::ExpertActions(float* actions) const {
  ScriptedActions(agents::ScriptedConfig{}, actions);
  return true;
}

namespace {
constexpr std::uint64_t kStateMagic = 0x6461747269656e76ULL;  // "datrienv"
constexpr std::uint32_t kStateVersion = 3;

void SaveSlotStacks(const std::vector<agents::FrameStack>& stacks, world::StateWriter& out) {
  for (const auto& s : stacks) {
    out.Put(s.head());
    out.PutVector(s.history());
  }
}
bool LoadSlotStacks(std::vector<agents::FrameStack>& stacks, world::StateReader& in) {
  bool ok = true;
  for (auto& s : stacks) {
    int head = 0;
    std::vector<float> history(s.history().size());
    ok = ok && in.Get(head) && in.GetVector(history) && s.Restore(head, history);
  }
  return ok;
}
}  // namespace

bool VectorEnv::SaveState(std::string* bytes) const {
  bytes->clear();
  world::StateWriter out(bytes);
  out.Put(kStateMagic);
  out.Put(kStateVersion);
  out.Put(std::array<int, 4>{num_envs_, config_.num_agents, obs_dim_, state_dim_});
  out.Put(levels_);
  for (const auto& s : worlds_) {
    out.Put(s->world_seed);
    out.Put(s->episode_index);
    s->world.Save(out);
    SaveSlotStacks(s->stacks, out);
    out.Put(s->scripted);
  }
  return true;
}

bool VectorEnv::LoadState(std::string_view bytes) {
  world::StateReader in(bytes);
  std::uint64_t magic = 0;
  std::uint32_t version = 0;
  std::array<int, 4> shape{};
  world::CurriculumLevels levels{};
  if (!in.Get(magic) || magic != kStateMagic || !in.Get(version) || version != kStateVersion ||
      !in.Get(shape) ||
      shape != std::array<int, 4>{num_envs_, config_.num_agents, obs_dim_, state_dim_} ||
      !in.Get(levels))
    return false;
  // Staged in copies: a snapshot that fails half-way leaves the env as it was.
  std::vector<Slot> staged;
  staged.reserve(worlds_.size());
  for (const auto& w : worlds_) {
    staged.push_back(*w);
    Slot& s = staged.back();
    if (!in.Get(s.world_seed) || !in.Get(s.episode_index) || !s.world.Load(in) ||
        !LoadSlotStacks(s.stacks, in) || !in.Get(s.scripted))
      return false;
  }
  if (!in.done()) return false;
  levels_ = levels;
  for (std::size_t e = 0; e < worlds_.size(); ++e) *worlds_[e] = std::move(staged[e]);
  return true;
}

void VectorEnv::Reset(std::uint64_t seed, float* obs, float* state) {
  auto body = [&](int b, int e) {
    for (int w = b; w < e; ++w) {
      Slot& s = *worlds_[w];
      s.world_seed = world::WorldSeed(seed, w);
      s.episode_index = 0;
      ResetSlot(s);
      const std::size_t c = static_cast<std::size_t>(config_.num_agents);
      WriteObservations(s, obs + w * c * obs_dim_, true);
      WriteState(s, state + w * c * state_dim_);
    }
  };
  pool_.ParallelFor(num_envs_, body);
}

void VectorEnv::ResetSlot(Slot& s) {
  s.world.Reset(world::EpisodeSeed(s.world_seed, s.episode_index), levels_);
  ++s.episode_index;
}

void VectorEnv::Step(const float* actions, const StepOutput& out) {
  const std::size_t c = static_cast<std::size_t>(config_.num_agents);
  auto body = [&](int b, int e) {
    for (int w = b; w < e; ++w) {
      if (w + 1 < e) worlds_[w + 1]->world.PrefetchStreams();
      StepSlot(*worlds_[w], w, actions + w * c * kActionDim, out.obs + w * c * obs_dim_,
               out.state + w * c * state_dim_, out.reward + w * c, out.terminated + w,
               out.truncated + w, out.final_state ? out.final_state + w * c * state_dim_ : nullptr,
               out.episode ? out.episode + w : nullptr);
    }
  };
  pool_.ParallelFor(num_envs_, body);
}

void VectorEnv::StepSlot(Slot& s, int index, const float* actions, float* obs, float* state,
                         float* reward, std::uint8_t* terminated, std::uint8_t* truncated,
                         float* final_state, EpisodeInfo* episode) {
  world::World& w = s.world;
  w.Step(actions, reward);
  const world::StepMetrics& m = w.last_step();
  const bool ended = m.end != world::EndReason::kNone;
  if (index < trace_worlds_) s.trace = world::MakeTraceRow(w, static_cast<int>(s.episode_index) - 1, reward);
  *terminated = ended && m.end != world::EndReason::kTruncated ? 1 : 0;
  *truncated = m.end == world::EndReason::kTruncated ? 1 : 0;
  if (episode) episode->ended = false;
  if (ended) {
    if (final_state) WriteState(s, final_state);
    if (episode) {
      episode->ended = true;
      episode->episode_return = static_cast<float>(w.episode_return());
      episode->length = w.step();
      episode->valid_triangulation_rate =
          static_cast<float>(w.last_episode().tri_valid_pct / 100.0);
    }
    ResetSlot(s);
    WriteObservations(s, obs, true);
  } else {
    WriteObservations(s, obs, false);
  }
  WriteState(s, state);
}

void VectorEnv::WriteObservations(Slot& s, float* obs, bool reset_stack) {
  const int n = config_.num_agents;
  for (int i = 0; i < n; ++i) {
    agents::EncodeFrame(s.world.view(i), config_.agent, config_.observation, config_.reward,
                        s.frame.data());
    if (reset_stack) s.stacks[i].Reset(s.frame.data());
    else s.stacks[i].Push(s.frame.data());
    s.stacks[i].Write(obs + static_cast<std::size_t>(i) * obs_dim_);
  }
}

void VectorEnv::WriteState(const Slot& s, float* state) const {
  const world::World& w = s.world;
  const double elapsed = static_cast<double>(w.step()) / config_.EpisodeSteps();
  std::array<float, world::kTrueAgentDim * agents::kMaxAgents> blocks;
  for (int a = 0; a < config_.num_agents; ++a)
    world::EncodeTrueAgent(config_, w.agent(a), w.detections()[a],
                           blocks.data() + a * world::kTrueAgentDim);
  for (int i = 0; i < config_.num_agents; ++i)
    world::EncodeGlobalStateFromBlocks(config_, i, blocks.data(), w.agents(), w.target(),
                                       w.view(i), elapsed,
                                       state + static_cast<std::size_t>(i) * state_dim_);
}

void VectorEnv::SetTracking(bool on) {
  for (auto& s : worlds_) s->world.SetTracking(on);
}

void VectorEnv::SetTraceWorlds(int worlds) { trace_worlds_ = std::max(0, std::min(worlds, num_envs_)); }
const world::TraceRow& VectorEnv::LastTrace(int e) const { return worlds_[e]->trace; }
const world::World& VectorEnv::GetWorld(int e) const { return worlds_[e]->world; }
const agents::AgentView& VectorEnv::View(int e, int i) const { return worlds_[e]->world.view(i); }
const agents::AgentState& VectorEnv::AgentTruth(int e, int i) const {
  return worlds_[e]->world.agent(i);
}
const target::TargetState& VectorEnv::TargetTruth(int e) const {
  return worlds_[e]->world.target();
}
const world::StepMetrics& VectorEnv::LastStep(int e) const { return worlds_[e]->world.last_step(); }
const estimator::EpisodeMetrics& VectorEnv::LastEpisode(int e) const {
  return worlds_[e]->world.last_episode();
}
double VectorEnv::Time(int e) const { return worlds_[e]->world.time_s(); }

}  // namespace datri::trainer
