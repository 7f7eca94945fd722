// datri-channel-load: load generator for datri-channel. It plays the episode master and
// env.num_agents agents towards the channel, with the messages and stamps the real processes use:
//   writes  datri/episode       start (seed, level, start_time_ns a little ahead) and end
//   writes  datri/agent_state   every agent, every step (header.gen_time_ns = publish time,
//   writes  datri/detection     episode_id, step), one step every env.dt_s / time_scale wall s
//   reads   datri/channel_stats readiness of the channel (as the agents do)
//   reads   datri/link/..., datri/link_clean/...  drained by --readers subscribers per topic
// Agents hover at their spawn pose; the target follows the scenario's motion, so detections are
// the ones the real agents would report from there. The channel reports the latency it adds
// (<output>/channel.json, log at exit); this tool logs how late its own steps were published.
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <thread>
#include <vector>

#include <spdlog/spdlog.h>

#include "agents/core/base/config_error.h"
#include "agents/core/base/rng.h"
#include "agents/core/camera.h"
#include "agents/core/detection.h"
#include "idl/runtime/node_support.h"

namespace {

using Clock = std::chrono::steady_clock;
using namespace datri;

double Percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double pos = p / 100.0 * static_cast<double>(v.size() - 1);
  const auto i = static_cast<std::size_t>(pos);
  if (i + 1 >= v.size()) return v.back();
  return v[i] + (pos - static_cast<double>(i)) * (v[i + 1] - v[i]);
}

struct LoadArgs {
  double duration_s = -1.0;  // wall seconds of stepping per episode; < 0: the scenario's episode
  int readers = 1;           // subscribers per link topic
};

