// The distributed system and the vectorized simulator are the same task: the scripted policy on
// the main scenario (deploy/scenarios/default.yaml) run through datri-launch gives the estimator
// metrics of trainer::VectorEnv + ScriptedEvalPolicy (Evaluate) on the scenario's world::EnvConfig at
// the same pinned curriculum level and episode length, within statistical tolerance.
//
// Per metric (tri valid %, visibility %, RMSE over the episodes that have one):
//   |mean_dds - mean_vec| < 3 sqrt(s2_dds / n_dds + s2_vec / n_vec) + allowance,
// the allowance covering what is known to differ between the two (see kAllowance below).
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "idl/runtime/scenario.h"
#include "tests/integration/launch_support.h"
#include "trainer/core/env/evaluate.h"
#include "trainer/core/env/vec_env.h"

namespace datri::integration {
namespace {

constexpr int kDomain = 146;  // unique among the tests (integration: 141..147)
constexpr int kEpisodesDds = 20;
constexpr double kEpisodeS = 8.0;
constexpr double kTimeScale = 4.0;
constexpr int kEpisodesVec = 600;

struct Metric {
  const char* name;
  double allowance;  // systematic allowance, in the metric's unit
};

struct Samples {
  std::vector<double> tri_valid, visibility, rmse;
};

Samples FromJson(const nlohmann::json& metrics) {
  Samples s;
  for (const auto& e : metrics.at("episodes")) {
    s.tri_valid.push_back(e.at("tri_valid_pct").get<double>());
    s.visibility.push_back(e.at("visibility_pct").get<double>());
    if (e.at("has_rmse").get<bool>()) s.rmse.push_back(e.at("rmse_m").get<double>());
  }
  return s;
}

Samples FromEval(const trainer::EvalResult& r) {
  Samples s;
  for (const estimator::EpisodeMetrics& e : r.episodes.episodes()) {
    s.tri_valid.push_back(e.tri_valid_pct);
    s.visibility.push_back(e.visibility_pct);
    if (e.has_rmse) s.rmse.push_back(e.rmse_m);
  }
  return s;
}

TEST(IntegrationConsistency, DistributedMatchesVectorizedEnvironment) {
  TempDir out("datri-consistency");
  const std::vector<std::string> sets = {
      "system.output=" + out.path(),
      "system.domain_id=" + std::to_string(kDomain),
      "system.episodes=" + std::to_string(kEpisodesDds),
      "system.episode_s=" + std::to_string(kEpisodeS),
      "system.time_scale=" + std::to_string(kTimeScale),
      "system.policy=scripted",
      "system.online_training=false",  // the scripted baseline cannot be trained online
      "system.network=emulated",
      "system.seed=5",
  };
  // The scenario exactly as the processes load it.
  const runtime::Scenario sc = runtime::LoadScenario(DATRI_SCENARIO_FILE, sets);
  ASSERT_TRUE(sc.Scripted());
  ASSERT_DOUBLE_EQ(sc.env.episode_s, kEpisodeS);

  // ---- Distributed run.
  std::vector<std::string> argv = {DATRI_LAUNCH_EXE, "--config", DATRI_SCENARIO_FILE, "--log-level", "warn"};
  for (const std::string& s : sets) {
    argv.push_back("--set");
    argv.push_back(s);
  }
  const std::string log = out.path() + "/launch.log";
  const int rc = RunProcess(argv, log, 120.0);
  ASSERT_EQ(rc, 0) << "datri-launch failed (" << rc << "):\n" << TailOfFile(log, 30);
  const Samples dds = FromJson(ReadJson(out.path() + "/metrics.json"));
  ASSERT_EQ(static_cast<int>(dds.tri_valid.size()), kEpisodesDds);

  // ---- Vectorized environment, same world::EnvConfig, same pinned level, same episode length.
  world::EnvConfig cfg = sc.env;
  cfg.curriculum.pinned_level = sc.system.curriculum_level;
  trainer::VectorEnv env(cfg, 32, 2);
  trainer::ScriptedEvalPolicy policy;
  trainer::EvalOptions options;
  options.episodes = kEpisodesVec;
  options.seed = 12345;
  const trainer::EvalResult r = trainer::Evaluate(env, policy, options);
  const Samples vec = FromEval(r);
  ASSERT_EQ(static_cast<int>(vec.tri_valid.size()), kEpisodesVec);

  // Allowances (systematic differences the statistics do not cover):
  //  - wall-clock scheduling: every delivered packet is late by the DDS hops and the emulator's
  //    timer (measured on a loaded 2-core host at time_scale 4: delivered latency +16..22 ms of
  //    simulated time over the configured channel), and the estimator scores a step when its
  //    truth is in, a few ms after the grid time. Sensitivity of this environment to it,
  //    measured with VectorEnv (600 episodes, common seeds) at +20 / +40 ms of mean latency:
  //    tri valid and visibility -0.1 pp, RMSE +0.05 / +0.09 m;
  //  - noise drawn per process (agents, channel, estimator streams) instead of one world RNG:
  //    same distributions, different realisations (covered by the statistics).
  // Allowances: that sensitivity at twice the measured excess, rounded up.
  const Metric metrics[] = {{"tri_valid_pct", 1.0}, {"visibility_pct", 1.0}, {"rmse_m", 0.1}};
  const std::vector<double>* d[] = {&dds.tri_valid, &dds.visibility, &dds.rmse};
  const std::vector<double>* v[] = {&vec.tri_valid, &vec.visibility, &vec.rmse};
  for (int m = 0; m < 3; ++m) {
    const SampleStats a = Stats(*d[m]), b = Stats(*v[m]);
    const double se = std::sqrt(a.var / std::max(a.n, 1) + b.var / std::max(b.n, 1));
    const double tol = 3.0 * se + metrics[m].allowance;
    std::printf("%-15s dds %8.3f (sd %7.3f, n %3d)   vec %8.3f (sd %7.3f, n %3d)   |diff| %7.3f  tol %7.3f"
                " (3 se %7.3f + %5.2f)\n",
                metrics[m].name, a.mean, std::sqrt(a.var), a.n, b.mean, std::sqrt(b.var), b.n,
                std::abs(a.mean - b.mean), tol, 3.0 * se, metrics[m].allowance);
    ASSERT_GE(a.n, kEpisodesDds / 2) << metrics[m].name << ": too few distributed episodes";
    EXPECT_LT(std::abs(a.mean - b.mean), tol) << metrics[m].name;
  }
}

}  // namespace
}  // namespace datri::integration
