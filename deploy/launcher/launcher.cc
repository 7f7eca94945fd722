#include "deploy/launcher/launcher.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <thread>

#include <sys/wait.h>
#include <unistd.h>

#include <spdlog/spdlog.h>

#include "agents/core/base/build_info.h"
#include "agents/core/base/config_error.h"
#include "agents/core/base/yaml_config.h"
#include "agents/node/agent_node.h"
#include "channel/node/channel_node.h"
#include "deploy/launcher/children.h"
#include "deploy/launcher/report_writer.h"
#include "deploy/launcher/run_progress.h"
#include "deploy/launcher/trace_collector.h"
#include "idl/runtime/episode_gate.h"
#include "estimator/node/estimator_node.h"
#include "target/node/target_node.h"
#include "idl/runtime/node_support.h"

namespace datri::deploy {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

std::string FindBinary(const std::string& name, const LaunchOptions& o, const std::string& self) {
  std::vector<fs::path> dirs;
  if (!o.bin_dir.empty()) dirs.push_back(o.bin_dir);
  const fs::path here = fs::path(self).parent_path();
  dirs.push_back(here);
  const fs::path root = here.parent_path().parent_path();  // <build>/deploy/launcher -> <build>
  for (const char* sub : {"agents/node", "target/node", "channel/node", "estimator/node", "trainer/node"})
    dirs.push_back(root / sub);
  for (const auto& d : dirs)
    if (fs::exists(d / name)) return (d / name).string();
  throw std::runtime_error("cannot find " + name + " (looked next to datri-launch and in the build tree; use --bin-dir)");
}

// What a node's binary does in main, as a thread body: the node on its own in-process bus.
template <class Node, class... Args>
std::function<int()> InProcess(const runtime::Scenario& sc, Args... args) {
  return [&sc, args...] {
    auto b = runtime::MakeInProcessBus(sc);
    return Node(sc, *b, args...).Run();
  };
}

// Since when every writer of what the trace reads has been matched (reset when one is lost
// again), and when this process last announced itself ready; max(): not yet.
struct ReadyState {
  Clock::time_point matched_since = Clock::time_point::max();
  Clock::time_point last = Clock::time_point::max();
};

// How long every writer must have stayed matched before the announcement. A matched reader is
// not yet a reader in sync: Cyclone DDS drops data that reaches a reader before the writer's
// first heartbeat (ros2/rmw_cyclonedds#367), and in lockstep the first steps follow the
// announcement within milliseconds. The hold lets the reliable handshake finish first.
constexpr auto kSyncHold = std::chrono::milliseconds(500);

// Publishes ObserverReady once this process's readers have matched every writer of what the
// trace reads for kSyncHold, again every 100 ms until the first episode starts: the target's
// reader may itself drop a sample that reaches it before it has matched this writer.
void AnnounceReady(bus::TopicPublisher<bus::ObserverReady>& pub, const TraceCollector& trace,
                   const bus::TopicSubscriber<bus::TargetState>& truth,
                   const bus::TopicSubscriber<bus::TargetEstimate>& estimate, ReadyState& st) {
  const int matched =
      trace.WritersMatched() + truth.MatchedPublishers() + estimate.MatchedPublishers();
  const int expected = trace.WritersExpected() + 2;  // and the target's, the estimator's
  const auto now = Clock::now();
  constexpr auto kNever = Clock::time_point::max();
  if (matched < expected) {
    st.matched_since = kNever;
    return;
  }
  if (st.matched_since == kNever) st.matched_since = now;
  if (now - st.matched_since < kSyncHold) return;
  if (st.last != kNever && now - st.last < std::chrono::milliseconds(100)) return;
  if (st.last == kNever)
    spdlog::info("trace: {} writers matched for {} ms; announcing ready", matched,
                 std::chrono::duration_cast<std::chrono::milliseconds>(kSyncHold).count());
  st.last = now;
  bus::ObserverReady m;
  m.header = {0, 0, runtime::WallNowNs()};
  m.observer_id = 0;  // datri-launch
  m.writers_matched = static_cast<std::uint32_t>(matched);
  pub.Publish(m);
}

}  // namespace

