#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <string_view>
#include <vector>

#include "agents/core/base/config_error.h"
#include "agents/core/scripted_policy.h"
#include "agents/world/global_state.h"
#include "agents/world/seeds.h"
#include "tests/unit/env/env_test_util.h"
#include "trainer/core/env/evaluate.h"

namespace datri::trainer {
namespace {

using testing::Buffers;
using testing::FullDifficulty;
using testing::RandomActions;

struct Trajectory {
  std::vector<float> obs, reward;
  std::vector<std::uint8_t> flags;
};

Trajectory RunEnv(const world::EnvConfig& cfg, int envs, int threads, std::uint64_t seed, int steps) {
  VectorEnv env(cfg, envs, threads);
  Buffers b(env);
  env.Reset(seed, b.obs.data(), b.state.data());
  Rng rng(99);
  Trajectory t;
  for (int k = 0; k < steps; ++k) {
    RandomActions(rng, b.actions);
    env.Step(b.actions.data(), b.Out());
    t.obs.insert(t.obs.end(), b.obs.begin(), b.obs.end());
    t.reward.insert(t.reward.end(), b.reward.begin(), b.reward.end());
    for (int e = 0; e < envs; ++e) t.flags.push_back(b.terminated[e] * 2 + b.truncated[e]);
  }
  return t;
}

TEST(VectorEnv, SameSeedSameTrajectoriesForAnyThreadCount) {
  world::EnvConfig cfg = FullDifficulty();
  cfg.episode_s = 3.0;  // several auto-resets inside the run
  const Trajectory a = RunEnv(cfg, 6, 1, 7, 200);
  const Trajectory b = RunEnv(cfg, 6, 2, 7, 200);
  const Trajectory c = RunEnv(cfg, 6, 3, 7, 200);
  EXPECT_EQ(a.obs, b.obs);
  EXPECT_EQ(a.reward, b.reward);
  EXPECT_EQ(a.flags, b.flags);
  EXPECT_EQ(a.obs, c.obs);
  const Trajectory d = RunEnv(cfg, 6, 2, 8, 200);
  EXPECT_NE(a.obs, d.obs);
}

TEST(VectorEnv, WorldDependsOnSeedAndIndexOnly) {
  // World 1 of a 2-world env seeded 10 starts like world 1 of a 3-world env on 2 threads.
  const world::EnvConfig cfg = FullDifficulty();
  VectorEnv two(cfg, 2, 1), three(cfg, 3, 2);
  Buffers b2(two), b3(three);
  two.Reset(10, b2.obs.data(), b2.state.data());
  three.Reset(10, b3.obs.data(), b3.state.data());
  const int o = two.obs_dim() * cfg.num_agents;
  for (int k = 0; k < o; ++k) ASSERT_EQ(b2.obs[o + k], b3.obs[o + k]) << k;
}

// AoI in the observation equals receive time - generation time. With a deterministic channel
// (fixed interval 4 dt, fixed latency 2 dt, no loss, dt = 1/32 s exactly representable), the
// teammate's record generated at step 4m arrives at step 4m + 2, so at step k >= 2 the held
// record is the one of m = floor((k - 2) / 4) and AoI = (k - 4m) dt. Before the first arrival
// the record from the pre-roll (generated at -1 s) is held: AoI = 1 + k dt.
TEST(VectorEnv, AoiInObservationsEqualsReceiveMinusGenerationTime) {
  world::EnvConfig cfg = FullDifficulty();
  cfg.dt_s = 1.0 / 32.0;
  auto& ia = cfg.channel.inter_agent;
  ia.interval.model = channel::IntervalKind::kFixed;
  ia.interval.value_s = 4.0 / 32.0;
  ia.interval.min_interval_s = 0.0;
  ia.latency.model = channel::LatencyKind::kFixed;
  ia.latency.value_s = 2.0 / 32.0;
  ia.loss.model = channel::LossKind::kBernoulli;
  ia.loss.drop_prob = 0.0;
  cfg.observation.aoi_scale_s = 1.0;
  cfg.observation.aoi_clip = 100.0;
  cfg.target.motion = target::MotionType::kStationary;
  VectorEnv env(cfg, 1, 1);
  Buffers b(env);
  env.Reset(3, b.obs.data(), b.state.data());
  const int aoi_index = 12 + 4 + 15;  // ego, ego detection, teammate block without its AoI
  ASSERT_EQ(env.obs_dim(), aoi_index + 1 + 5 + 7);
  const double dt = cfg.dt_s;
  EXPECT_NEAR(b.obs[aoi_index], 1.0, 1e-6);
  for (int k = 1; k <= 100; ++k) {
    env.Step(b.actions.data(), b.Out());
    ASSERT_EQ(b.terminated[0] + b.truncated[0], 0);
    const double expected = k < 2 ? 1.0 + k * dt : (k - 4 * ((k - 2) / 4)) * dt;
    for (int i = 0; i < 2; ++i) {
      const float got = b.obs[i * env.obs_dim() + aoi_index];
      ASSERT_NEAR(got, expected, 1e-5) << "step " << k << " agent " << i;
      ASSERT_NEAR(env.View(0, i).mates[0].aoi_s, expected, 1e-9);
    }
  }
}

TEST(VectorEnv, RewardPathChangesRewardsNeverObservations) {
  world::EnvConfig perception = FullDifficulty();
  world::EnvConfig privileged = perception;
  privileged.reward.path = agents::RewardPath::kPrivileged;
  VectorEnv a(perception, 4, 1), b(privileged, 4, 1);
  Buffers ba(a), bb(b);
  a.Reset(5, ba.obs.data(), ba.state.data());
  b.Reset(5, bb.obs.data(), bb.state.data());
  ScriptedEvalPolicy scripted;
  std::vector<std::uint8_t> start(4, 0);
  double reward_diff = 0.0;
  for (int k = 0; k < 400; ++k) {
    scripted.Act(a, ba.obs.data(), start.data(), ba.actions.data());
    scripted.Act(b, bb.obs.data(), start.data(), bb.actions.data());
    ASSERT_EQ(ba.actions, bb.actions) << "step " << k;
    a.Step(ba.actions.data(), ba.Out());
    b.Step(bb.actions.data(), bb.Out());
    ASSERT_EQ(ba.obs, bb.obs) << "step " << k;
    ASSERT_EQ(ba.state, bb.state) << "step " << k;
    for (std::size_t r = 0; r < ba.reward.size(); ++r)
      reward_diff += std::abs(ba.reward[r] - bb.reward[r]);
  }
  EXPECT_GT(reward_diff, 1.0);  // the noisy and clean geometry give different r_tri and r_img
}

// The scripted memory forgets at a new episode and at any gap in the steps it is shown.
TEST(ScriptedMemory, ForgetsOnANewEpisodeOrAGap) {
  agents::ScriptedMemory m;
  m.Sync(5, 0);
  m.has_track = true;
  m.Sync(5, 1);
  EXPECT_TRUE(m.has_track);
  m.Sync(5, 3);  // a step skipped
  EXPECT_FALSE(m.has_track);
  m.has_track = true;
  m.Sync(6, 4);  // another episode
  EXPECT_FALSE(m.has_track);
  m.has_track = true;
  m.Sync(6, 0);  // the same key from its start again (a reset world)
  EXPECT_FALSE(m.has_track);
}

// The trainer's imitation expert (VectorEnv::ExpertActions) carries the scripted memory: when an
// agent's own detection drops out for a few frames while it would have nothing else to go on, the
// memoryless controller turns away to search (body yaw at the search rate), the expert holds the
// camera on the lost detection's direction instead. Correlated misses make such frames common.
TEST(VectorEnv, ExpertCoastsThroughADroppedDetection) {
  world::EnvConfig cfg = FullDifficulty();
  cfg.agent.detection.miss_probability = 0.3;
  cfg.agent.detection.miss_mean_duration_s = 0.3;
  VectorEnv env(cfg, 8, 1);
  Buffers b(env);
  env.Reset(9, b.obs.data(), b.state.data());
  const int c = env.num_agents();
  const agents::ScriptedConfig sc;
  const double search_action = sc.search_rate / cfg.agent.dynamics.yaw_rate_scale;
  std::vector<float> expert(b.actions.size(), 2.0f);
  std::vector<std::uint8_t> had(static_cast<std::size_t>(env.num_envs() * c), 0);
  int dropped = 0;
  for (int k = 0; k < 300; ++k) {
    ASSERT_TRUE(env.ExpertActions(expert.data()));
    for (float a : expert) ASSERT_LE(std::abs(a), 1.0f);
    for (int e = 0; e < env.num_envs(); ++e)
      for (int i = 0; i < c; ++i) {
        const agents::AgentView& v = env.View(e, i);
        const bool det = v.ego.has_data && agents::HasDetection(v.ego.record);
        const std::size_t row = static_cast<std::size_t>(e) * c + i;
        const agents::Action memoryless =
            agents::ScriptedAction(v, cfg.agent, cfg.reward, sc);
        if (!det && had[row] && std::abs(memoryless[agents::kActYawRate] - search_action) < 1e-9) {
          ++dropped;
          EXPECT_GT(std::abs(expert[row * kActionDim + agents::kActYawRate] - search_action), 1e-3)
              << "world " << e << " agent " << i << " step " << k;
        }
        had[row] = det;
      }
    env.Step(expert.data(), b.Out());
  }
  EXPECT_GE(dropped, 5) << "the test saw too few dropped detections to mean anything";
}

TEST(VectorEnv, TimeLimitIsATruncationWithFinalState) {
  world::EnvConfig cfg = FullDifficulty();
  cfg.episode_s = 0.5;  // 15 steps
  cfg.target.motion = target::MotionType::kStationary;
  VectorEnv env(cfg, 2, 1);
  Buffers b(env);
  env.Reset(1, b.obs.data(), b.state.data());
  const int time_index = 15 * 2 + 6 + 5;
  for (int k = 1; k <= 15; ++k) {
    env.Step(b.actions.data(), b.Out());
    for (int e = 0; e < 2; ++e) {
      ASSERT_EQ(b.terminated[e], 0) << "step " << k;
      ASSERT_EQ(b.truncated[e], k == 15 ? 1 : 0) << "step " << k;
      ASSERT_EQ(b.episode[e].ended, k == 15);
    }
  }
  EXPECT_EQ(b.episode[0].length, 15);
  EXPECT_EQ(env.LastStep(0).end, world::EndReason::kTruncated);
  // final_state is the last state of the old episode (time fraction 1), state the new one's (0).
  EXPECT_FLOAT_EQ(b.final_state[time_index], 1.0f);
  EXPECT_FLOAT_EQ(b.state[time_index], 0.0f);
}

// Two evaluation seeds must give two sets of episodes: under a seed + index rule seed 3's world
// 0 would be seed 2's world 1.
TEST(VectorEnv, SeedsGiveDisjointWorlds) {
  EXPECT_EQ(world::WorldSeed(1, 0), 1u);  // seed 1 keeps world seeds 1, 2, 3, ...
  EXPECT_EQ(world::WorldSeed(1, 7), 8u);
  EXPECT_EQ(world::WorldSeed(2, 0), (std::uint64_t{1} << 32) + 1);
  const world::EnvConfig cfg = FullDifficulty();
  const int n = 8;
  VectorEnv env(cfg, n, 1);
  Buffers b(env);
  const auto spawns = [&](std::uint64_t seed) {
    env.Reset(seed, b.obs.data(), b.state.data());
    std::vector<Eigen::Vector3d> p;
    for (int e = 0; e < n; ++e) p.push_back(env.AgentTruth(e, 0).p_W);
    return p;
  };
  const auto two = spawns(2), three = spawns(3);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) EXPECT_NE(two[i], three[j]) << "seed 2 world " << i << ", seed 3 world " << j;
}

TEST(VectorEnv, CrashIsTerminalWithPenalty) {
  world::EnvConfig cfg = FullDifficulty();
  cfg.termination.crash_distance_m = 1e4;  // every pair is "too close"
  VectorEnv env(cfg, 1, 1);
  Buffers b(env);
  env.Reset(1, b.obs.data(), b.state.data());
  env.Step(b.actions.data(), b.Out());
  EXPECT_EQ(b.terminated[0], 1);
  EXPECT_EQ(b.truncated[0], 0);
  EXPECT_EQ(env.LastStep(0).end, world::EndReason::kCrash);
  // r_tri <= s_tri / floor and r_img <= s_ctr + s_sz bound the positive part.
  const auto& r = cfg.reward;
  EXPECT_LT(b.reward[0], r.s_tri / r.tri_floor_m + r.s_ctr + r.s_sz - r.terminal_penalty + 1e-6);
}

TEST(VectorEnv, LeavingTheArenaIsTerminal) {
  world::EnvConfig cfg = FullDifficulty();
  cfg.termination.arena_half_size_m = 0.5;  // every agent spawns outside
  VectorEnv env(cfg, 1, 1);
  Buffers b(env);
  env.Reset(1, b.obs.data(), b.state.data());
  env.Step(b.actions.data(), b.Out());
  EXPECT_EQ(b.terminated[0], 1);
  EXPECT_EQ(env.LastStep(0).end, world::EndReason::kOutOfBounds);
}

// A policy that only ever descends flies into the ground; with the autopilot's altitude floor
// the same actions settle at the floor and the episode runs to its time limit.
TEST(VectorEnv, AltitudeFloorTurnsAGroundCrashIntoAHover) {
  for (const double floor_m : {0.0, 5.0}) {
    world::EnvConfig cfg = FullDifficulty();
    cfg.episode_s = 30.0;
    cfg.termination.target_lost_s = 1e3;
    cfg.agent.dynamics.altitude_floor_m = floor_m;
    VectorEnv env(cfg, 1, 1);
    Buffers b(env);
    for (int i = 0; i < cfg.num_agents; ++i) b.actions[i * agents::kActionDim + agents::kActVz] = -1.0f;
    env.Reset(3, b.obs.data(), b.state.data());
    double z_min = 1e9;
    world::EndReason end = world::EndReason::kNone;
    for (int k = 0; k < env.config().EpisodeSteps() && end == world::EndReason::kNone; ++k) {
      env.Step(b.actions.data(), b.Out());
      end = env.LastStep(0).end;
      if (end == world::EndReason::kNone)
        for (int i = 0; i < cfg.num_agents; ++i) z_min = std::min(z_min, env.AgentTruth(0, i).p_W.z());
    }
    if (floor_m == 0.0) {
      EXPECT_EQ(end, world::EndReason::kOutOfBounds);
      EXPECT_LT(z_min, cfg.termination.min_altitude_m + 0.2);
    } else {
      EXPECT_EQ(end, world::EndReason::kTruncated);
      EXPECT_GT(z_min, floor_m - 0.05);
    }
  }
}

TEST(VectorEnv, LosingTheTargetBeyondTheTimeoutIsTerminal) {
  world::EnvConfig cfg = FullDifficulty();
  cfg.agent.detection.range_limit = 1.0;  // never detected
  cfg.termination.target_lost_s = 1.0;
  VectorEnv env(cfg, 1, 1);
  Buffers b(env);
  env.Reset(1, b.obs.data(), b.state.data());
  int end_step = -1;
  for (int k = 1; k <= 40 && end_step < 0; ++k) {
    env.Step(b.actions.data(), b.Out());
    if (b.terminated[0]) end_step = k;
  }
  // lost time accumulates dt per step and must exceed 1 s: step 31 (30 dt = 1 s, up to rounding).
  EXPECT_GE(end_step, 30);
  EXPECT_LE(end_step, 31);
  EXPECT_EQ(env.LastStep(0).end, world::EndReason::kTargetLost);
}

TEST(VectorEnv, RejectsInvalidConfigurationNamingTheField) {
  world::EnvConfig cfg;
  cfg.num_agents = 17;
  try {
    VectorEnv env(cfg, 1, 1);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), "num_agents");
  }
  try {
    world::LoadEnvConfig(YAML::Load("reward: {path: fast}"));
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), "reward.path");
  }
  try {
    world::LoadEnvConfig(YAML::Load("reward: {s_standoff: 30, d_standoff_m: 0}"));
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), "reward.d_standoff_m");
  }
  EXPECT_EQ(world::LoadEnvConfig(YAML::Load("reward: {s_standoff: 30, d_standoff_m: 15}")).reward.s_standoff,
            30.0);
  try {
    world::LoadEnvConfig(YAML::Load("reward: {s_elevation: 30, elevation_limit_deg: 90}"));
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), "reward.elevation_limit_deg");
  }
  try {
    world::LoadEnvConfig(YAML::Load("reward: {s_elevation: -1}"));
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), "reward.s_elevation");
  }
  EXPECT_EQ(world::LoadEnvConfig(YAML::Load("reward: {s_elevation: 30, elevation_limit_deg: 55}"))
                .reward.elevation_limit_deg,
            55.0);
  try {
    world::LoadEnvConfig(YAML::Load("channel: {inter_agent: {loss: {model: bernoulli, drop_prob: 2}}}"));
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("drop_prob"), std::string::npos) << e.what();
  }
  try {
    world::LoadEnvConfig(YAML::Load("observaton: {use_aoi: false}"));
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), "observaton");
  }
}

