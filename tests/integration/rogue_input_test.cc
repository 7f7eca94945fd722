// Hostile inputs against the nodes of a step-locked run. Every node runs as a thread on the
// in-process bus (as datri-launch --dds inproc runs them) with deploy/scenarios/smoke.yaml in
// lockstep, once clean and once with a rogue participant that publishes, before the first
// episode starts:
//   - a teammate's AgentState and Detection stamped 10^6 s in the future, raw and on the links
//     to agent 0 and to the estimator (a negative AoI for the rest of the episode if taken);
//   - a teammate's AgentState with a zero quaternion (finite, so Finite passes it), raw and on
//     the same links;
//   - agent 1's AgentState and Detection sent under agent 0's id (header.source_id 0), raw and
//     (the state) on the links to agent 0 and to the estimator;
//   - four Episode messages: an end of episode 0 from agent 0's id, a start and an end of the
//     last episode with another seed from the target's id (the pair that ended a run early),
//     a start of episode 0 with three agents.
// Lockstep runs are exact, so the rogue run's metrics must equal the clean run's; every node
// must count each forged message it received, and nothing else, under its reason, and none in
// the clean run.
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <spdlog/spdlog.h>

#include "agents/node/agent_node.h"
#include "channel/node/channel_node.h"
#include "estimator/node/estimator_node.h"
#include "idl/runtime/node_support.h"
#include "idl/runtime/scenario.h"
#include "target/node/target_node.h"
#include "tests/integration/launch_support.h"