int Launch(const LaunchOptions& o, const std::string& self_path) {
  std::vector<std::string> overrides = o.overrides;
  if (o.lockstep) overrides.push_back("system.lockstep=true");
  runtime::Scenario sc = runtime::LoadScenario(o.scenario, overrides);
  const bool in_process = o.dds == "inproc";
  if (in_process && sc.system.online_training)
    throw ConfigError("--dds", "inproc runs the nodes as threads of datri-launch, but online "
                               "training needs the datri-trainer process: use fastdds or cyclonedds");
  if (in_process) spdlog::set_level(spdlog::level::from_str(o.log_level));
  if (!o.dds.empty() && !in_process) {
    overrides.push_back("system.dds=" + o.dds);
    overrides.push_back("system.dds_override={}");
    sc = runtime::LoadScenario(o.scenario, overrides);
  }
  if (o.print_config) {
    std::printf("%s", ToYamlText(sc).c_str());
    return 0;
  }
  const fs::path out = sc.system.output;
  const fs::path report = o.report_dir.empty() ? out / "report" : fs::path(o.report_dir);
  fs::create_directories(out);
  // A fresh run: nothing a restarted process could mistake for this run's results.
  for (const fs::path f : {"metrics.json", "channel.json", "target.json"}) fs::remove(out / f);
  for (int k = 1; fs::exists(out / ("channel." + std::to_string(k) + ".json")); ++k)
    fs::remove(out / ("channel." + std::to_string(k) + ".json"));

  std::vector<Child> children;
  auto add = [&](const std::string& name, const std::string& bin, std::vector<std::string> extra,
                 std::function<int()> body) {
    Child c;
    c.name = name;
    if (in_process) {
      c.dds = "inproc";
      c.body = std::move(body);
    } else {
      c.dds = sc.DdsFor(name);
      c.argv = {FindBinary(bin, o, self_path), "--config", o.scenario, "--log-level", o.log_level};
      for (const auto& s : overrides) {
        c.argv.push_back("--set");
        c.argv.push_back(s);
      }
      for (auto& e : extra) c.argv.push_back(e);
    }
    children.push_back(std::move(c));
  };
  // The in-process bodies: what each binary's main does, on an in-process bus.
  add("estimator", "datri-estimator", {}, InProcess<estimator::EstimatorNode>(sc));
  if (sc.system.online_training) add("trainer", "datri-trainer", {}, {});  // before the agents
  if (sc.system.network == runtime::Network::kEmulated)
    add("channel", "datri-channel", {}, InProcess<channel::ChannelNode>(sc));
  for (int i = 0; i < sc.env.num_agents; ++i)
    add("agent_" + std::to_string(i), "datri-agent", {"--id", std::to_string(i)},
        InProcess<agents::AgentNode>(sc, i));
  add("target", "datri-target", {}, InProcess<target::TargetNode>(sc));

  // The launcher's own bus for progress (before the children, so it sees every episode).
  auto bus = in_process ? runtime::MakeInProcessBus(sc) : runtime::MakeNodeBus(sc, "launcher");
  auto ep_sub = bus->Subscriber<bus::Episode>(bus::kTopicEpisode);
  auto est_sub = bus->Subscriber<bus::TargetEstimate>(bus::kTopicTargetEstimate);
  auto truth_sub = bus->Subscriber<bus::TargetState>(bus::kTopicTargetState);
  auto stats_sub = bus->Subscriber<bus::ChannelStats>(bus::kTopicChannelStats);
  // The trace serves --trace, lockstep's readiness and the report's figures; for the figures
  // alone it keeps the first episodes only.
  std::optional<TraceCollector> trace;
  if (sc.system.lockstep || !o.trace_csv.empty() || !o.no_figures)
    trace.emplace(sc, *bus, o.trace_csv.empty() ? kReportTraceEpisodes : 0);
  // Lockstep: the target starts the first episode only once every writer the trace reads is
  // matched on this side too (idl/datri.idl, ObserverReady).
  std::optional<bus::TopicPublisher<bus::ObserverReady>> ready_pub;
  if (sc.system.lockstep)
    ready_pub.emplace(bus->Publisher<bus::ObserverReady>(bus::kTopicObserverReady));
  ReadyState ready_state;

  RunProgress progress(sc, isatty(STDERR_FILENO));
  const auto started = Clock::now();
  for (Child& c : children) StartChild(c, static_cast<std::uint32_t>(sc.system.domain_id));

  std::map<std::uint32_t, std::array<double, 3>> truth;  // step -> p_WT (current episode)
  std::uint32_t episode = 0;
  bool seen_episode = false, episode_ended = false;
  double sq = 0.0;
  long valid = 0, total = 0;
  double aoi_sum = 0.0;
  long aoi_n = 0;
  std::map<std::string, bus::ChannelStats> stats;
  auto metrics_text = [&] {
    char line[160];
    std::snprintf(line, sizeof line, "rmse %.3f m | valid %.1f%% | mean AoI %.0f ms",
                  valid ? std::sqrt(sq / valid) : 0.0, total ? 100.0 * valid / total : 0.0,
                  aoi_n ? 1e3 * aoi_sum / aoi_n : 0.0);
    return std::string(line);
  };
  bool stopping = false;
  auto stop_deadline = Clock::time_point::max();
  std::vector<std::string> failures;
  std::vector<RestartEvent> restarts;
  runtime::EpisodeGate episode_gate(sc);
  runtime::RejectCounts rejected;
  const bool supervise = sc.system.restart == runtime::Restart::kOnFailure;
  if (supervise && in_process)
    spdlog::warn("system.restart: on-failure restarts processes; with --dds inproc the nodes are "
                 "threads, and a failed one stops the run");

  auto terminate_all = [&](const char* why) {
    if (stopping) return;
    stopping = true;
    spdlog::warn("stopping all processes: {}", why);
    for (Child& c : children) StopChild(c);
    stop_deadline = Clock::now() + std::chrono::seconds(5);
  };

  while (true) {
    bool all_done = true;
    for (Child& c : children) {
      ReadChildOutput(c, [&](std::string_view line) { progress.NodeLine(c.name, line); });
      if (c.exited) continue;
      if (!PollChild(c)) {
        all_done = false;
        continue;
      }
      // Exited: what it wrote last is all in the pipe now.
      ReadChildOutput(c, [&](std::string_view line) { progress.NodeLine(c.name, line); });
      const int status = c.status;
      const bool ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
      // 130: stopped, by us or by the same Ctrl-C (a thread sees the flag before this loop).
      const bool stopped_by_us = (stopping || runtime::StopRequested()) && WIFEXITED(status) &&
                                 WEXITSTATUS(status) == 130;
      if (!ok && !stopped_by_us && supervise && !in_process && !stopping &&
          c.restarts < sc.system.max_restarts) {
        const double at_s = std::chrono::duration<double>(Clock::now() - started).count();
        const std::int64_t ep = seen_episode ? static_cast<std::int64_t>(episode) : -1;
        restarts.push_back({c.name, DescribeStatus(status), at_s, ep, c.restarts + 1});
        spdlog::warn("{} failed ({}) at {:.1f} s, episode {}; restarting it ({} of {})", c.name,
                     DescribeStatus(status), at_s, ep, c.restarts + 1, sc.system.max_restarts);
        RestartChild(c, static_cast<std::uint32_t>(sc.system.domain_id));
        all_done = false;
        continue;
      }
      if (!ok && !stopped_by_us) {
        if (supervise && c.restarts >= sc.system.max_restarts)
          spdlog::error("{}: restart budget spent ({} restarts)", c.name, c.restarts);
        failures.push_back(c.name + " (" + DescribeStatus(status) + ")");
        spdlog::error("{} failed: {}", c.name, DescribeStatus(status));
        terminate_all("a process failed");
      }
    }
    if (all_done) break;
    if (runtime::StopRequested()) terminate_all("interrupted");
    if (stopping && Clock::now() > stop_deadline) {
      for (Child& c : children) KillChild(c);
      stop_deadline = Clock::time_point::max();
    }
    for (const auto& e : ep_sub.Take()) {
      // The target's episodes only: a forged Episode must not move the progress or the
      // per-episode truth (counted for the report).
      if (const auto why = episode_gate.Check(e, runtime::WallNowNs());
          why != runtime::RejectReason::kNone) {
        rejected.Add(why);
        continue;
      }
      if (e.phase == static_cast<std::uint8_t>(bus::EpisodePhase::kStart) && (!seen_episode || e.episode_id != episode)) {
        episode = e.episode_id;
        seen_episode = true;
        episode_ended = false;
        truth.clear();
      }
      if (e.phase == static_cast<std::uint8_t>(bus::EpisodePhase::kEnd) && seen_episode &&
          e.episode_id == episode)
        episode_ended = true;
    }
    if (ready_pub && !seen_episode) AnnounceReady(*ready_pub, *trace, truth_sub, est_sub, ready_state);
    const std::vector<bus::TargetState> truths = truth_sub.Take();
    const std::vector<bus::TargetEstimate> estimates = est_sub.Take();
    if (trace) trace->Take(truths, estimates);
    for (const auto& t : truths)
      if (t.episode_id == episode) truth[t.step] = t.p_W;
    for (const auto& e : estimates) {
      if (e.episode_id != episode) continue;
      ++total;
      auto it = truth.find(e.step);
      if (e.valid && !e.stale && it != truth.end()) {
        ++valid;
        double d2 = 0;
        for (int k = 0; k < 3; ++k) d2 += (e.p_W[k] - it->second[k]) * (e.p_W[k] - it->second[k]);
        sq += d2;
      }
      for (auto a : e.aoi_ns)
        if (a >= 0) {
          // Wall ns, or simulated ns in lockstep.
          aoi_sum += a * 1e-9 * (sc.system.lockstep ? 1.0 : sc.system.time_scale);
          ++aoi_n;
        }
    }
    while (truth.size() > 4096) truth.erase(truth.begin());
    for (const auto& s : stats_sub.Take()) stats[s.link] = s;
    if (!seen_episode) {
      progress.Settling(std::chrono::duration<double>(Clock::now() - started).count());
    } else {
      const auto step = episode_ended ? static_cast<std::uint32_t>(sc.env.EpisodeSteps())
                        : truth.empty() ? 0u : truth.rbegin()->first;
      progress.Episode(episode, step, metrics_text());
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  progress.Finish(metrics_text());
  if (trace) {
    // What is still in flight when the last process exits.
    for (int i = 0; i < 50; ++i) {
      trace->Take(truth_sub.Take(), est_sub.Take());
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }
  if (!o.trace_csv.empty()) {
    std::ofstream f(o.trace_csv);
    if (!f) throw std::runtime_error("cannot write " + o.trace_csv);
    trace->Write(f);
    spdlog::info("trace: {} ({} rows)", o.trace_csv, trace->rows());
  }

  if (rejected.total() > 0)
    spdlog::warn("launcher: {} Episode messages refused ({})", rejected.total(), rejected.Summary());
  const bool has_metrics = WriteReport({o, sc, out, report, children, failures, restarts,
                                         rejected.ByName(), trace ? &*trace : nullptr});
  if (!failures.empty()) {
    for (const auto& f : failures) spdlog::error("process failed: {}", f);
    return 1;
  }
  if (runtime::StopRequested()) return 130;
  if (!has_metrics) {
    spdlog::error("no metrics were written");
    return 1;
  }
  return 0;
}

}  // namespace datri::deploy