// Layout and finiteness with teams of three to sixteen agents; how well they localise is
// checked below (ScriptedBaseline.TeamsOf3To16AgentsLocaliseAStationaryTarget).
TEST(VectorEnv, TeamsOf3To16AgentsWork) {
  for (int c : {3, 4, 8, 16}) {
    world::EnvConfig cfg = FullDifficulty();
    cfg.num_agents = c;
    VectorEnv env(cfg, 2, 2);
    EXPECT_EQ(env.obs_dim(), 12 + 4 + (c - 1) * 16 + 5 + 7);
    Buffers b(env);
    env.Reset(1, b.obs.data(), b.state.data());
    ScriptedEvalPolicy scripted;
    std::vector<std::uint8_t> start(2, 0);
    for (int k = 0; k < 120; ++k) {
      scripted.Act(env, b.obs.data(), start.data(), b.actions.data());
      env.Step(b.actions.data(), b.Out());
      for (float x : b.obs) ASSERT_TRUE(std::isfinite(x));
    }
  }
}

// The simulator writes the critic's state with each agent's block made once per world; it must
// equal the reference encoding of every agent, made from the world alone, bit for bit.
TEST(VectorEnv, CriticStateEqualsTheReferenceEncodingOfEachAgent) {
  for (int c : {2, 3, 5}) {
    world::EnvConfig cfg = FullDifficulty();
    cfg.num_agents = c;
    VectorEnv env(cfg, 3, 1);
    Buffers b(env);
    env.Reset(4, b.obs.data(), b.state.data());
    Rng rng(5);
    std::vector<float> ref(static_cast<std::size_t>(env.state_dim()));
    for (int k = 0; k < 40; ++k) {
      RandomActions(rng, b.actions);
      env.Step(b.actions.data(), b.Out());
      for (int e = 0; e < 3; ++e) {
        const world::World& w = env.GetWorld(e);
        const double elapsed = static_cast<double>(w.step()) / cfg.EpisodeSteps();
        for (int i = 0; i < c; ++i) {
          world::EncodeGlobalState(cfg, i, w.agents(), w.detections(), w.target(), w.view(i),
                                   elapsed, ref.data());
          const float* got = b.state.data() + (static_cast<std::size_t>(e) * c + i) * env.state_dim();
          for (int j = 0; j < env.state_dim(); ++j)
            ASSERT_EQ(got[j], ref[j]) << "C " << c << " env " << e << " agent " << i << " value " << j;
        }
      }
    }
  }
}

