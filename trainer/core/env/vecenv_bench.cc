// World steps per second of the vectorized environment with the full pipeline: full curriculum
// difficulty (noise, delays, dropout, randomisation), both dual paths triangulated (privileged
// reward path), multi-source covariance, C = 2, in the `paper` world (fourth argument 1) or the
// `easy` one (0: no occlusion, recall or pose-noise processes), with the estimator's target
// tracker (fifth argument 1: as datri-eval runs) or without (0: as datri-train runs).
// Items = world steps.
//   vecenv_bench --benchmark_filter=Step --benchmark_min_time=2
#include <benchmark/benchmark.h>

#include <vector>

#include "agents/core/base/rng.h"
#include "trainer/core/env/vec_env.h"

namespace datri::trainer {
namespace {

void BM_VecEnvStep(benchmark::State& state) {
  world::EnvConfig cfg = world::WorldPreset(state.range(3) ? "paper" : "easy");
  cfg.curriculum.pinned_level = 1.0;
  cfg.reward.path = state.range(2) ? agents::RewardPath::kPrivileged
                                   : agents::RewardPath::kPerception;
  const int envs = static_cast<int>(state.range(0));
  const int threads = static_cast<int>(state.range(1));
  VectorEnv env(cfg, envs, threads);
  env.SetTracking(state.range(4) != 0);
  const std::size_t rows = static_cast<std::size_t>(envs) * cfg.num_agents;
  std::vector<float> obs(rows * env.obs_dim()), st(rows * env.state_dim()), fin(st.size()),
      rew(rows), act(rows * kActionDim);
  std::vector<std::uint8_t> term(envs), trunc(envs);
  std::vector<EpisodeInfo> info(envs);
  env.Reset(1, obs.data(), st.data());
  Rng rng(3);
  for (auto& a : act) a = static_cast<float>(rng.Uniform(-0.3, 0.3));
  const StepOutput out{obs.data(), st.data(), rew.data(), term.data(), trunc.data(), fin.data(),
                       info.data()};
  for (auto _ : state) {
    env.Step(act.data(), out);
    benchmark::DoNotOptimize(obs.data());
  }
  state.SetItemsProcessed(state.iterations() * envs);
  state.counters["world_steps_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * envs,
                         benchmark::Counter::kIsRate);
}
// envs, threads, privileged (both paths), paper world, tracker. The 64- and 256-world rows hold
// the same work in less memory (about 61 kB a world, 40 kB of it the record streams: 64 and 256
// worlds fit a 32 MB L3 cache, 1024 do not): their difference from the 1024-world row is what
// the memory traffic costs.
BENCHMARK(BM_VecEnvStep)
    ->Args({64, 1, 1, 1, 0})
    ->Args({256, 1, 1, 1, 0})
    ->Args({1024, 1, 1, 1, 1})
    ->Args({1024, 1, 1, 0, 1})
    ->Args({1024, 1, 1, 1, 0})
    ->Args({1024, 1, 1, 0, 0})
    ->Args({1024, 2, 1, 1, 0})
    ->Args({1024, 1, 0, 1, 0})
    ->Args({1024, 2, 0, 1, 0})
    ->Args({4096, 2, 1, 1, 0})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace datri::trainer

BENCHMARK_MAIN();
