// Passive observer of a distributed run, for the LAN comparison (deploy/lan/lan.sh compare).
// Runs on the estimator's host and sees what the estimator sees:
//   network direct:   datri/agent_state + datri/detection (raw, as delivered by the network)
//   network emulated: datri/link/agent_state + datri/link/detection with dst_id == estimator id
// plus datri/episode and datri/target_estimate (the estimator's per-step AoI of every agent).
//
//   datri_lan_probe --mode direct|emulated --estimator-id 100 --time-scale S --out probe.json
//                   [--timeout-s 600]
// Bus from DATRI_DDS* variables. Stops on SIGINT/SIGTERM, after the timeout, and writes:
//   per agent: steps generated (from the episode ends), states / detections / both received
//   (distinct steps), one-way delay of every received detection [simulated s];
//   AoI of every agent at every estimate [simulated s] (-1: nothing held yet).
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <exception>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "idl/bus.h"

namespace {

std::atomic<bool> g_stop{false};
void OnSignal(int) { g_stop = true; }

std::int64_t WallNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

struct AgentTally {
  std::set<std::pair<std::uint32_t, std::uint32_t>> states, dets;  // (episode, step)
  std::vector<double> det_delay_s;
};

}  // namespace

int main(int argc, char** argv) {
  using namespace datri::bus;
  CLI::App app("datri_lan_probe: delivered fraction and AoI seen at the estimator's host");
  std::string mode = "direct", out = "probe.json";
  std::uint32_t estimator_id = 100;
  double time_scale = 1.0, timeout_s = 600.0;
  app.add_option("--mode", mode, "direct|emulated")->check(CLI::IsMember({"direct", "emulated"}));
  app.add_option("--estimator-id", estimator_id, "the estimator's node id (link receiver)");
  app.add_option("--time-scale", time_scale, "simulated seconds per wall second");
  app.add_option("--out", out, "JSON output file");
  app.add_option("--timeout-s", timeout_s, "stop after this many wall seconds");
  CLI11_PARSE(app, argc, argv);
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  try {
    auto bus = MakeBus(BusOptionsFromEnv());
    auto ep_sub = bus->Subscriber<Episode>(kTopicEpisode);
    auto est_sub = bus->Subscriber<TargetEstimate>(kTopicTargetEstimate);
    const bool direct = mode == "direct";
    std::optional<TopicSubscriber<AgentState>> st_sub;
    std::optional<TopicSubscriber<Detection>> det_sub;
    std::optional<TopicSubscriber<LinkAgentState>> lst_sub;
    std::optional<TopicSubscriber<LinkDetection>> ldet_sub;
    if (direct) {
      st_sub.emplace(bus->Subscriber<AgentState>(kTopicAgentState));
      det_sub.emplace(bus->Subscriber<Detection>(kTopicDetection));
    } else {
      lst_sub.emplace(bus->Subscriber<LinkAgentState>(kTopicLinkAgentState, kEveryLinkPartition));
      ldet_sub.emplace(bus->Subscriber<LinkDetection>(kTopicLinkDetection, kEveryLinkPartition));
    }
    std::map<std::uint32_t, AgentTally> agents;
    std::map<std::uint32_t, std::uint32_t> episode_steps;  // episode id -> steps (from its end)
    std::map<std::uint32_t, std::vector<double>> aoi_s;   // agent -> AoI at every estimate
    std::uint64_t estimates = 0;
    const auto deadline = std::chrono::steady_clock::now() +
                          std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                              std::chrono::duration<double>(timeout_s));
    const double ns_to_sim = 1e-9 * time_scale;
    while (!g_stop && std::chrono::steady_clock::now() < deadline) {
      ep_sub.WaitFor(std::chrono::milliseconds(2));
      for (const Episode& e : ep_sub.Take()) {
        if (e.phase == static_cast<std::uint8_t>(EpisodePhase::kEnd)) {
          episode_steps[e.episode_id] = e.steps;
        }
      }
      const std::int64_t now = WallNs();
      if (direct) {
        for (const AgentState& s : st_sub->Take()) agents[s.agent_id].states.insert({s.episode_id, s.step});
        for (const Detection& d : det_sub->Take()) {
          AgentTally& t = agents[d.agent_id];
          if (t.dets.insert({d.episode_id, d.step}).second) {
            t.det_delay_s.push_back((now - d.header.gen_time_ns) * ns_to_sim);
          }
        }
      } else {
        for (const LinkAgentState& s : lst_sub->Take()) {
          if (s.dst_id == estimator_id) agents[s.src_id].states.insert({s.state.episode_id, s.state.step});
        }
        for (const LinkDetection& d : ldet_sub->Take()) {
          if (d.dst_id != estimator_id) continue;
          AgentTally& t = agents[d.src_id];
          if (t.dets.insert({d.detection.episode_id, d.detection.step}).second) {
            t.det_delay_s.push_back((now - d.detection.header.gen_time_ns) * ns_to_sim);
          }
        }
      }
      for (const TargetEstimate& e : est_sub.Take()) {
        ++estimates;
        for (std::size_t i = 0; i < e.aoi_ns.size(); ++i) {
          aoi_s[static_cast<std::uint32_t>(i)].push_back(
              e.aoi_ns[i] < 0 ? -1.0 : static_cast<double>(e.aoi_ns[i]) * ns_to_sim);
        }
      }
    }
    std::uint64_t generated = 0;
    for (const auto& [id, steps] : episode_steps) generated += steps;
    nlohmann::json j;
    j["mode"] = mode;
    j["time_scale"] = time_scale;
    j["episodes_ended"] = episode_steps.size();
    j["steps_per_agent"] = generated;
    j["estimates"] = estimates;
    j["agents"] = nlohmann::json::object();
    for (auto& [id, t] : agents) {
      std::uint64_t both = 0, states = 0, dets = 0;
      for (const auto& k : t.states) {
        if (!episode_steps.count(k.first)) continue;
        ++states;
        if (t.dets.count(k)) ++both;
      }
      for (const auto& k : t.dets) dets += episode_steps.count(k.first);
      j["agents"][std::to_string(id)] = {{"states", states},
                                         {"detections", dets},
                                         {"both", both},
                                         {"det_delay_s", t.det_delay_s},
                                         {"aoi_s", aoi_s[id]}};
    }
    std::ofstream(out) << j.dump() << "\n";
    std::printf("lan probe: %llu estimates, %zu episodes, written to %s\n",
                static_cast<unsigned long long>(estimates), episode_steps.size(), out.c_str());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "lan probe: %s\n", e.what());
    return 1;
  }
}