// Turning the target tracker off (as the trainer does) changes no observation, critic state,
// reward or episode end, and no metric but the track's; with the track in the observation the
// world keeps tracking whatever the switch says.
TEST(VectorEnv, TrackingOffChangesNothingButTheTrack) {
  for (bool use_track : {false, true}) {
    world::EnvConfig cfg = FullDifficulty();
    cfg.observation.use_track = use_track;
    VectorEnv on(cfg, 4, 1), off(cfg, 4, 1);
    off.SetTracking(false);
    Buffers a(on), b(off);
    on.Reset(6, a.obs.data(), a.state.data());
    off.Reset(6, b.obs.data(), b.state.data());
    Rng rng(8);
    int tracked_on = 0, tracked_off = 0;
    for (int k = 0; k < 400; ++k) {
      RandomActions(rng, a.actions);
      b.actions = a.actions;
      on.Step(a.actions.data(), a.Out());
      off.Step(b.actions.data(), b.Out());
      ASSERT_EQ(a.obs, b.obs) << "step " << k;
      ASSERT_EQ(a.state, b.state) << "step " << k;
      ASSERT_EQ(a.reward, b.reward) << "step " << k;
      ASSERT_EQ(a.terminated, b.terminated) << "step " << k;
      ASSERT_EQ(a.truncated, b.truncated) << "step " << k;
      for (int e = 0; e < 4; ++e) {
        const world::StepMetrics &ma = on.LastStep(e), &mb = off.LastStep(e);
        ASSERT_EQ(ma.tri_valid, mb.tri_valid);
        ASSERT_EQ(ma.error_m, mb.error_m);
        tracked_on += ma.track_valid;
        tracked_off += mb.track_valid;
      }
    }
    EXPECT_GT(tracked_on, 100);
    if (use_track) EXPECT_EQ(tracked_off, tracked_on);
    else EXPECT_EQ(tracked_off, 0);
  }
}

