// One lost best-effort TargetState must not hold back the estimator's live output. The estimator
// runs as a thread on the in-process bus (wall clock, deploy/scenarios/smoke.yaml); this test
// plays the target and the agents: an episode start, then per step the truth of every agent and
// of the target, except the target's truth of step 5. The estimator must publish estimates past
// step 5 while the episode is still open (before the fix it waited for step 5 until the end),
// and score the episode with step 5 counted as missing truth.
#include <chrono>
#include <cstdint>
#include <thread>

#include <gtest/gtest.h>
#include <spdlog/spdlog.h>

#include "estimator/node/estimator_node.h"
#include "idl/runtime/node_support.h"
#include "idl/runtime/scenario.h"
#include "tests/integration/launch_support.h"

namespace datri::integration {
namespace {

constexpr int kDomain = 173;  // unique among the tests
constexpr std::uint32_t kSteps = 20, kLostStep = 5;

bus::AgentState AgentTruth(std::uint32_t agent, std::uint32_t step, std::uint64_t seq) {
  bus::AgentState m;
  m.header = {agent, seq, runtime::WallNowNs()};
  m.agent_id = agent;
  m.episode_id = 0;
  m.step = step;
  m.p_W = {10.0 * agent, 0.0, 30.0};
  m.q_WB = {1.0, 0.0, 0.0, 0.0};
  return m;
}

TEST(LostTruth, OneLostTargetStateDoesNotStallTheLiveEstimates) {
  spdlog::set_level(spdlog::level::warn);
  TempDir dir("datri-lost-truth");
  runtime::Scenario sc = runtime::LoadScenario(
      DATRI_SMOKE_SCENARIO, {"system.output=" + dir.path(), "system.episodes=1",
                             "system.domain_id=" + std::to_string(kDomain)});
  const int n = sc.env.num_agents;
  auto est_bus = runtime::MakeInProcessBus(sc);
  auto bus = runtime::MakeInProcessBus(sc);
  auto episodes = bus->Publisher<bus::Episode>(bus::kTopicEpisode);
  auto truth = bus->Publisher<bus::TargetState>(bus::kTopicTargetState);
  auto states = bus->Publisher<bus::AgentState>(bus::kTopicAgentState);
  auto estimates = bus->Subscriber<bus::TargetEstimate>(bus::kTopicTargetEstimate);
  estimator::EstimatorNode node(sc, *est_bus);
  int code = -1;
  std::thread run([&] { code = node.Run(); });

  bus::Episode ep = runtime::EpisodeStartMsg(sc, 0, runtime::EpisodeSeed(sc.system.seed, 0),
                                             kSteps, 0, 0.05);
  episodes.Publish(ep);
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  std::uint64_t seq = 0;
  for (std::uint32_t k = 1; k <= kSteps; ++k) {
    for (int i = 0; i < n; ++i) states.Publish(AgentTruth(static_cast<std::uint32_t>(i), k, seq++));
    if (k != kLostStep) {
      bus::TargetState t;
      t.header = {runtime::kTargetNodeId, seq++, runtime::WallNowNs()};
      t.episode_id = 0;
      t.step = k;
      t.p_W = {0.0, 40.0, 30.0};
      truth.Publish(t);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  // Live: estimates of the steps after the lost one, with the episode still open.
  std::uint32_t newest = 0;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(3);
  while (newest < kSteps - 3 && std::chrono::steady_clock::now() < deadline) {
    for (const auto& e : estimates.Take()) newest = std::max(newest, e.step);
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  EXPECT_GE(newest, kSteps - 3) << "the estimator stalled at the lost step " << kLostStep;

  bus::Episode end = ep;
  end.header.seq = 1;
  end.header.gen_time_ns = runtime::WallNowNs();
  end.phase = static_cast<std::uint8_t>(bus::EpisodePhase::kEnd);
  episodes.Publish(end);
  run.join();
  EXPECT_EQ(code, 0);
  const nlohmann::json m = ReadJson(dir.path() + "/metrics.json");
  ASSERT_EQ(m.at("episodes").size(), 1u);
  EXPECT_EQ(m["episodes"][0].at("steps"), static_cast<int>(kSteps));
  EXPECT_EQ(m.at("rejected_inputs_by_reason").value("missing_truth", 0), 1)
      << m.at("rejected_inputs_by_reason").dump();
}

}  // namespace
}  // namespace datri::integration
