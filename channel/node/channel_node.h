// datri-channel: the network emulator of `network: emulated`.
//
// Topics
//   reads   datri/episode                 episode start (seed, level, clock) / end
//   reads   datri/agent_state             raw state of every agent, every step
//   reads   datri/detection               raw detection of every agent, every step
//   writes  datri/link/agent_state        noisy path, per ordered link j -> dst (dst: agent
//   writes  datri/link/detection          ids and the estimator's id), original headers kept
//   writes  datri/link_clean/agent_state  clean path of the same packets (privileged reward)
//   writes  datri/link_clean/detection
//   writes  datri/lockstep/step_done      lockstep: per receiver and step, packets released
//   writes  datri/channel_stats           per link, every 0.5 s wall: sent (transmitted),
//                                         dropped (loss + overflow), delivered, latency
//                                         p50/p99 and mean AoI in SIMULATED ns (written by
//                                         StatsSender's thread, off the release loop)
//
// Per link a world::RecordStream (inter-agent profile, seeded by world::StreamSeed) on simulated
// time of the episode (see idl/runtime/scenario.h); the AgentState and Detection of one step
// are paired (runtime::RecordPairing) into the clean record, its noisy path is the world's
// (world::NoisyRecord) and the packet is offered to every outgoing link of the source. In wall
// mode the loop sleeps on one bus::Waker of its three input topics until a sample arrives or the
// earliest in-flight packet of any link is due, then takes and releases; in lockstep
// (system.lockstep) step k is offered and
// released once every agent's record of step k is in, then a StepDone per receiver announces how
// many packets it was sent. Added latency = wall release time - scheduled release time; p50/p99
// are logged at exit and written to <output>/channel.json with the per-link totals (atomically,
// after every episode). After a crash, datri-channel --resume keeps the earlier file as
// channel.<k>.json (k = 1, 2, ...: one per earlier run of the process; its latency samples
// cannot be merged) and relays the running episode from where it is.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <map>
#include <mutex>
#include <optional>
#include <memory>
#include <thread>
#include <vector>

#include "agents/core/base/log_histogram.h"
#include "agents/world/perception.h"
#include "idl/runtime/episode_gate.h"
#include "idl/runtime/node_support.h"
#include "idl/runtime/pairing.h"

namespace datri::channel {

// Publishes batches of ChannelStats from a thread of its own, at the time-sharing policy: one
// batch is a sample per link (272 at 16 agents, about 8 ms of writes with Fast DDS), and written
// from the release loop it held up every packet due meanwhile. The samples are running totals,
// so a batch still queued when the next comes is replaced, not sent.
class StatsSender {
 public:
  explicit StatsSender(bus::TopicPublisher<bus::ChannelStats> pub);
  ~StatsSender();  // sends the queued batch, then joins
  StatsSender(const StatsSender&) = delete;
  StatsSender& operator=(const StatsSender&) = delete;
  void Send(std::vector<bus::ChannelStats> batch);

 private:
  void Loop();
  bus::TopicPublisher<bus::ChannelStats> pub_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::vector<bus::ChannelStats> queued_;
  bool has_batch_ = false, stop_ = false;
  std::thread thread_;
};

class ChannelNode {
 public:
  ChannelNode(const runtime::Scenario& scenario, bus::Bus& bus);
  // After a crash: keeps <output>/channel.json as channel.<k>.json (see the top).
  void Resume();
  int Run();

 private:
  struct Packet {
    agents::AgentRecord noisy;
    bus::AgentState state;
    bus::Detection det;
  };
  using Stream = DelayStream<Packet, world::kStreamCapacity>;
  struct Link {
    std::uint32_t src = 0, dst = 0;
    std::size_t outlet = 0;  // outlets_ index of dst
    std::unique_ptr<Stream> stream;
    StreamCounters total{};  // over finished episodes
    // Release - generation [simulated s] of the delivered packets: fixed memory, however long
    // the run (1 us .. 1000 s, 1 % bins).
    LogHistogram latency_s{1e-6, 1e3};
    double aoi_sum = 0.0;
    std::uint64_t aoi_n = 0;
  };

  int restarts_ = 0;

  void AddLink(std::uint32_t src, std::uint32_t dst);
  void StartEpisode(const bus::Episode& ep);
  void EndEpisode();
  // Ends the episode and counts it; true when it was the run's last.
  bool FinishEpisode(std::uint32_t episode_id);
  void TakeInputs();
  // Offers one paired record of `src` to each of its links at simulated time `now`.
  void Offer(const bus::AgentState& s, const bus::Detection& d, double now, double gen);
  // Releases what is due at simulated time `now` (wall stamp now_ns); counts per receiver.
  void Release(double now, std::int64_t now_ns);
  void Release();
  // Lockstep: completes every step whose records from all agents are in.
  void StepLockstep();
  void PublishStats();
  // Wall clock: sleeps until a sample arrives (any input topic, after notification `seen`), the
  // next packet is due, or `latest`, whichever comes first.
  void WaitForInputOrRelease(std::uint64_t seen, std::chrono::steady_clock::time_point latest);
  void WriteReport() const;

  const runtime::Scenario& sc_;
  const int n_;
  bus::TopicSubscriber<bus::Episode> episode_sub_;
  bus::TopicSubscriber<bus::AgentState> state_sub_;
  bus::TopicSubscriber<bus::Detection> det_sub_;
  // The four link writers of one receiver, in its partition (bus::LinkPartition).
  struct Outlet {
    bus::TopicPublisher<bus::LinkAgentState> state, clean_state;
    bus::TopicPublisher<bus::LinkDetection> det, clean_det;
    bool Matched() const { return state.MatchedSubscribers() >= 1 && det.MatchedSubscribers() >= 1; }
  };
  Outlet MakeOutlet(bus::Bus& bus, std::uint32_t dst);
  std::vector<Outlet> outlets_;  // by receiver: agents 0..C-1, then the estimator
  StatsSender stats_sender_;
  std::vector<Link> links_;  // links_[src * (n_) + k], k over the n_ - 1 agents + estimator
  bool in_episode_ = false;
  bus::Episode episode_{};
  runtime::SimClock clock_;
  runtime::RecordPairing pairing_;
  std::vector<world::PoseNoiseProcess> pose_noise_;  // by source agent
  std::vector<bus::AgentState> early_states_;  // lockstep: before their episode's start
  std::vector<bus::Detection> early_dets_;
  bus::TopicPublisher<bus::StepDone> step_done_pub_;
  std::map<std::uint32_t, std::vector<std::pair<bus::AgentState, bus::Detection>>> steps_;  // lockstep
  std::uint32_t next_step_ = 0;  // lockstep: next step to complete
  std::optional<std::uint32_t> end_after_step_;  // lockstep: the ended episode's last step
  std::map<std::uint32_t, std::uint32_t> released_;  // receiver -> packets released this step
  LogHistogram added_latency_ns_{1e2, 1e11};  // wall ns, 0.1 us .. 100 s
  runtime::EpisodeGate episode_gate_;
  runtime::RejectCounts rejected_;
  std::shared_ptr<bus::Waker> waker_ = std::make_shared<bus::Waker>();
  std::uint64_t stats_seq_ = 0;
  int episodes_done_ = 0;
};

}  // namespace datri::channel