// A snapshot taken mid-episode and loaded into an env that has lived another history continues
// exactly as the original (auto-resets, frame stacks, delayed streams and their random
// generators included); a snapshot of another shape or a cut one is refused and changes nothing.
TEST(VectorEnv, SaveLoadStateContinuesBitIdentically) {
  world::EnvConfig cfg = FullDifficulty();
  cfg.episode_s = 3.0;
  cfg.observation.stack_k = 4;
  cfg.observation.stack_skip = 3;
  VectorEnv a(cfg, 3, 2), b(cfg, 3, 1);
  Buffers ba(a), bb(b);
  a.Reset(5, ba.obs.data(), ba.state.data());
  b.Reset(77, bb.obs.data(), bb.state.data());
  Rng rng(3);
  for (int k = 0; k < 57; ++k) {
    RandomActions(rng, ba.actions);
    a.Step(ba.actions.data(), ba.Out());
    b.Step(ba.actions.data(), bb.Out());
  }
  std::string snapshot;
  ASSERT_TRUE(a.SaveState(&snapshot));
  ASSERT_TRUE(b.LoadState(snapshot));
  int episodes = 0;
  for (int k = 0; k < 250; ++k) {
    RandomActions(rng, ba.actions);
    a.Step(ba.actions.data(), ba.Out());
    b.Step(ba.actions.data(), bb.Out());
    ASSERT_EQ(ba.obs, bb.obs) << "step " << k;
    ASSERT_EQ(ba.state, bb.state) << "step " << k;
    ASSERT_EQ(ba.reward, bb.reward) << "step " << k;
    ASSERT_EQ(ba.truncated, bb.truncated) << "step " << k;
    for (int e = 0; e < 3; ++e) {
      ASSERT_EQ(ba.episode[e].ended, bb.episode[e].ended);
      episodes += ba.episode[e].ended;
      if (ba.episode[e].ended) {
        EXPECT_EQ(a.LastEpisode(e).rmse_m, b.LastEpisode(e).rmse_m) << "world " << e;
      }
    }
  }
  EXPECT_GE(episodes, 6);  // 3 s episodes: every world reset at least twice after the load

  std::string before;
  ASSERT_TRUE(b.SaveState(&before));
  EXPECT_FALSE(b.LoadState(std::string_view(snapshot).substr(0, snapshot.size() - 1)));
  VectorEnv other(cfg, 2, 1);
  Buffers bo(other);
  other.Reset(5, bo.obs.data(), bo.state.data());
  std::string two_worlds;
  ASSERT_TRUE(other.SaveState(&two_worlds));
  EXPECT_FALSE(b.LoadState(two_worlds));
  std::string after;
  ASSERT_TRUE(b.SaveState(&after));
  EXPECT_EQ(after, before);
}