namespace datri::integration {
namespace {

using runtime::RejectReason;
using Counts = std::map<std::string, std::uint64_t>;

constexpr int kCleanDomain = 160, kRogueDomain = 161;  // unique among the tests
constexpr std::int64_t kFarFutureNs = 1'000'000LL * 1'000'000'000LL;

// What a run leaves: every node's exit code, the reports, the agents' and target's counts.
struct RunResult {
  std::vector<int> codes;
  nlohmann::json metrics, channel;
  std::vector<Counts> agents;
  Counts target;
};

Counts CountsOf(const runtime::RejectCounts& c) { return c.ByName(); }
Counts CountsOf(const nlohmann::json& report) {
  return report.at("rejected_inputs_by_reason").get<Counts>();
}

// The nodes of the scenario, each on its own in-process bus; the observer's subscriptions (what
// datri-launch reads in lockstep) and its ObserverReady; `rogue` publishes on a bus of its own
// once every node has subscribed, before the first episode can start.
RunResult RunSystem(const runtime::Scenario& sc, const std::function<void(bus::Bus&)>& rogue) {
  std::vector<std::unique_ptr<bus::Bus>> buses;
  auto new_bus = [&]() -> bus::Bus& { return *buses.emplace_back(runtime::MakeInProcessBus(sc)); };
  bus::Bus& observer = new_bus();
  auto s1 = observer.Subscriber<bus::AgentState>(bus::kTopicAgentState);
  auto s2 = observer.Subscriber<bus::Detection>(bus::kTopicDetection);
  auto s3 = observer.Subscriber<bus::Transition>(bus::kTopicTransition);
  auto s4 = observer.Subscriber<bus::TargetState>(bus::kTopicTargetState);
  auto s5 = observer.Subscriber<bus::TargetEstimate>(bus::kTopicTargetEstimate);
  auto ready = observer.Publisher<bus::ObserverReady>(bus::kTopicObserverReady);

  estimator::EstimatorNode estimator(sc, new_bus());
  channel::ChannelNode channel(sc, new_bus());
  std::vector<std::unique_ptr<agents::AgentNode>> agent;
  for (int i = 0; i < sc.env.num_agents; ++i)
    agent.push_back(std::make_unique<agents::AgentNode>(sc, new_bus(), i));
  target::TargetNode target(sc, new_bus());
  rogue(new_bus());

  bus::ObserverReady r;
  r.header = {0, 0, runtime::WallNowNs()};
  ready.Publish(r);
  std::vector<std::function<int()>> bodies = {
      [&] { return estimator.Run(); }, [&] { return channel.Run(); }, [&] { return target.Run(); }};
  for (auto& a : agent) bodies.push_back([&a] { return a->Run(); });
  RunResult out;
  out.codes.assign(bodies.size(), -1);
  std::vector<std::thread> threads;
  for (std::size_t k = 0; k < bodies.size(); ++k)
    threads.emplace_back([&, k] {
      try {
        out.codes[k] = bodies[k]();
      } catch (const std::exception& e) {  // a lockstep timeout: the others stop too
        ADD_FAILURE() << "node " << k << ": " << e.what();
        runtime::RequestStop();
      }
    });
  for (auto& t : threads) t.join();
  out.metrics = ReadJson(sc.system.output + "/metrics.json");
  out.channel = ReadJson(sc.system.output + "/channel.json");
  for (const auto& a : agent) out.agents.push_back(CountsOf(a->rejections()));
  out.target = CountsOf(target.rejections());
  return out;
}

runtime::Scenario Smoke(const std::string& output, int domain) {
  return runtime::LoadScenario(DATRI_SMOKE_SCENARIO,
                               {"system.lockstep=true", "system.output=" + output,
                                "system.domain_id=" + std::to_string(domain)});
}

// The forged messages (see the top of the file), as agent 1 would send them in episode 0.
void PublishForgeries(const runtime::Scenario& sc, bus::Bus& b) {
  const auto estimator = static_cast<std::uint32_t>(sc.system.estimator_id);
  const std::int64_t step1 = runtime::StepNs(sc.env, 1);
  bus::AgentState future_state;
  future_state.header = {1, 0, runtime::WallNowNs() + kFarFutureNs};
  future_state.agent_id = 1;
  future_state.step = 1;
  bus::Detection future_det;
  future_det.header = future_state.header;
  future_det.agent_id = 1;
  future_det.step = 1;
  bus::AgentState zero_q = future_state;
  zero_q.header.gen_time_ns = step1;
  zero_q.q_WB = {0, 0, 0, 0};

  bus::AgentState impostor_state = future_state;
  impostor_state.header = {0, 0, step1};
  bus::Detection impostor_det = future_det;
  impostor_det.header = impostor_state.header;

  auto states = b.Publisher<bus::AgentState>(bus::kTopicAgentState);
  auto dets = b.Publisher<bus::Detection>(bus::kTopicDetection);
  // Into the link partitions of agent 0 and the estimator, as the channel writes them.
  std::vector<bus::TopicPublisher<bus::LinkAgentState>> link_states;
  std::vector<bus::TopicPublisher<bus::LinkDetection>> link_dets;
  const std::uint32_t receivers[] = {0u, estimator};
  for (std::uint32_t dst : receivers) {
    link_states.push_back(
        b.Publisher<bus::LinkAgentState>(bus::kTopicLinkAgentState, bus::LinkPartition(dst)));
    link_dets.push_back(
        b.Publisher<bus::LinkDetection>(bus::kTopicLinkDetection, bus::LinkPartition(dst)));
  }
  for (const bus::AgentState& s : {future_state, zero_q, impostor_state}) {
    states.Publish(s);
    for (std::size_t k = 0; k < 2; ++k) link_states[k].Publish({receivers[k], 1, step1, s});
  }
  dets.Publish(future_det);
  dets.Publish(impostor_det);
  for (std::size_t k = 0; k < 2; ++k) link_dets[k].Publish({receivers[k], 1, step1, future_det});

  const std::uint32_t last = static_cast<std::uint32_t>(sc.system.episodes - 1);
  const auto steps = static_cast<std::uint32_t>(sc.env.EpisodeSteps());
  auto episodes = b.Publisher<bus::Episode>(bus::kTopicEpisode);
  auto end = [](bus::Episode e) {
    e.phase = static_cast<std::uint8_t>(bus::EpisodePhase::kEnd);
    return e;
  };
  bus::Episode from_agent =
      runtime::EpisodeStartMsg(sc, 0, runtime::EpisodeSeed(sc.system.seed, 0), steps, 0, 0.0);
  from_agent.header.source_id = 0;
  episodes.Publish(end(from_agent));
  const bus::Episode other_seed = runtime::EpisodeStartMsg(
      sc, last, runtime::EpisodeSeed(sc.system.seed, last) + 1, steps, 1, 0.0);
  episodes.Publish(other_seed);
  episodes.Publish(end(other_seed));
  bus::Episode three =
      runtime::EpisodeStartMsg(sc, 0, runtime::EpisodeSeed(sc.system.seed, 0), steps, 2, 0.0);
  three.num_agents = 3;
  episodes.Publish(three);
}

TEST(RogueInput, ForgedMessagesAreCountedAndLeaveTheRunAsItWas) {
  spdlog::set_level(spdlog::level::warn);
  TempDir clean_dir("datri-rogue-clean"), rogue_dir("datri-rogue");
  const runtime::Scenario clean_sc = Smoke(clean_dir.path(), kCleanDomain);
  const runtime::Scenario rogue_sc = Smoke(rogue_dir.path(), kRogueDomain);
  ASSERT_EQ(clean_sc.env.num_agents, 2);
  ASSERT_GE(clean_sc.system.episodes, 2);

  const RunResult clean = RunSystem(clean_sc, [](bus::Bus&) {});
  const RunResult rogue = RunSystem(rogue_sc, [&](bus::Bus& b) { PublishForgeries(rogue_sc, b); });
  for (std::size_t k = 0; k < clean.codes.size(); ++k) {
    EXPECT_EQ(clean.codes[k], 0) << "clean node " << k;
    EXPECT_EQ(rogue.codes[k], 0) << "rogue node " << k;
  }

  // The same run: every episode, every metric, to the last bit.
  ASSERT_EQ(rogue.metrics.at("episodes").size(),
            static_cast<std::size_t>(clean_sc.system.episodes));
  EXPECT_EQ(rogue.metrics.at("episodes"), clean.metrics.at("episodes"));
  EXPECT_EQ(rogue.metrics.at("aggregate"), clean.metrics.at("aggregate"));

  // Nothing refused in the clean run.
  EXPECT_EQ(clean.metrics.at("rejected_inputs"), 0);
  EXPECT_EQ(CountsOf(clean.metrics), Counts{});
  EXPECT_EQ(clean.channel.at("rejected_inputs"), 0);
  EXPECT_EQ(CountsOf(clean.channel), Counts{});
  for (const Counts& a : clean.agents) EXPECT_EQ(a, Counts{});
  EXPECT_EQ(clean.target, Counts{});

  // What each node received of the forgeries. Episode messages: every node but the target
  // reads them (one foreign, three inconsistent). The estimator: the raw future and zero-q
  // states, the links to it (future state and detection, zero-q state). The channel and the
  // target: the raw states and the raw detection. Agent 0: the raw ones and its links; agent 1
  // drops whatever claims its own id as its own echo, uncounted.
  const Counts episodes{{"foreign_episode", 1}, {"inconsistent_episode", 3}};
  // The impostor: the estimator its raw and link states (2), the channel and the target its
  // raw state and detection (2), agent 0 those and its link state (3).
  auto with = [](Counts c, std::uint64_t future, std::uint64_t zero_q, std::uint64_t impostor) {
    c["future_stamp"] = future;
    c["bad_quaternion"] = zero_q;
    c["foreign_source"] = impostor;
    return c;
  };
  EXPECT_EQ(CountsOf(rogue.metrics), with(episodes, 3, 2, 2));
  EXPECT_EQ(rogue.metrics.at("rejected_inputs"), 11);
  EXPECT_EQ(CountsOf(rogue.channel), with(episodes, 2, 1, 2));
  EXPECT_EQ(rogue.channel.at("rejected_inputs"), 9);
  ASSERT_EQ(rogue.agents.size(), 2u);
  EXPECT_EQ(rogue.agents[0], with(episodes, 4, 2, 3));
  EXPECT_EQ(rogue.agents[1], episodes);
  EXPECT_EQ(rogue.target, with(Counts{}, 2, 1, 2));
}

}  // namespace
}  // namespace datri::integration