int RunLoad(const datri::runtime::Scenario& sc, bus::Bus& bus, const LoadArgs& a) {
  const int n = sc.env.num_agents;
  if (a.readers < 0 || a.readers > 64) throw ConfigError("--readers", "must be in [0, 64]");
  auto episode_pub = bus.Publisher<bus::Episode>(bus::kTopicEpisode);
  auto state_pub = bus.Publisher<bus::AgentState>(bus::kTopicAgentState);
  auto det_pub = bus.Publisher<bus::Detection>(bus::kTopicDetection);
  auto stats_sub = bus.Subscriber<bus::ChannelStats>(bus::kTopicChannelStats);
  std::vector<bus::TopicSubscriber<bus::LinkAgentState>> link_state;
  std::vector<bus::TopicSubscriber<bus::LinkDetection>> link_det;
  for (int r = 0; r < a.readers; ++r) {
    // Every receiver's links (a partition pattern), as all the agents together read them.
    const std::string_view all = bus::kEveryLinkPartition;
    link_state.push_back(bus.Subscriber<bus::LinkAgentState>(bus::kTopicLinkAgentState, all));
    link_state.push_back(bus.Subscriber<bus::LinkAgentState>(bus::kTopicLinkCleanAgentState, all));
    link_det.push_back(bus.Subscriber<bus::LinkDetection>(bus::kTopicLinkDetection, all));
    link_det.push_back(bus.Subscriber<bus::LinkDetection>(bus::kTopicLinkCleanDetection, all));
  }
  std::uint64_t received = 0;
  auto drain = [&] {
    for (auto& s : link_state) received += s.Take().size();
    for (auto& s : link_det) received += s.Take().size();
  };

  {  // The channel publishes stats once it is in its loop.
    const auto deadline = Clock::now() + std::chrono::duration<double>(sc.system.settle_s * 3 + 10);
    bool ok = false;
    while (!ok && Clock::now() < deadline && !datri::runtime::StopRequested()) {
      ok = !stats_sub.Take().empty();
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    if (datri::runtime::StopRequested()) return 130;
    if (!ok) {
      spdlog::error("channel-load: no ChannelStats seen; is datri-channel running?");
      return 1;
    }
    spdlog::info("channel-load: channel ready, {} agents, {} reader(s) per link topic", n, a.readers);
  }

  const double dt = sc.env.dt_s;
  const double step_wall_s = sc.StepWallS();
  const auto step_wall = std::chrono::duration<double>(step_wall_s);
  const auto steps = static_cast<std::uint32_t>(
      a.duration_s > 0.0 ? std::max(1L, std::lround(a.duration_s / step_wall_s))
                         : sc.env.EpisodeSteps());
  std::vector<agents::AgentState> spawn(static_cast<std::size_t>(n));
  std::vector<agents::DynamicsParams> dyn(static_cast<std::size_t>(n));
  std::vector<double> late_ms;
  late_ms.reserve(static_cast<std::size_t>(steps) + 1);
  std::uint64_t seq = 0, published = 0;
  for (int e = 0; e < sc.system.episodes; ++e) {
    const auto id = static_cast<std::uint32_t>(e);
    const std::uint64_t seed = datri::runtime::EpisodeSeed(sc.system.seed, id);
    target::TargetMotion motion(sc.env.target);
    datri::runtime::SpawnFromSeed(sc.env, seed, sc.system.curriculum_level, motion, spawn.data(), dyn.data());
    Rng rng = Rng::Derive(seed, 77);

    const bus::Episode ep = datri::runtime::EpisodeStartMsg(sc, id, seed, steps, seq++, 0.3);
    episode_pub.Publish(ep);
    spdlog::info("channel-load: episode {}/{}: {} steps of {:.2f} ms", id + 1, sc.system.episodes,
                 steps, step_wall_s * 1e3);
    const auto start = Clock::now() + std::chrono::nanoseconds(ep.start_time_ns - datri::runtime::WallNowNs());
    std::vector<std::uint64_t> state_seq(static_cast<std::size_t>(n), 0);
    for (std::uint32_t k = 0; k <= steps; ++k) {
      if (k > 0) motion.Step(dt);
      const auto due = start + std::chrono::duration_cast<Clock::duration>(step_wall * k);
      if (!datri::runtime::SleepUntil(due)) return 130;
      late_ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - due).count());
      const Eigen::Vector3d p_T = motion.state().p_W;
      for (int i = 0; i < n; ++i) {
        const agents::AgentState& s = spawn[static_cast<std::size_t>(i)];
        const agents::CameraPose pose = agents::CameraPoseFromState(s);
        const agents::Intrinsics intr = agents::IntrinsicsAtZoom(sc.env.agent.camera, s.zoom);
        const agents::Detection det = agents::Detect(pose, intr, p_T, sc.env.agent.camera,
                                                     sc.env.agent.detection,
                                                     agents::DetectionDraws{false, rng.Uniform()}, 1.0);
        const std::int64_t now_ns = datri::runtime::WallNowNs();
        const auto aid = static_cast<std::uint32_t>(i);
        bus::AgentState sm = datri::runtime::AgentStateMsg(s);
        sm.header = {aid, state_seq[i], now_ns};
        sm.agent_id = aid;
        sm.episode_id = id;
        sm.step = k;
        bus::Detection dm = datri::runtime::DetectionMsg(det, pose, intr);
        dm.header = {aid, state_seq[i]++, now_ns};
        dm.agent_id = aid;
        dm.episode_id = id;
        dm.step = k;
        state_pub.Publish(sm);
        det_pub.Publish(dm);
        published += 2;
      }
      drain();
    }
    // In-flight packets (inter-agent latency ~0.1 s simulated) are released before the end.
    const auto until = Clock::now() + std::chrono::duration<double>(1.0 / sc.system.time_scale + 0.5);
    while (Clock::now() < until && !datri::runtime::StopRequested()) {
      drain();
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    bus::Episode end = ep;
    end.header = {datri::runtime::kTargetNodeId, seq++, datri::runtime::WallNowNs()};
    end.phase = static_cast<std::uint8_t>(bus::EpisodePhase::kEnd);
    episode_pub.Publish(end);
    std::this_thread::sleep_for(std::chrono::milliseconds(400));
    drain();
  }
  spdlog::info("channel-load: published {} messages, received {} link messages; own step lateness "
               "p50 {:.3f} ms p99 {:.3f} ms max {:.3f} ms",
               published, received, Percentile(late_ms, 50), Percentile(late_ms, 99),
               late_ms.empty() ? 0.0 : *std::max_element(late_ms.begin(), late_ms.end()));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app("datri-channel-load: plays env.num_agents agents (and the episode master) "
               "towards datri-channel at the scenario's step rate",
               "datri-channel-load");
  datri::runtime::NodeArgs args;
  datri::runtime::AddNodeOptions(app, args);
  LoadArgs load;
  app.add_option("--duration-s", load.duration_s,
                 "wall seconds of stepping per episode (default: the scenario's episode)");
  app.add_option("--readers", load.readers, "subscribers per link topic, drained [0, 64]");
  return datri::runtime::RunNode(argc, argv, app, args, [&] {
    const auto scenario = datri::runtime::LoadScenario(args.scenario, args.overrides);
    auto bus = datri::runtime::MakeNodeBus(scenario, "channel-load");
    return RunLoad(scenario, *bus, load);
  });
}