// The validity ceiling counts the estimator's held records whose miss draw did not fall. The
// draws do not depend on the geometry, and the two agents' draws are independent, so whatever the
// actions its rate is (1 - p)^2 (Bernoulli reference), while validity, which also needs the target
// in view, never passes it. Random actions lose the target often, the scripted baseline rarely.
TEST(VectorEnv, ValidityCeilingIsSetByTheMissDrawsWhateverThePolicy) {
  world::EnvConfig cfg = FullDifficulty();
  const double p = 0.3;
  cfg.agent.detection.miss_probability = p;
  const int worlds = 64, steps = 600;
  struct Rates {
    double ceiling = 0.0, visible = 0.0, valid = 0.0;
  };
  auto run = [&](bool scripted) {
    VectorEnv env(cfg, worlds, 2);
    Buffers b(env);
    env.Reset(7, b.obs.data(), b.state.data());
    Rng rng(11);
    Rates r;
    int violations = 0;
    for (int k = 0; k < steps; ++k) {
      if (scripted)
        env.ScriptedActions(agents::ScriptedConfig{}, b.actions.data());
      else
        RandomActions(rng, b.actions);
      env.Step(b.actions.data(), b.Out());
      for (int e = 0; e < worlds; ++e) {
        const world::StepMetrics& m = env.LastStep(e);
        r.ceiling += m.valid_ceiling;
        r.visible += m.visible;
        r.valid += m.tri_valid;
        violations += (m.visible && !m.valid_ceiling) ? 1 : 0;
      }
    }
    EXPECT_EQ(violations, 0) << "a step with two detections above the ceiling";
    const double n = double(worlds) * steps;
    return Rates{r.ceiling / n, r.visible / n, r.valid / n};
  };
  const Rates random = run(false), scripted = run(true);
  // 38 400 steps, held records repeat for a few steps: standard error about 0.005.
  const double expected = (1.0 - p) * (1.0 - p);
  EXPECT_NEAR(random.ceiling, expected, 0.025);
  EXPECT_NEAR(scripted.ceiling, expected, 0.025);
  EXPECT_LT(random.visible, random.ceiling - 0.1);
  EXPECT_GT(scripted.valid, scripted.ceiling - 0.02);
  EXPECT_LE(scripted.valid, scripted.ceiling);
}

// Per episode, the evaluation's ceiling bounds its validity, and the scripted baseline at the
// default detector sits within a few tenths of a point of it (the first step of an episode has no
// estimate yet).
TEST(ScriptedBaseline, ValidityReachesTheDetectorCeiling) {
  VectorEnv env(FullDifficulty(), 16, 2);
  ScriptedEvalPolicy scripted;
  EvalOptions opt;
  opt.episodes = 32;
  opt.seed = 3;
  const EvalResult r = Evaluate(env, scripted, opt);
  const auto& eps = r.episodes.episodes();
  ASSERT_EQ(r.valid_ceiling_pct.size(), eps.size());
  double valid = 0.0, ceiling = 0.0;
  for (std::size_t i = 0; i < eps.size(); ++i) {
    EXPECT_LE(eps[i].tri_valid_pct, r.valid_ceiling_pct[i] + 1e-9) << "episode " << i;
    valid += eps[i].tri_valid_pct / eps.size();
    ceiling += r.valid_ceiling_pct[i] / eps.size();
  }
  EXPECT_NEAR(ceiling, 100.0 * 0.95 * 0.95, 1.0);
  EXPECT_GT(valid, ceiling - 0.5);
}

// The scripted baseline localises a stationary target at full noise and delay, and what it
// reports is honest: its tri valid is within 2 points of the ceiling the draws leave (easy world:
// the target in view, i.i.d. misses), and over the valid steps the squared error matches the
// reported covariance, sum |e|^2 / sum tr(Sigma) = 1 (a stationary target: stale records carry
// no motion error, so the noise budget is the whole error) within the tolerance below.
struct StationaryRun {
  double tri_valid_pct = 0.0, ceiling_pct = 0.0;
  double sq_error = 0.0, trace = 0.0;  // sums over the valid steps [m^2]
  int valid_steps = 0, episodes = 0;
};

StationaryRun BaselineOnAStationaryTarget(int agents, int episodes) {
  world::EnvConfig cfg = FullDifficulty();
  cfg.num_agents = agents;
  cfg.target.motion = target::MotionType::kStationary;
  VectorEnv env(cfg, 16, 2);
  ScriptedEvalPolicy scripted;
  EvalOptions opt;
  opt.episodes = episodes;
  opt.seed = 2024;
  opt.trace_worlds = 16;
  opt.trace_episodes = (episodes + 15) / 16;
  StationaryRun run;
  opt.trace = [&](int, const world::TraceRow& row) {
    if (!row.est_valid) return;
    run.sq_error += row.est_error_m * row.est_error_m;
    run.trace += row.est_sqrt_trace_m * row.est_sqrt_trace_m;
    ++run.valid_steps;
  };
  const EvalResult r = Evaluate(env, scripted, opt);
  const auto s = r.episodes.Summarize();
  run.episodes = s.episodes;
  run.tri_valid_pct = s.tri_valid_pct.mean;
  for (double c : r.valid_ceiling_pct) run.ceiling_pct += c / r.valid_ceiling_pct.size();
  return run;
}

TEST(ScriptedBaseline, LocalisesAStationaryTargetAtFullNoise) {
  const StationaryRun r = BaselineOnAStationaryTarget(2, 32);
  EXPECT_EQ(r.episodes, 32);
  EXPECT_GT(r.tri_valid_pct, r.ceiling_pct - 2.0);
  ASSERT_GT(r.valid_steps, 10000);
  EXPECT_NEAR(r.sq_error / r.trace, 1.0, 0.15) << "mean squared error " << r.sq_error / r.valid_steps
                                               << " m^2, mean trace " << r.trace / r.valid_steps << " m^2";
}

// The same with teams of 3, 4, 8 and 16: the ceiling is the hand value P(>= 2 of C detectors keep
// the frame) with keep probability 0.95 (a bug in how the estimator counts or picks its views
// moves it), the baseline reaches it, and the multi-view covariance is still honest (a
// covariance summed over the wrong views or for two views only fails the ratio).
TEST(ScriptedBaseline, TeamsOf3To16AgentsLocaliseAStationaryTarget) {
  const double p = 0.95, q = 1.0 - p;
  for (int c : {3, 4, 8, 16}) {
    // At least two of c cameras not missed: 1 - q^c - c p q^(c-1) (c = 3: p^3 + 3 p^2 q).
    const double hand = 1.0 - std::pow(q, c) - c * p * std::pow(q, c - 1);
    const StationaryRun r = BaselineOnAStationaryTarget(c, 16);
    EXPECT_EQ(r.episodes, 16) << c << " agents";
    EXPECT_NEAR(r.ceiling_pct, 100.0 * hand, 1.0) << c << " agents";
    EXPECT_GT(r.tri_valid_pct, r.ceiling_pct - 2.0) << c << " agents";
    ASSERT_GT(r.valid_steps, 5000) << c << " agents";
    EXPECT_NEAR(r.sq_error / r.trace, 1.0, 0.15)
        << c << " agents: mean squared error " << r.sq_error / r.valid_steps << " m^2, mean trace "
        << r.trace / r.valid_steps << " m^2";
  }
}

}  // namespace
}  // namespace datri::trainer
